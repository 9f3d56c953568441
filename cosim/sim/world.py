"""The records between the loop and the mission: a snapshot of the world in, events out.

After every flying UAV has been commanded and stepped, the loop freezes what it knows into a
:class:`WorldSnapshot` (every UAV at the tick's time) and hands it to the mission
(:mod:`cosim.sim.mission`). The mission answers with :class:`MissionEvent` records and never
touches the loop: the loop logs each event, applies it (a UAV shot down, a zone that appeared,
the end of the mission) and replans at most once per tick, from that one snapshot, with the
triggers of every event that asked for it.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class UavView:
    """One UAV as the mission sees it at the tick's time (SI units, local frame).

    Attributes
    ----------
    uav_id : str
    status : str
        ``"flying"`` or its end state (``done``, ``timeout``, ``lost``, ``diverged``).
    phase : str
        ``"mission"``, ``"home"``, ``"home-loiter"`` or ``"loiter"``.
    x_m, y_m : float
        Position, x east and y north, m.
    vx_mps, vy_mps : float
        Ground velocity east and north, m/s.
    course_rad : float
        Ground course, radians clockwise from north.
    finished_path : bool
        It passed the end of its mission path in this tick.
    bank_rad : float
        Bank, radians, positive right wing down (turning right).
    roll_rate_rps : float
        The bank's rate of change over the last tick, rad/s (positive rolling right); given
        in the snapshots the mission replans from, 0 in the others.
    """

    uav_id: str
    status: str
    phase: str
    x_m: float
    y_m: float
    vx_mps: float
    vy_mps: float
    course_rad: float
    finished_path: bool = False
    bank_rad: float = 0.0
    roll_rate_rps: float = 0.0

    @property
    def flying(self) -> bool:
        return self.status == "flying"


@dataclass(frozen=True)
class WorldSnapshot:
    """Every UAV that has flown, at one tick's time ``t_s`` (s), after all of them stepped."""

    t_s: float
    uavs: tuple[UavView, ...]

    def flying(self) -> tuple[UavView, ...]:
        return tuple(u for u in self.uavs if u.flying)


@dataclass(frozen=True, kw_only=True)
class MissionEvent:
    """Something the mission says happened at ``t_s`` (s).

    ``kind``, ``subject``, ``outcome`` and ``level`` are the contract's ``events`` entry and the
    ``/events`` message; an empty ``kind`` logs nothing (the loop has logged the cause already).
    A non-empty ``trigger`` asks for a replan and says why.
    """

    t_s: float
    kind: str
    subject: str
    outcome: str
    level: str = "info"
    trigger: str = ""


@dataclass(frozen=True, kw_only=True)
class PopUp(MissionEvent):
    """A target, threat or no-fly zone appeared (``what``: ``target``, ``threat``, ``zone``)."""

    what: str
    object_id: str


@dataclass(frozen=True, kw_only=True)
class Shot(MissionEvent):
    """A threat fired at a UAV; with ``hit`` the UAV is lost (``reason`` its end reason)."""

    threat_id: str
    uav_id: str
    hit: bool
    reason: str = ""


@dataclass(frozen=True, kw_only=True)
class ThreatSpent(MissionEvent):
    """A threat that fires once has fired and is no longer active."""

    threat_id: str


@dataclass(frozen=True, kw_only=True)
class Visit(MissionEvent):
    """A UAV passed a target: classification, attack or assessment (``state`` the new one;
    ``destroyed`` is the kill)."""

    target_id: str
    uav_id: str
    state: str


@dataclass(frozen=True, kw_only=True)
class Retask(MissionEvent):
    """A UAV was lost (crash, divergence) or finished its path while work is left: replan."""

    uav_id: str


@dataclass(frozen=True, kw_only=True)
class MissionEnd(MissionEvent):
    """The mission is over; the UAVs of ``done`` end their flights as ``done``."""

    reason: str
    done: tuple[str, ...] = ()
