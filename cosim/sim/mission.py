"""Missions: what happens in the world while the aircraft fly.

A mission is a block: after every UAV has stepped, the loop gives it a frozen
:class:`~cosim.sim.world.WorldSnapshot` and it returns the events that happened
(:mod:`cosim.sim.world`); it never calls back into the loop. The loop logs and applies them
and replans at most once per tick.

:class:`StaticMission` is the thesis's comparison (Chapter 4): plan once with what is known
at t = 0, fly, stop; it has no events. :class:`DynamicMission` is the thesis's Simulink
simulation (Chapter 2.2 and Appendix B): targets are classified, misidentified, attacked and
assessed; threats fire; UAVs are lost; pop-up targets, threats and zones appear; every event
replans; UAVs with nothing to do return to base and stand by there. All random draws come from
one seeded generator, in the order the events happen, so a seed reproduces a mission exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from cosim.scenario.model import Scenario, Target, Threat, Uav
from cosim.sim.world import (
    MissionEnd,
    MissionEvent,
    PopUp,
    Retask,
    Shot,
    ThreatSpent,
    UavView,
    Visit,
    WorldSnapshot,
)

#: Target states, in life-cycle order. "misidentified" and "destroyed" are final.
TARGET_STATES = ("unclassified", "classified", "attacked", "assessed", "destroyed", "misidentified")
FINAL_TARGET_STATES = ("destroyed", "misidentified")
#: End states of a UAV that the mission did not cause and replans for.
LOSS_STATUSES = ("lost", "diverged")


@dataclass
class TargetStatus:
    target: Target
    state: str
    known: bool
    #: UAVs inside the sensor radius now: a pass counts once, on entry.
    inside: set[str] = field(default_factory=set)
    attacks: int = 0

    @property
    def active(self) -> bool:
        return self.known and self.state not in FINAL_TARGET_STATES


@dataclass
class ThreatStatus:
    threat: Threat
    known: bool
    active: bool = True
    #: UAVs inside the range now, and those it has fired at.
    inside: set[str] = field(default_factory=set)
    fired_at: set[str] = field(default_factory=set)


class StaticMission:
    """Plan once with the objects known at t = 0; nothing happens during the flight."""

    #: Simulated-time limit of the run, s; ``None``: the loop derives it from the plan.
    time_limit_s: float | None = None
    #: Whether :meth:`observe` looks at the world: the loop builds no snapshot for a mission
    #: that does not (the static one, whose observe has no events).
    watches: bool = False

    def __init__(self, scenario: Scenario, seed: int = 0) -> None:
        self.scenario = scenario

    def known_world(self) -> Scenario:
        """The scenario as the planners know it now."""
        sc = self.scenario
        return replace(sc, targets=tuple(t for t in sc.targets if t.appears_s <= 0.0),
                       threats=tuple(t for t in sc.threats if t.appears_s <= 0.0),
                       nfz=tuple(z for z in sc.nfz if z.appears_s <= 0.0))

    def planning_world(self, snapshot: WorldSnapshot) -> Scenario:
        """The known world with every flying UAV of ``snapshot`` at its position, velocity,
        bank and roll rate (and, with ``replan_turn_in``, decoupled paths that start from its
        course)."""
        uavs = tuple(Uav(u.uav_id, (u.x_m, u.y_m), _velocity(u), u.bank_rad, u.roll_rate_rps)
                     for u in snapshot.flying())
        world = replace(self.known_world(), uavs=uavs)
        if self.scenario.mission.replan_turn_in and not world.planner.decoupled.turn_in:
            world = replace(world, planner=replace(world.planner, decoupled=replace(
                world.planner.decoupled, turn_in=True)))
        return world

    def after(self, requested: str) -> str:
        """What a UAV does after its last target: the run's choice (``stop``, ``loiter``,
        ``return``)."""
        return requested

    def observe(self, snapshot: WorldSnapshot) -> tuple[MissionEvent, ...]:
        """Nothing happens in the thesis's comparison."""
        return ()

    def has_work(self) -> bool:
        """Whether a known target still needs a visit."""
        return False

    def summary(self) -> dict:
        return {}

    def target_states(self) -> dict[str, str]:
        return {t.id: t.state for t in self.scenario.targets if t.appears_s <= 0.0}

    def threat_states(self) -> dict[str, str]:
        return {t.id: "active" for t in self.scenario.threats if t.appears_s <= 0.0}


class DynamicMission(StaticMission):
    """The thesis's dynamic mission; see the module docstring."""

    watches = True

    def __init__(self, scenario: Scenario, seed: int = 0) -> None:
        super().__init__(scenario, seed)
        self.options = scenario.mission
        self.time_limit_s = self.options.time_limit_s
        self.rng = np.random.default_rng(seed)
        self.targets = {t.id: TargetStatus(t, t.state, known=t.appears_s <= 0.0) for t in scenario.targets}
        self.threats = {t.id: ThreatStatus(t, known=t.appears_s <= 0.0) for t in scenario.threats}
        self.zones_known = {z.id: z.appears_s <= 0.0 for z in scenario.nfz}
        #: UAVs flying at the last observation, less those this mission shot down.
        self._flying = {u.id for u in scenario.uavs}
        self.ended_s: float | None = None
        self.end_reason = ""

    # -- what the planners see -------------------------------------------------------------
    def known_world(self) -> Scenario:
        sc = self.scenario
        # What has appeared is simply known now: planners see no pop-up times.
        return replace(
            sc,
            targets=tuple(replace(s.target, appears_s=0.0, state=s.state) for s in self.targets.values() if s.active),
            threats=tuple(replace(s.threat, appears_s=0.0) for s in self.threats.values() if s.known and s.active),
            nfz=tuple(replace(z, appears_s=0.0) for z in sc.nfz if self.zones_known[z.id]),
        )

    def after(self, requested: str) -> str:
        """Passing a target is not finishing it (three visits): a UAV at the end of its path
        flies home and stands by there until a replan re-tasks it or the mission ends."""
        return "standby"

    # -- events ----------------------------------------------------------------------------
    def observe(self, snapshot: WorldSnapshot) -> tuple[MissionEvent, ...]:
        """The events of one tick, in the order they happen; their random draws in that order."""
        if self.ended_s is not None:
            return ()
        t = snapshot.t_s
        shot: set[str] = set()
        events: list[MissionEvent] = list(self._retasks(snapshot))
        events += self._popups(t)
        events += self._threats(snapshot, shot)
        events += self._targets(snapshot, shot)
        self._flying = {u.uav_id for u in snapshot.flying()} - shot
        end = self._end(snapshot, shot)
        if end is not None:
            events.append(end)
        return tuple(events)

    def _retasks(self, snap: WorldSnapshot) -> list[MissionEvent]:
        out: list[MissionEvent] = []
        work = self.has_work()
        for u in snap.uavs:
            if u.status in LOSS_STATUSES and u.uav_id in self._flying:
                out.append(Retask(t_s=snap.t_s, kind="", subject=u.uav_id, outcome=u.status,
                                  trigger=f"{u.uav_id} lost", uav_id=u.uav_id))
            elif u.finished_path and work:
                out.append(Retask(t_s=snap.t_s, kind="", subject=u.uav_id, outcome="path finished",
                                  trigger=f"{u.uav_id} finished its path", uav_id=u.uav_id))
        return out

    def _popups(self, t: float) -> list[MissionEvent]:
        out: list[MissionEvent] = []
        for s in self.targets.values():
            if not s.known and s.target.appears_s <= t:
                s.known = True
                out.append(PopUp(t_s=t, kind="popup-target", subject=s.target.id,
                                 outcome=f"appeared at {_xy(s.target.position_m)}",
                                 trigger=f"pop-up target {s.target.id}", what="target", object_id=s.target.id))
        for h in self.threats.values():
            if not h.known and h.threat.appears_s <= t:
                h.known = True
                thr = h.threat
                out.append(PopUp(t_s=t, kind="popup-threat", subject=thr.id,
                                 outcome=f"appeared at {_xy(thr.position_m)}, range {thr.range_m:g} m, POK {thr.pok:g}",
                                 trigger=f"pop-up threat {thr.id}", what="threat", object_id=thr.id))
        for z in self.scenario.nfz:
            if not self.zones_known[z.id] and z.appears_s <= t:
                self.zones_known[z.id] = True
                out.append(PopUp(t_s=t, kind="popup-zone", subject=z.id, outcome="appeared",
                                 trigger=f"pop-up no-fly zone {z.id}", what="zone", object_id=z.id))
        return out

    def _threats(self, snap: WorldSnapshot, shot: set[str]) -> list[MissionEvent]:
        out: list[MissionEvent] = []
        for s in self.threats.values():
            if not (s.known and s.active):
                continue
            for u in snap.flying():
                if u.uav_id in shot or not self._enters(s, u):
                    continue
                out.append(self._fire(s, u, snap.t_s, shot))
                if self.options.threats_fire == "once":
                    s.active = False
                    out.append(ThreatSpent(t_s=snap.t_s, kind="threat-inactive", subject=s.threat.id,
                                           outcome="fired; no longer active", threat_id=s.threat.id))
                    break
        return out

    @staticmethod
    def _enters(s: ThreatStatus, u: UavView) -> bool:
        """Whether ``u`` has just entered the range of a threat that has not fired at it yet."""
        thr = s.threat
        if math.hypot(u.x_m - thr.position_m[0], u.y_m - thr.position_m[1]) >= thr.range_m:
            s.inside.discard(u.uav_id)
            return False
        if u.uav_id in s.inside:
            return False
        s.inside.add(u.uav_id)
        if u.uav_id in s.fired_at:
            return False
        s.fired_at.add(u.uav_id)
        return True

    def _fire(self, s: ThreatStatus, u: UavView, t: float, shot: set[str]) -> Shot:
        thr = s.threat
        if float(self.rng.random()) < thr.pok:
            shot.add(u.uav_id)
            return Shot(t_s=t, kind="shot-down", subject=u.uav_id,
                        outcome=f"{thr.id} fired and hit (POK {thr.pok:g})", level="warning",
                        trigger=f"{u.uav_id} shot down by {thr.id}", threat_id=thr.id, uav_id=u.uav_id,
                        hit=True, reason=f"shot down by {thr.id} (POK {thr.pok:g}) at t = {t:.2f} s")
        return Shot(t_s=t, kind="threat-fired", subject=thr.id,
                    outcome=f"fired at {u.uav_id} and missed (POK {thr.pok:g})", trigger=f"{thr.id} fired",
                    threat_id=thr.id, uav_id=u.uav_id, hit=False)

    def _targets(self, snap: WorldSnapshot, shot: set[str]) -> list[MissionEvent]:
        out: list[MissionEvent] = []
        r = self.options.sensor_radius_m
        for s in self.targets.values():
            if not s.active:
                continue
            p = s.target.position_m
            for u in snap.flying():
                if u.uav_id in shot:
                    continue
                if math.hypot(u.x_m - p[0], u.y_m - p[1]) >= r:
                    s.inside.discard(u.uav_id)
                    continue
                if u.uav_id in s.inside:
                    continue
                s.inside.add(u.uav_id)
                out.append(self._visit(s, u.uav_id, snap.t_s))
                break  # one state change per target per tick
        return out

    def _visit(self, s: TargetStatus, uav_id: str, t: float) -> Visit:
        """Classification, attack or assessment (the kill) of a target by the UAV passing it."""
        by = f"by {uav_id}"
        if s.state == "unclassified":
            if float(self.rng.random()) < self.options.p_misidentify:
                s.state, kind, outcome = "misidentified", "misidentified", f"classified {by}: misidentified, dismissed"
            else:
                s.state, kind, outcome = "classified", "classified", f"classified {by}: a real target"
        elif s.state == "classified":
            s.attacks += 1
            s.state, kind, outcome = "attacked", "attacked", f"attacked {by} (attack {s.attacks})"
        elif float(self.rng.random()) < self.options.p_survive_attack:  # attacked: assess it
            s.state, kind, outcome = "classified", "assessed", f"assessed {by}: survived the attack, attack again"
        else:
            s.state, kind, outcome = "destroyed", "destroyed", f"assessed {by}: destroyed, removed"
        tid = s.target.id
        return Visit(t_s=t, kind=kind, subject=tid, outcome=outcome, trigger=f"{tid} {s.state} by {uav_id}",
                     target_id=tid, uav_id=uav_id, state=s.state)

    def _end(self, snap: WorldSnapshot, shot: set[str]) -> MissionEnd | None:
        flying = [u for u in snap.flying() if u.uav_id not in shot]
        done: tuple[str, ...] = ()
        if not flying:
            timeout = any(u.status == "timeout" for u in snap.uavs)
            reason = f"mission time limit {self.options.time_limit_s:g} s" if timeout else "no UAV left"
        elif not any(s.active or not s.known for s in self.targets.values()) and all(
                u.phase == "home-loiter" for u in flying):
            reason = "every target destroyed or dismissed; every UAV home"
            done = tuple(u.uav_id for u in flying)
        else:
            return None
        self.ended_s, self.end_reason = snap.t_s, reason
        return MissionEnd(t_s=snap.t_s, kind="mission-end", subject="mission", outcome=reason,
                          reason=reason, done=done)

    def has_work(self) -> bool:
        return any(s.active for s in self.targets.values())

    # -- reporting -------------------------------------------------------------------------
    def target_states(self) -> dict[str, str]:
        return {k: (s.state if s.known else "popup-pending") for k, s in self.targets.items()}

    def threat_states(self) -> dict[str, str]:
        return {k: ("popup-pending" if not s.known else "active" if s.active else "inactive")
                for k, s in self.threats.items()}

    def summary(self) -> dict:
        states = self.target_states()
        return {
            "end": self.end_reason or "time limit",
            "end_s": None if self.ended_s is None else round(self.ended_s, 3),
            "targets": states,
            "targets_destroyed": sorted(k for k, v in states.items() if v == "destroyed"),
            "targets_dismissed": sorted(k for k, v in states.items() if v == "misidentified"),
            "threats": self.threat_states(),
        }


def _velocity(u: UavView) -> tuple[float, float]:
    """Ground velocity, m/s; along the course when the UAV is (nearly) still, so that the
    planners always have a direction."""
    v = (u.vx_mps, u.vy_mps)
    if math.hypot(*v) < 1e-3:
        v = (math.sin(u.course_rad), math.cos(u.course_rad))
    return v


def _xy(p: tuple[float, float]) -> str:
    return f"({p[0]:g}, {p[1]:g})"


def make_mission(scenario: Scenario, seed: int = 0) -> StaticMission:
    return DynamicMission(scenario, seed) if scenario.mission.dynamic else StaticMission(scenario, seed)
