"""Path geometry for the followers: lines and arcs with their constants precomputed, and
progress along a sequence of them.

Everything is plain floats so that the followers do pure-Python arithmetic per call (no
numpy, no shapely). Angles are mathematical (radians, counter-clockwise from east) like
:mod:`cosim.planners.path`, except the ``course`` values, which are clockwise from north.
"""

from __future__ import annotations

import math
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


def turns_between(segs: Sequence[ManagedSegment], i: int, origin_m: float,
                  starts_m: Sequence[float], ends_m: Sequence[float]) -> list[float]:
    """Course changes of the path (rad, clockwise), one per window from ``origin_m +
    starts_m[k]`` to ``origin_m + ends_m[k]`` metres past the start of segment ``i``: its
    curvature integrated, so that it is exact for any turn and zero across a sharp corner
    (which has no curvature to lead). Before the segment's start the path runs back through
    the segments before it (before the path's start, its first segment is extended); past the
    last segment the path is straight.

    Looking back matters at every join: a follower's preview window that starts behind the
    aircraft would otherwise see the new segment's curvature where the old one's is, and its
    feed-forward jump at the switch (an arc's 8 deg of turn lost in one step, 1 m behind the
    aircraft, when the mav85's L1 switches onto the leg after a 6.5 m arc).

    All the windows of a follower's tick in one call (11 of them): a call per window cost
    more in calls than in arithmetic. ``min``/``max`` are written as comparisons that pick
    the same operand as the builtins would, so each window's float is the same as summed
    alone.
    """
    n = len(segs)
    # A window within segment i (most are): the loop below would do just this.
    length_i = segs[i].length_m if i < n else -1.0
    rate_i = segs[i].course_rate_per_m if i < n else 0.0
    out = []
    for a_rel, b_rel in zip(starts_m, ends_m, strict=True):
        a_m = origin_m + a_rel
        b_m = origin_m + b_rel
        if 0.0 <= a_m < b_m <= length_i:
            out.append(0.0 + rate_i * (b_m - a_m))
            continue
        turn = 0.0
        if a_m < 0.0:
            turn = _turn_before(segs, i, a_m, b_m)
            a_m = 0.0
        k = i
        while k < n and b_m > a_m:
            seg = segs[k]
            length = seg.length_m
            if a_m < length:
                turn += seg.course_rate_per_m * ((length if length < b_m else b_m) - a_m)
            a_m -= length
            if 0.0 > a_m:
                a_m = 0.0
            b_m -= length
            k += 1
        out.append(turn)
    return out


def _turn_before(segs: Sequence[ManagedSegment], i: int, a_m: float, b_m: float) -> float:
    """The part of :func:`turns_between`'s window before the start of segment ``i`` (``a_m <
    0``), rad, summed from ``0.0`` in the same order."""
    turn = 0.0
    hi = 0.0 if 0.0 < b_m else b_m  # min(b_m, 0.0)
    end = 0.0  # the end of segment j, metres past the start of segment i
    j = i - 1
    while j >= 0 and hi > a_m:
        start = end - segs[j].length_m
        lo = start if start > a_m else a_m  # max(a_m, start)
        if hi > lo:
            turn += segs[j].course_rate_per_m * (hi - lo)
        if start < hi:
            hi = start
        end = start
        j -= 1
    if hi > a_m:
        turn += segs[0].course_rate_per_m * (hi - a_m)
    return turn
