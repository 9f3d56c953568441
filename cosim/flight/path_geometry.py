"""Path geometry for the followers: lines and arcs with their constants precomputed, and
progress along a sequence of them.

Everything is plain floats so that the followers do pure-Python arithmetic per call (no
numpy, no shapely). Angles are mathematical (radians, counter-clockwise from east) like
:mod:`cosim.planners.path`, except the ``course`` values, which are clockwise from north.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from typing import Sequence

from cosim.planners.path import Arc, Line

_PI = math.pi
_TWO_PI = 2.0 * math.pi


def wrap_pi(a: float) -> float:
    """``a`` wrapped to [-pi, pi), radians."""
    return (a + _PI) % _TWO_PI - _PI


def clamp(x: float, lo: float, hi: float) -> float:
    """``max(lo, min(hi, x))``, exactly (ties and NaN alike), in one call instead of two.

    The followers clamp several times per UAV per guidance tick, and a call of the builtin
    ``min`` or ``max`` costs about twice a Python comparison chain.
    """
    m = x if x < hi else hi
    return m if m > lo else lo


class ManagedSegment:
    """One line or arc to follow, with its constants precomputed (internal, mutable-free).

    Attributes
    ----------
    is_arc : bool
    length_m : float
    x0_m, y0_m : float
        Line: start point. Arc: centre.
    ux, uy : float
        Line: unit direction (east, north components).
    course_rad : float
        Line: course, clockwise from north.
    radius_m, start_angle_rad, direction, sweep_abs_rad : float, float, int, float
        Arc: radius, math angle of the start point, +1 left (CCW) / -1 right, |sweep|.
    src_a, src_b : int
        Input-path segment index for the first and second half of the segment (they differ
        only for a fillet arc, which replaces the end of one line and the start of the next).
    src_s0_m, src_scale : float
        Input-path arc length at local ``s`` is ``src_s0_m + src_scale * s``.
    course_rate_per_m : float
        Change of the path's course (clockwise) per metre along it, rad/m: the signed
        curvature, 0 on lines.
    """

    __slots__ = ("is_arc", "length_m", "x0_m", "y0_m", "ux", "uy", "course_rad", "radius_m",
                 "start_angle_rad", "direction", "sweep_abs_rad", "src_a", "src_b",
                 "src_s0_m", "src_scale", "geometry", "course_rate_per_m")

    def __init__(self, geometry: Line | Arc, src_a: int, src_b: int, src_s0_m: float,
                 src_scale: float) -> None:
        self.geometry = geometry
        self.src_a = src_a
        self.src_b = src_b
        self.src_s0_m = src_s0_m
        self.src_scale = src_scale
        self.length_m = geometry.length_m
        if isinstance(geometry, Arc):
            self.is_arc = True
            self.x0_m, self.y0_m = geometry.center_m
            self.radius_m = geometry.radius_m
            self.start_angle_rad = geometry.start_angle_rad
            self.direction = geometry.direction
            self.sweep_abs_rad = abs(geometry.sweep_rad)
            self.ux = self.uy = self.course_rad = 0.0
            # Clockwise course: a left (counter-clockwise) turn decreases it.
            self.course_rate_per_m = -self.direction / self.radius_m
        else:
            self.is_arc = False
            self.x0_m, self.y0_m = geometry.start_m
            L = self.length_m
            dx = geometry.end_m[0] - geometry.start_m[0]
            dy = geometry.end_m[1] - geometry.start_m[1]
            # A zero-length line (a single-point path) gets a north direction: any will do.
            self.ux, self.uy = (dx / L, dy / L) if L > 0 else (0.0, 1.0)
            self.course_rad = math.atan2(self.ux, self.uy)
            self.radius_m = self.start_angle_rad = self.sweep_abs_rad = 0.0
            self.direction = 0
            self.course_rate_per_m = 0.0

    def course_at(self, s_m: float) -> float:
        """Course of the path (rad, clockwise from north) at local arc length ``s_m``."""
        if not self.is_arc:
            return self.course_rad
        a = self.start_angle_rad + self.direction * s_m / self.radius_m
        # The tangent's math angle is a + dir*pi/2; course = pi/2 - math angle.
        return math.pi / 2 - a - self.direction * (math.pi / 2)

    def src_index(self, s_m: float) -> int:
        return self.src_a if s_m < 0.5 * self.length_m else self.src_b


def hold_line(seg: ManagedSegment, length_m: float = 1.0e6) -> ManagedSegment:
    """The straight line on from the end of ``seg`` along its final course (flown once the
    path is over and nothing follows it)."""
    end = seg.geometry.end_m
    c = seg.course_at(seg.length_m)
    far = (end[0] + length_m * math.sin(c), end[1] + length_m * math.cos(c))
    return ManagedSegment(Line(end, far), seg.src_b, seg.src_b, seg.src_s0_m
                          + seg.src_scale * seg.length_m, 0.0)


class PathTurns:
    """The path's course change from its start, ``theta(s)`` (rad, clockwise), and its integral
    ``I(s)`` (rad m), at any distance ``s`` along a sequence of managed segments.

    ``theta`` is the curvature integrated, so that the turn between two distances is exact
    for any turn and zero across a sharp corner (which has no curvature to lead); before the
    path's start the first segment is extended, past the last segment the path is straight.
    Both are tabulated at the segments' starts, so that each evaluation is a bisection and a
    few products: the followers' preview takes every window of a tick, and the mean course over
    one, as differences of these (:mod:`cosim.flight.preview`) instead of walking the segments
    per window and integrating by quadrature.

    Looking back matters at every join: a follower's preview window that starts behind the
    aircraft would otherwise see the new segment's curvature where the old one's is, and its
    feed-forward jump at the switch (an arc's 8 deg of turn lost in one step, 1 m behind the
    aircraft, when the mav85's L1 switches onto the leg after a 6.5 m arc).

    Parameters
    ----------
    segments : sequence of ManagedSegment
        The path, in order (at least one segment).
    """

    __slots__ = ("starts_m", "_theta0", "_int0", "_rate", "_end_m", "_theta_end", "_int_end",
                 "_next_turn_m", "_run")

    def __init__(self, segments: Sequence[ManagedSegment]) -> None:
        if not segments:
            raise ValueError("PathTurns of no segments")
        #: Distance along the path to each segment's start, metres.
        self.starts_m: list[float] = []
        self._theta0: list[float] = []
        self._int0: list[float] = []
        self._rate: list[float] = []
        s = theta = integral = 0.0
        for seg in segments:
            rate, length = seg.course_rate_per_m, seg.length_m
            self.starts_m.append(s)
            self._theta0.append(theta)
            self._int0.append(integral)
            self._rate.append(rate)
            integral += length * (theta + 0.5 * rate * length)
            theta += rate * length
            s += length
        self._end_m, self._theta_end, self._int_end = s, theta, integral
        #: Per segment, where the first curved segment at or after it starts, metres (inf:
        #: none; zero-length ones turn nothing).
        self._next_turn_m = [math.inf] * len(segments)
        nxt = math.inf
        for k in range(len(segments) - 1, -1, -1):
            if self._rate[k] != 0.0 and segments[k].length_m > 0.0:
                nxt = self.starts_m[k]
            self._next_turn_m[k] = nxt
        #: The last straight stretch :meth:`straight` found, ``[lo, hi)`` metres, ``hi`` the
        #: next turn's start: every distance in it has that answer without a bisection.
        self._run = (math.inf, -math.inf)

    def straight(self, s0_m: float, s1_m: float) -> bool:
        """Whether the path has no curvature from ``s0_m`` to ``s1_m`` metres along it (then
        every window between them turns 0)."""
        if s0_m >= self._end_m:
            return True
        lo, hi = self._run
        if lo <= s0_m < hi:
            # (Every segment starting in [lo, hi) is straight and has the same next turn.)
            return hi >= s1_m
        k = bisect_right(self.starts_m, s0_m) - 1
        if k < 0:
            k = 0
        if self._rate[k] != 0.0:
            return False
        hi = self._next_turn_m[k]
        self._run = (self.starts_m[k] if k > 0 else -math.inf, hi)
        return hi >= s1_m

    def at(self, s_m: float) -> tuple[float, float]:
        """``(theta(s_m), I(s_m))``: the course change from the path's start to ``s_m`` metres
        along it (rad, clockwise) and its integral from the start (rad m)."""
        if s_m >= self._end_m:
            return self._theta_end, self._int_end + self._theta_end * (s_m - self._end_m)
        # The last segment starting at or before s_m (zero-length ones are skipped).
        k = bisect_right(self.starts_m, s_m) - 1
        if k < 0:
            k = 0
        u = s_m - self.starts_m[k]
        rate, theta0 = self._rate[k], self._theta0[k]
        return theta0 + rate * u, self._int0[k] + u * (theta0 + 0.5 * rate * u)
