"""One UAV inside the co-simulation: its aircraft, its guidance and its track."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

from cosim.errors import CosimError
from cosim.flight.guidance import GuidanceCommand, PathFollower
from cosim.flight.schedule import Schedule
from cosim.flight.vehicle import AircraftState, Vehicle
from cosim.planners.path import Path
from cosim.sim.release import Escape
from cosim.sim.track import TrackRecorder
from cosim.sim.zones import ZoneWatch

#: Loiter circles are a little wider than the tightest turn, so wind and roll-in have margin.
LOITER_RADIUS_FACTOR = 1.2


@dataclass
class UavAgent:
    """Mutable run-time state of one UAV (the loop owns it; nothing else mutates it)."""

    uav_id: str
    vehicle: Vehicle
    follower: PathFollower
    airspeed_cmd_mps: float
    altitude_cmd_m: float
    status: str = "flying"
    reason: str = ""
    #: "mission" while flying its targets, then "home" or "loiter".
    phase: str = "mission"
    targets: tuple[str, ...] = ()
    paths: list[tuple[float, Path]] = field(default_factory=list)
    track: TrackRecorder = field(default_factory=TrackRecorder)
    done_s: float | None = None
    last_cmd: GuidanceCommand | None = None
    last_state: AircraftState | None = None
    #: Time of the last pose written to the log.
    recorded_s: float | None = None
    #: The no-fly zones as this UAV meets them (fly-through policy: one event per entry).
    zones: ZoneWatch = field(default_factory=lambda: ZoneWatch(()))
    #: When the end of the last path it was given was passed (its mission path's, or its path
    #: home's when a replan sent it home mid-mission); cross-track error counts until then
    #: (loitering afterwards follows no planned path). A new mission path clears it.
    mission_done_s: float | None = None
    loiter_until_s: float = math.inf
    #: Its best escape from the release state (:mod:`cosim.sim.release`).
    release: Escape | None = None
    #: The time steps of the plan flown first, for plans that have them (the MILP).
    schedule: Schedule | None = None
    #: ``status == "flying"``, kept by :meth:`end` (a plain attribute: the loop asks for it
    #: several times per UAV per tick).
    flying: bool = field(default=True, init=False)

    def __post_init__(self) -> None:
        self.flying = self.status == "flying"

    @property
    def state(self) -> AircraftState:
        """The state at the last tick (read before anything asks for it)."""
        if self.last_state is None:
            raise CosimError(f"{self.uav_id}: no state before its first tick")
        return self.last_state

    @property
    def command(self) -> GuidanceCommand:
        """The guidance command of the last tick."""
        if self.last_cmd is None:
            raise CosimError(f"{self.uav_id}: no command before its first tick")
        return self.last_cmd

    def follow(self, t_s: float, path: Path, targets: tuple[str, ...], phase: str = "mission",
               loiter: bool = False, speeds_mps: Sequence[float] | None = None) -> None:
        """Switch to a new path (a plan or a replan); with ``loiter``, orbit at its end."""
        self.follower.replace_path(path, speeds_mps)
        if loiter:
            self.start_loiter()
        self.paths.append((t_s, path))
        self.targets = targets
        self.phase = phase

    def start_loiter(self) -> None:
        """Carry on round a circle after the end of the current path (entered like a fillet)."""
        self.follower.loiter(-1, LOITER_RADIUS_FACTOR * self.follower.turn_radius_m)

    def end(self, status: str, reason: str, t_s: float) -> None:
        if self.flying:
            self.status, self.reason, self.done_s = status, reason, t_s
            self.flying = status == "flying"



def course_deg(course_rad: float) -> float:
    """User-facing course: degrees clockwise from north in [0, 360)."""
    return math.degrees(course_rad) % 360.0
