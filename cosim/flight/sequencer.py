"""Segment sequencing: which managed segment the aircraft is on, and where along it.

Segments are switched by half-plane tests (a line is passed when the aircraft's projection
passes its end; an arc when its unwrapped angular progress passes its sweep, which is the
half-plane through the centre and the arc's end but safe for sweeps over 180 deg). A
segment passed far off the path, segments passed in one step and a stall (no progress along
the path for ``stall_s``) are recorded as :class:`GuidanceIssue`; a stall also ends the path,
so every follower terminates. After the end, with nothing to follow, the sequencer hands out
the straight line on along the final course (:func:`hold_line`).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from cosim.flight.path_geometry import ManagedSegment, PathTurns, clamp, hold_line, wrap_pi
from cosim.flight.path_manager import GuidanceIssue, manage, managed_path
from cosim.planners.path import Arc, Line, Path

Vec2 = tuple[float, float]
_new_tuple = tuple.__new__

#: Sweep of the loiter circle, rad: a million turns, which is to say until replaced.
LOITER_SWEEP_RAD = 2.0e6 * math.pi
#: Progress along the path below this in ``stall_s`` counts as none, metres.
STALL_PROGRESS_M = 0.5
#: Passing a segment end farther than this from the path is an overshoot issue, metres.
MISS_TOL_M = 2.0


class Location(NamedTuple):
    """Where the aircraft is relative to the path at one step.

    An immutable named tuple rather than a frozen dataclass: one is built per UAV per
    guidance tick, and a frozen dataclass costs about 0.5 us more to build (each field set
    through ``object.__setattr__``).

    Attributes
    ----------
    managed_index : int
        Index of the managed segment flown (past the last one while holding).
    segment : ManagedSegment
        That segment (the hold line after the end).
    along_m : float
        Distance along it, metres, unclamped (an arc's: angular progress times radius).
    xtrack_m : float
        Signed cross-track, metres, positive right of the path.
    s_m : float
        Progress along the *input* path (the planner's arc length), metres.
    src_segment : int
        Index of the input-path segment flown.
    done : bool
        The end of the path is behind (or the follower gave up: a stall).
    """

    managed_index: int
    segment: ManagedSegment
    along_m: float
    xtrack_m: float
    s_m: float
    src_segment: int
    done: bool


class SegmentSequencer:
    """The managed segments of one path and the aircraft's progress along them.

    Parameters
    ----------
    path : Path
        The planned path; its corners are filleted at ``turn_radius_m``.
    turn_radius_m : float
        The plan's turn radius, metres.
    t_s : float
        Time stamped on the geometry issues, seconds.
    stall_s : float
        No progress along the path for this long ends it with a ``"stall"`` issue, seconds.
    stall_progress_m, miss_tol_m : float
        Progress that does not count, metres; passing a segment end farther than this off
        the path records an ``"overshoot"``, metres.
    """

    def __init__(self, path: Path, turn_radius_m: float, *, t_s: float, stall_s: float,
                 stall_progress_m: float = STALL_PROGRESS_M,
                 miss_tol_m: float = MISS_TOL_M) -> None:
        if not path.segments:
            raise ValueError("cannot follow an empty path")
        self.path = path
        self.turn_radius_m = float(turn_radius_m)
        self.stall_s = float(stall_s)
        self.stall_progress_m = float(stall_progress_m)
        self.miss_tol_m = float(miss_tol_m)
        self.segments, geometry = manage(path, self.turn_radius_m, t_s)
        self.issues: list[GuidanceIssue] = list(geometry)
        #: The path's turn and its integral along it (the followers' preview).
        self.turns = PathTurns(self.segments)
        self._starts_m = self.turns.starts_m
        self._i = 0
        #: Index of the path's last managed segment (a loiter circle may follow it).
        self.last_path = len(self.segments) - 1
        self._done = False
        self._hold: ManagedSegment | None = None
        self._theta_prev = 0.0
        self._progress_rad = 0.0
        self._entered = False
        self._best_s_m = -math.inf
        self._t_best_s = 0.0

    @property
    def done(self) -> bool:
        return self._done

    @property
    def managed_path(self) -> Path:
        """The path flown: the input with its corners filleted (no loiter)."""
        return managed_path(self.segments[:self.last_path + 1])

    def path_length_m(self) -> float:
        """Length of the filleted path, metres."""
        k = self.last_path
        return self._starts_m[k] + self.segments[k].length_m

    @property
    def holding(self) -> bool:
        """Past the end of the path (or given up on it), flying the straight hold line: no
        turn is ahead."""
        return self._hold is not None

    def add_loiter(self, center_m: Vec2, radius_m: float, direction: int) -> None:
        """Carry on round a circle after the end of the path (previewed like a fillet)."""
        end = self.segments[self.last_path].geometry.end_m
        start = math.atan2(end[1] - center_m[1], end[0] - center_m[0])
        arc = Arc(center_m, radius_m, start, direction * LOITER_SWEEP_RAD)
        n_src = len(self.path.segments) - 1
        del self.segments[self.last_path + 1:]
        self.segments.append(ManagedSegment(arc, n_src, n_src, self.path.length_m, 1.0))
        self.turns = PathTurns(self.segments)
        self._starts_m = self.turns.starts_m
        if self._hold is not None and self._i == self.last_path:
            # Already past the end and holding: start circling from here.
            self._hold = None
            self._i = self.last_path + 1
            self._entered = False

    def locate(self, t_s: float, x_m: float, y_m: float) -> Location:
        """Advance past every segment behind the aircraft and locate it on the current one."""
        if self._hold is not None:
            along, e = self._locate(self._hold, x_m, y_m)
            return self._location(self.last_path + 1, self._hold, along, e)
        segs = self.segments
        i = self._i
        seg = segs[i]
        along, e = self._locate(seg, x_m, y_m)
        entered_now = False
        while along >= seg.length_m or seg.length_m == 0.0:
            self._passed(t_s, seg, e, entered_now, x_m, y_m)
            if i >= self.last_path:
                self._done = True  # the end of the path is behind
            if i == len(segs) - 1:
                self._hold = hold_line(seg)
                self._entered = False
                along, e = self._locate(self._hold, x_m, y_m)
                return self._location(i + 1, self._hold, along, e)
            i += 1
            seg = segs[i]
            self._enter(seg, x_m, y_m)
            along, e = self._locate(seg, x_m, y_m)
            entered_now = True
        self._i = i
        # The stall check and the location both want the distance along clamped to the segment.
        length = seg.length_m
        s_local = along if along < length else length
        s_local = s_local if s_local > 0.0 else 0.0
        self._check_stall(t_s, i, seg, s_local, x_m, y_m)
        if self._hold is not None:
            along, e = self._locate(self._hold, x_m, y_m)
            return self._location(self.last_path + 1, self._hold, along, e)
        return self._location(i, seg, along, e, s_local)

    # --- internals -----------------------------------------------------------------------

    def _location(self, i: int, seg: ManagedSegment, along: float, e: float,
                  s_local: float | None = None) -> Location:
        """The location at ``along`` on ``seg`` (``s_local``: ``along`` clamped to it, if known)."""
        if s_local is None:
            s_local = clamp(along, 0.0, seg.length_m)
        # tuple.__new__ directly: the named tuple's generated __new__ is one more Python call.
        return _new_tuple(Location, (i, seg, along, e, seg.src_s0_m + seg.src_scale * s_local,
                                     seg.src_index(s_local), self._done))

    def _passed(self, t_s: float, seg: ManagedSegment, e: float, entered_now: bool,
                x_m: float, y_m: float) -> None:
        if abs(e) > self.miss_tol_m:
            self._issue(t_s, seg, "overshoot",
                        f"passed the end of segment {seg.src_b} {abs(e):.1f} m off the path",
                        (x_m, y_m))
        elif entered_now:
            self._issue(t_s, seg, "skipped",
                        f"segment {seg.src_b} was behind the aircraft when it got there",
                        (x_m, y_m))

    def _enter(self, seg: ManagedSegment, x_m: float, y_m: float) -> None:
        """Start the angular bookkeeping of an arc (first step on it)."""
        self._entered = True
        if seg.is_arc:
            th = math.atan2(y_m - seg.y0_m, x_m - seg.x0_m)
            self._theta_prev = th
            self._progress_rad = wrap_pi(seg.direction * (th - seg.start_angle_rad))

    def _locate(self, seg: ManagedSegment, x_m: float, y_m: float) -> tuple[float, float]:
        """Along-segment distance (unclamped) and signed cross-track (right +), metres."""
        if not self._entered:
            self._enter(seg, x_m, y_m)
        dx = x_m - seg.x0_m
        dy = y_m - seg.y0_m
        if not seg.is_arc:
            return dx * seg.ux + dy * seg.uy, dx * seg.uy - dy * seg.ux
        th = math.atan2(dy, dx)
        self._progress_rad += wrap_pi(seg.direction * (th - self._theta_prev))
        self._theta_prev = th
        # Left turns have the centre on the left: outside the circle is right of the path.
        return (self._progress_rad * seg.radius_m,
                seg.direction * (math.hypot(dx, dy) - seg.radius_m))

    def _check_stall(self, t_s: float, i: int, seg: ManagedSegment, s_local_m: float,
                     x_m: float, y_m: float) -> None:
        """A stall ends the path; ``s_local_m`` is the distance along ``seg``, clamped to it."""
        s = self._starts_m[i] + s_local_m
        if s > self._best_s_m + self.stall_progress_m or self._best_s_m == -math.inf:
            self._best_s_m = s
            self._t_best_s = t_s
        elif t_s - self._t_best_s > self.stall_s:
            self._issue(t_s, seg, "stall",
                        f"no progress along the path for {t_s - self._t_best_s:.1f} s "
                        f"(at {s:.1f} m of {self.path_length_m():.1f} m "
                        f"of the filleted path); giving up", (x_m, y_m))
            self._done = True
            self._hold = hold_line(seg) if not seg.is_arc else _tangent_hold(seg, s_local_m)
            self._entered = False

    def _issue(self, t_s: float, seg: ManagedSegment, kind: str, detail: str,
               where: Vec2) -> None:
        self.issues.append(GuidanceIssue(t_s, seg.src_b, kind, detail,
                                         (float(where[0]), float(where[1]))))


def _tangent_hold(seg: ManagedSegment, along_m: float) -> ManagedSegment:
    """Holding after a stall on an arc: the line along the arc's tangent where it stalled."""
    s = clamp(along_m, 0.0, seg.length_m)
    p = seg.geometry.point_at(s)
    c = seg.course_at(s)
    return hold_line(ManagedSegment(Line(p, (p[0] + 1e-3 * math.sin(c),
                                             p[1] + 1e-3 * math.cos(c))),
                                    seg.src_b, seg.src_b, seg.src_s0_m, 0.0))
