"""Planned path geometry: straight lines and circular arcs, in the local frame (metres).

A :class:`Path` is what a planner hands to the guidance: the decoupled planner produces
lines joined by fillet arcs, the combined planner a polyline through its time-step points.

Angles inside this module are mathematical (radians, counter-clockwise from east); the
user-facing course convention (clockwise from north) is converted where it is shown.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Union

import numpy as np
from shapely.geometry import LineString

Vec2 = tuple[float, float]


@dataclass(frozen=True)
class Line:
    """A straight segment from ``start_m`` to ``end_m``."""

    start_m: Vec2
    end_m: Vec2

    @property
    def length_m(self) -> float:
        return math.hypot(self.end_m[0] - self.start_m[0], self.end_m[1] - self.start_m[1])

    def point_at(self, s_m: float) -> Vec2:
        """The point ``s_m`` metres from the start (clamped to the segment)."""
        L = self.length_m
        f = 0.0 if L == 0 else min(max(s_m / L, 0.0), 1.0)
        return (self.start_m[0] + f * (self.end_m[0] - self.start_m[0]),
                self.start_m[1] + f * (self.end_m[1] - self.start_m[1]))

    def sample(self, max_step_m: float | None = None) -> np.ndarray:
        """Points from start to end; with ``max_step_m``, at most that far apart."""
        n = 1 if max_step_m is None else max(1, math.ceil(self.length_m / max_step_m))
        f = np.linspace(0.0, 1.0, n + 1)[:, None]
        return np.asarray(self.start_m) + f * (np.asarray(self.end_m) - np.asarray(self.start_m))


@dataclass(frozen=True)
class Arc:
    """A circular arc.

    Attributes
    ----------
    center_m : (float, float)
        Centre of the circle, metres.
    radius_m : float
        Radius, metres.
    start_angle_rad : float
        Angle of the start point seen from the centre, counter-clockwise from east.
    sweep_rad : float
        Signed sweep: positive turns left (counter-clockwise), negative turns right.
    """

    center_m: Vec2
    radius_m: float
    start_angle_rad: float
    sweep_rad: float

    @property
    def length_m(self) -> float:
        return abs(self.sweep_rad) * self.radius_m

    @property
    def direction(self) -> int:
        """+1 for a left (counter-clockwise) turn, -1 for a right turn."""
        return 1 if self.sweep_rad >= 0 else -1

    def point_at(self, s_m: float) -> Vec2:
        s = min(max(s_m, 0.0), self.length_m)
        a = self.start_angle_rad + self.direction * s / self.radius_m
        return (self.center_m[0] + self.radius_m * math.cos(a),
                self.center_m[1] + self.radius_m * math.sin(a))

    @property
    def start_m(self) -> Vec2:
        return self.point_at(0.0)

    @property
    def end_m(self) -> Vec2:
        return self.point_at(self.length_m)

    def sample(self, max_step_m: float | None = 1.0) -> np.ndarray:
        step = 1.0 if max_step_m is None else max_step_m
        n = max(1, math.ceil(self.length_m / step))
        a = self.start_angle_rad + np.linspace(0.0, self.sweep_rad, n + 1)
        return np.column_stack((self.center_m[0] + self.radius_m * np.cos(a),
                                self.center_m[1] + self.radius_m * np.sin(a)))


Segment = Union[Line, Arc]


@dataclass(frozen=True)
class Path:
    """A continuous sequence of lines and arcs."""

    segments: tuple[Segment, ...]

    @classmethod
    def polyline(cls, points: Iterable[Vec2]) -> "Path":
        """Lines through ``points``, dropping repeated points."""
        pts = [tuple(map(float, p)) for p in points]
        segs: list[Segment] = []
        for a, b in zip(pts, pts[1:]):
            if math.hypot(b[0] - a[0], b[1] - a[1]) > 1e-9:
                segs.append(Line(a, b))  # type: ignore[arg-type]
        if not segs and pts:
            segs.append(Line(pts[0], pts[0]))  # type: ignore[arg-type]
        return cls(tuple(segs))

    @property
    def length_m(self) -> float:
        return float(sum(s.length_m for s in self.segments))

    @property
    def start_m(self) -> Vec2:
        return self.segments[0].start_m

    @property
    def end_m(self) -> Vec2:
        return self.segments[-1].end_m

    def waypoints(self, max_arc_step_m: float = 1.0) -> np.ndarray:
        """The points handed to the aircraft: segment ends, arcs sampled ``max_arc_step_m`` apart."""
        return self.sample(line_step_m=None, arc_step_m=max_arc_step_m)

    def sample(self, line_step_m: float | None = 1.0, arc_step_m: float = 1.0) -> np.ndarray:
        """Points along the whole path (lines every ``line_step_m``, or only their ends)."""
        parts = []
        for i, s in enumerate(self.segments):
            pts = s.sample(line_step_m) if isinstance(s, Line) else s.sample(arc_step_m)
            parts.append(pts if i == 0 else pts[1:])
        return np.vstack(parts) if parts else np.zeros((0, 2))

    def linestring(self, arc_step_m: float = 0.25) -> LineString:
        """The path as a shapely line (arcs sampled finely), for distances and intersections."""
        pts = self.sample(line_step_m=None, arc_step_m=arc_step_m)
        if len(pts) < 2:
            pts = np.vstack([pts, pts])
        return LineString(pts)

    def point_at(self, s_m: float) -> Vec2:
        for seg in self.segments:
            if s_m <= seg.length_m:
                return seg.point_at(s_m)
            s_m -= seg.length_m
        return self.end_m

    def arc_length_to(self, p: Vec2, arc_step_m: float = 0.25) -> float:
        """Distance along the path to the point of the path nearest ``p``."""
        from shapely.geometry import Point

        return float(self.linestring(arc_step_m).project(Point(p)))
