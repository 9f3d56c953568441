"""Path following: course and airspeed commands from the aircraft's ground track.

:class:`PathFollower` flies a planned :class:`~cosim.planners.path.Path` to its end: the
path's corners are filleted at the plan's own turn radius (:mod:`cosim.flight.path_manager`),
:class:`~cosim.flight.sequencer.SegmentSequencer` says which segment is flown and where, and a
lateral law turns that into a course command for the autopilot's course loop:

- ``"l1"`` (the default): :mod:`cosim.flight.l1`, Park, Deyst & How's nonlinear guidance
  with the path's curvature fed forward as bank, gains from the aircraft's ``guidance.yaml``;
- ``"vector-field"``: :mod:`cosim.flight.vector_field`, Beard & McLain's fields.

Both track the planned path to its very end (no terminal pursuit of the end point: the
target miss is measured separately, by the metrics). The autopilot's course integral is
compensated (:class:`~cosim.flight.course_loop.IntegralCompensator`) so that the loop acts
as the proportional one both laws assume.

Courses are radians clockwise from north; commands are returned within pi of the measured
course so that a controller may subtract them directly.
"""

from __future__ import annotations

import math
from typing import NamedTuple, Protocol, Sequence

from cosim.flight.course_loop import CourseLoop, IntegralCompensator
from cosim.flight.guidance_gains import L1Gains
from cosim.flight.l1 import L1Law
from cosim.flight.path_geometry import wrap_pi
from cosim.flight.path_manager import GuidanceIssue
from cosim.flight.sequencer import Location, SegmentSequencer
from cosim.flight.vector_field import VectorFieldLaw
from cosim.planners.path import Path

Vec2 = tuple[float, float]
_new_tuple = tuple.__new__

#: The lateral laws, by the name ``FlyOptions.guidance`` and ``cosim fly --guidance`` use.
GUIDANCE_LAWS = ("l1", "vector-field")


class GuidanceCommand(NamedTuple):
    """What the guidance asks of the autopilot at one step.

    An immutable named tuple, like :class:`~cosim.flight.sequencer.Location`: one is built
    per UAV per guidance tick, in the loop's hot path.

    Attributes
    ----------
    course_cmd_rad : float
        Ground course to hold, radians clockwise from north, within pi of the measured
        course.
    airspeed_cmd_mps : float
        Airspeed to hold, m/s.
    xtrack_m : float
        Signed distance from the current segment, metres, positive right of the path.
    s_m : float
        Progress along the *input* path (the planner's arc length), metres.
    segment : int
        Index of the input path segment being flown.
    done : bool
        The end of the path has been passed (or the follower gave up: see ``issues``).
    """

    course_cmd_rad: float
    airspeed_cmd_mps: float
    xtrack_m: float
    s_m: float
    segment: int
    done: bool


class LateralLaw(Protocol):
    def course_cmd(self, t_s: float, seq: SegmentSequencer, loc: Location, course_rad: float,
                   groundspeed_mps: float, airspeed_mps: float) -> float: ...


class PathFollower:
    """Follow a planned path with the chosen lateral law.

    Parameters
    ----------
    path : Path
        The planned path (lines and arcs, local frame, metres).
    law : LateralLaw
        The lateral law (:func:`make_law`).
    airspeed_mps : float
        Airspeed command, m/s, wherever ``speeds_mps`` does not say otherwise.
    turn_radius_m : float
        The plan's turn radius, metres: corners are filleted at it.
    loop : CourseLoop
        The autopilot's course loop (its integral is compensated).
    speeds_mps : sequence of float, optional
        Airspeed per segment of ``path`` (the combined planner's per-step speeds), m/s.
    stall_s : float, optional
        No progress for this long ends the path with a ``"stall"`` issue, seconds. Default:
        two go-arounds of the turn circle at ``airspeed_mps``.

    Raises
    ------
    TypeError
        For any other keyword (a mistyped gain must not be ignored).
    ValueError
        For an empty path, non-positive speeds or radius, or a
        ``speeds_mps`` of the wrong length.
    """

    def __init__(self, path: Path, *, law: LateralLaw, airspeed_mps: float,
                 turn_radius_m: float, loop: CourseLoop,
                 speeds_mps: Sequence[float] | None = None,
                 stall_s: float | None = None) -> None:
        if not airspeed_mps > 0:
            raise ValueError(f"airspeed_mps must be positive, got {airspeed_mps!r}")
        if not turn_radius_m > 0:
            raise ValueError(f"turn_radius_m must be positive, got {turn_radius_m!r}")
        self.airspeed_mps = float(airspeed_mps)
        self.turn_radius_m = float(turn_radius_m)
        self.loop = loop
        self.law = law
        self.stall_s = (4.0 * math.pi * self.turn_radius_m / self.airspeed_mps
                        if stall_s is None else float(stall_s))
        self._comp = IntegralCompensator(loop)
        self._issues: list[GuidanceIssue] = []
        self._t_s = 0.0
        self._set_path(path, speeds_mps)

    @property
    def issues(self) -> tuple[GuidanceIssue, ...]:
        """Everything recorded so far (path geometry, overshoots, skips, stall), in order."""
        return tuple(self._issues) + tuple(self._seq.issues)

    @property
    def done(self) -> bool:
        """The end of the path has been passed (or the follower gave up on it)."""
        return self._seq.done

    @property
    def path(self) -> Path:
        """The path being followed, as given."""
        return self._seq.path

    @property
    def managed_path(self) -> Path:
        """The path actually followed: ``path`` with its corners filleted (no loiter)."""
        return self._seq.managed_path

    def replace_path(self, path: Path, speeds_mps: Sequence[float] | None = None) -> None:
        """Follow ``path`` from now on (replanning); issues so far are kept."""
        self._issues.extend(self._seq.issues)
        self._set_path(path, speeds_mps)

    def loiter(self, direction: int = 1, radius_m: float | None = None) -> Vec2:
        """Carry on past the end of the path round the circle the aircraft rolls straight
        into there (entered like a fillet; ``done`` still turns true at the path's end).

        Parameters
        ----------
        direction : int
            +1 left (counter-clockwise), -1 right.
        radius_m : float, optional
            Default (and minimum): the turn radius.

        Returns
        -------
        (float, float)
            The circle's centre, metres.
        """
        r = self.turn_radius_m if radius_m is None else float(radius_m)
        if direction not in (1, -1):
            raise ValueError(f"loiter direction must be +1 or -1, got {direction!r}")
        if r < self.turn_radius_m * (1 - 1e-6):
            raise ValueError(f"loiter radius {r:.2f} m is below the turn radius "
                             f"{self.turn_radius_m:.2f} m")
        seq = self._seq
        last = seq.segments[seq.last_path]
        end = last.geometry.end_m
        c = last.course_at(last.length_m)
        # The centre is on the inside of the turn: left of the course for a left orbit.
        centre = (end[0] - direction * r * math.cos(c), end[1] + direction * r * math.sin(c))
        seq.add_loiter(centre, r, direction)
        return centre

    def update(self, t_s: float, x_m: float, y_m: float, course_rad: float,
               groundspeed_mps: float) -> GuidanceCommand:
        """The command for the aircraft at ``(x_m, y_m)`` flying ``course_rad``.

        Parameters
        ----------
        t_s : float
            Simulated time, seconds (non-decreasing).
        x_m, y_m : float
            Position, metres east and north.
        course_rad : float
            Ground course, radians clockwise from north.
        groundspeed_mps : float
            Groundspeed, m/s.
        """
        self._t_s = t_s
        seq = self._seq
        loc = seq.locate(t_s, x_m, y_m)
        speeds = self._speeds
        if speeds is None:
            va = self.airspeed_mps
        else:
            k = len(speeds) - 1
            va = speeds[k if k < loc.src_segment else loc.src_segment]
        chi_c = self.law.course_cmd(t_s, seq, loc, course_rad, groundspeed_mps, va)
        # (within pi of the course: the compensator wraps what it commands)
        chi_c = self._comp.command(t_s, course_rad, chi_c)
        # tuple.__new__ directly: the named tuple's generated __new__ is one more Python call.
        return _new_tuple(GuidanceCommand, (chi_c, va, loc.xtrack_m, loc.s_m, loc.src_segment, loc.done))

    def _set_path(self, path: Path, speeds_mps: Sequence[float] | None) -> None:
        if speeds_mps is not None:
            speeds = tuple(float(v) for v in speeds_mps)
            if len(speeds) != len(path.segments):
                raise ValueError(f"speeds_mps has {len(speeds)} values for "
                                 f"{len(path.segments)} path segments")
            if not all(v > 0 for v in speeds):
                raise ValueError("speeds_mps must all be positive")
            self._speeds: tuple[float, ...] | None = speeds
        else:
            self._speeds = None
        self._seq = SegmentSequencer(path, self.turn_radius_m, t_s=self._t_s,
                                     stall_s=self.stall_s)


def make_law(guidance: str, loop: CourseLoop, turn_radius_m: float,
             l1_gains: L1Gains | None = None) -> LateralLaw:
    """The lateral law named ``guidance`` (:data:`GUIDANCE_LAWS`) with its default gains; the
    L1 law needs the aircraft's ``l1_gains``. Given them, the vector field is designed from
    them too (:meth:`VectorFieldLaw.designed`) instead of its hand-tuned constants."""
    if guidance == "l1":
        if l1_gains is None:
            raise ValueError("guidance 'l1' needs l1_gains (the aircraft's guidance.yaml)")
        return L1Law(l1_gains, loop)
    if guidance == "vector-field":
        if l1_gains is None:
            return VectorFieldLaw(loop, turn_radius_m)
        return VectorFieldLaw.designed(loop, turn_radius_m, l1_gains)
    raise ValueError(f"guidance must be one of {GUIDANCE_LAWS}, got {guidance!r}")


__all__ = ["GUIDANCE_LAWS", "GuidanceCommand", "GuidanceIssue", "LateralLaw", "PathFollower",
           "make_law", "wrap_pi"]
