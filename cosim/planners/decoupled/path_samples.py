"""Points of many arcs and planned paths at once: ``Arc.sample`` and
``Path.sample(line_step_m=None, arc_step_m=step)``, bit for bit.

A snapshot's paths are sampled twice, every 0.25 m along their arcs for the final zone check
and every metre for their waypoints; sampling path by path, or arc by arc, costs numpy calls
per segment, which on these few short paths cost more than the arithmetic. Here the
points of everything asked for are collected in Python (:class:`Samples`) and evaluated in
one batch of numpy calls.
"""

from __future__ import annotations

import math
from itertools import accumulate

import numpy as np

from cosim.planners.path import Arc, Line, Path


class Samples:
    """Arcs, paths and plain points, sampled into one array of polylines.

    Every output point is ``centre + radius * (cos(angle), sin(angle))``, the expression of
    ``Arc.sample``, with angles built in Python floats as ``np.linspace`` builds them
    (``k * (sweep / n)``, or ``k / n * sweep`` when that step underflows to zero;
    ``+ 0.0``; the last angle set to the sweep; then the start angle added): the same IEEE
    operations, so the same bits; cos and sin act elementwise in one call each. A plain
    point (a line end, a leg end) is its own "centre" with radius -0.0 and angle 0: the
    offset is then -0.0 in both coordinates, and ``x + -0.0`` is ``x`` for every ``x``.
    """

    def __init__(self) -> None:
        #: Per run of points sharing a circle: (radius, centre x, centre y), metres.
        self._circles: list[tuple[float, float, float]] = []
        #: Points in each run.
        self._runs: list[int] = []
        #: Angle of every point, radians.
        self._angles: list[float] = []
        #: Points of each polyline, in order.
        self.counts: list[int] = []

    def _arc(self, arc: Arc, n: int, first: int) -> None:
        """Points ``first`` .. ``n`` of ``arc`` cut in ``n`` chords."""
        sweep, start = arc.sweep_rad, arc.start_angle_rad
        step = sweep / n
        if step == 0:
            # linspace's branch for steps that underflow: divide first, then scale.
            self._angles.extend([start + (k / n * sweep + 0.0) for k in range(first, n)])
        else:
            self._angles.extend([start + (k * step + 0.0) for k in range(first, n)])
        self._angles.append(start + sweep)
        self._circles.append((arc.radius_m, arc.center_m[0], arc.center_m[1]))
        self._runs.append(n + 1 - first)

    def _point(self, x: float, y: float) -> None:
        self._circles.append((-0.0, x, y))
        self._runs.append(1)
        self._angles.append(0.0)

    def add_arcs(self, arcs: list[Arc], steps_m: list[float]) -> None:
        """One polyline per arc: ``arc.sample(step)``.

        Parameters
        ----------
        arcs : list of Arc
        steps_m : list of float
            Largest step along each arc, metres.
        """
        for a, s in zip(arcs, steps_m):
            n = max(1, math.ceil(a.length_m / s))
            self._arc(a, n, 0)
            self.counts.append(n + 1)

    def add_paths(self, paths: list[Path], arc_step_m: float) -> None:
        """One polyline per path: ``path.sample(line_step_m=None, arc_step_m=arc_step_m)``
        (arcs at most ``arc_step_m`` metres apart)."""
        for path in paths:
            at = len(self._angles)
            for i, s in enumerate(path.segments):
                # A segment after the first drops its first point (the previous segment's end).
                if isinstance(s, Line):
                    # Line.sample: start + f (end - start) at f = 0 and 1.
                    sx, sy = float(s.start_m[0]), float(s.start_m[1])
                    dx, dy = float(s.end_m[0]) - sx, float(s.end_m[1]) - sy
                    if i == 0:
                        self._point(sx + 0.0 * dx, sy + 0.0 * dy)
                    self._point(sx + 1.0 * dx, sy + 1.0 * dy)
                else:
                    self._arc(s, max(1, math.ceil(s.length_m / arc_step_m)), 0 if i == 0 else 1)
            self.counts.append(len(self._angles) - at)

    def add_legs(self, polylines_m: list[np.ndarray]) -> None:
        """One two-point polyline per leg of each polyline, in order."""
        for q in polylines_m:
            pts = q.tolist()
            for (ax, ay), (bx, by) in zip(pts, pts[1:]):
                self._point(ax, ay)
                self._point(bx, by)
                self.counts.append(2)

    def points(self) -> np.ndarray:
        """All the points, polyline after polyline, shape (N, 2), metres."""
        if not self._angles:
            return np.zeros((0, 2))
        circles = np.array(self._circles, dtype=float).repeat(self._runs, axis=0)
        angles = np.array(self._angles, dtype=float)
        trig = np.empty((len(angles), 2))
        np.cos(angles, out=trig[:, 0])
        np.sin(angles, out=trig[:, 1])
        return circles[:, 1:] + circles[:, :1] * trig


def arc_samples(arcs: list[Arc], steps_m: list[float]) -> tuple[np.ndarray, list[int]]:
    """Every arc sampled as ``arc.sample(step)``, all in one array, to the last bit
    (:class:`Samples`).

    Parameters
    ----------
    arcs : list of Arc
    steps_m : list of float
        Largest step along each arc, metres.

    Returns
    -------
    points : ndarray, shape (N, 2)
        The arcs' points one after the other.
    counts : list of int
        Points per arc (``n + 1`` for ``n`` chords).
    """
    s = Samples()
    s.add_arcs(arcs, steps_m)
    return s.points(), s.counts


def sample_paths(paths: list[Path], arc_step_m: float) -> tuple[np.ndarray, list[int]]:
    """Every path's ``sample(line_step_m=None, arc_step_m=arc_step_m)``, one after the other.

    Parameters
    ----------
    paths : list of Path
    arc_step_m : float
        Largest step along an arc, metres.

    Returns
    -------
    points : ndarray, shape (N, 2)
        The paths' points, path after path.
    counts : list of int
        Points of each path.
    """
    s = Samples()
    s.add_paths(paths, arc_step_m)
    return s.points(), s.counts


def waypoints_of(paths: list[Path], arc_step_m: float = 1.0) -> dict[Path, np.ndarray]:
    """``path.waypoints(arc_step_m)`` of every path, sampled in one batch.

    Returns
    -------
    dict
        Path -> its waypoints, shape (n, 2) (equal paths share one entry).
    """
    unique = list(dict.fromkeys(paths))
    pts, counts = sample_paths(unique, arc_step_m)
    return {p: pts[e - c:e] for p, e, c in zip(unique, accumulate(counts), counts)}
