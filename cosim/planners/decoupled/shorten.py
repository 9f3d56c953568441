"""Line-of-sight shortening (``path_shrtng.m`` and ``shorten_paths.m``).

The roadmap path is split into ``split_segments`` parts per edge; from the start, the path
jumps to the farthest split node whose straight line clears every inflated no-fly zone and
every threat range, and repeats from there until the target. As in ``shorten_paths.m``, a
threat range the roadmap path itself crosses is shrunk to 99.5 % of the path's closest
approach, so that line of sight can still be found past a threat the path has to cross.
"""

from __future__ import annotations

import numpy as np
import shapely

from cosim.planners.decoupled.obstacles import Obstacles


def split_polyline(points_m: np.ndarray, parts: int) -> np.ndarray:
    """Every segment of ``points_m`` split into ``parts`` equal parts (end points kept)."""
    p = np.asarray(points_m, dtype=float).reshape(-1, 2)
    if len(p) < 2 or parts <= 1:
        return p.copy()
    f = (np.arange(parts) / parts)[None, :, None]
    inner = p[:-1, None, :] + f * (p[1:, None, :] - p[:-1, None, :])
    return np.vstack([inner.reshape(-1, 2), p[-1:]])


def los_threat_ranges(raw_m: np.ndarray, obst: Obstacles) -> np.ndarray:
    """Threat ranges used for line of sight, shrunk where the roadmap path crosses them."""
    ranges = obst.threat_range_m.copy()
    if len(ranges) == 0:
        return ranges
    line = shapely.linestrings(raw_m) if len(raw_m) > 1 else shapely.points(raw_m[0])
    d = shapely.distance(line, shapely.points(obst.threat_xy_m))
    inside = d < ranges
    ranges[inside] = 0.995 * d[inside]
    return ranges


def los_blocked(obst: Obstacles, a_m: np.ndarray, b_m: np.ndarray, threat_ranges_m: np.ndarray
                ) -> np.ndarray:
    """Per segment: does it touch an inflated zone, or come within a threat's range?"""
    b = np.asarray(b_m, dtype=float).reshape(-1, 2)
    a = np.broadcast_to(np.asarray(a_m, dtype=float), b.shape)
    return obst.los.blocked(a, b, obst.los_radii(threat_ranges_m))


def shorten(raw_m: np.ndarray, obst: Obstacles, split_segments: int) -> tuple[np.ndarray, bool]:
    """Shorten a roadmap path by line of sight.

    Parameters
    ----------
    raw_m : ndarray, shape (n, 2)
        The roadmap path's nodes, start to goal, metres.
    obst : Obstacles
    split_segments : int
        Parts each edge is split into (the thesis: 10).

    Returns
    -------
    points : ndarray, shape (m, 2)
        The shortened polyline.
    clear : bool
        False if some step had no line of sight and had to follow the roadmap edge, which
        then crosses an obstacle.
    """
    raw = np.asarray(raw_m, dtype=float).reshape(-1, 2)
    pts = split_polyline(raw, split_segments)
    keep = np.ones(len(pts), dtype=bool)
    keep[1:] = np.any(np.abs(np.diff(pts, axis=0)) > 1e-12, axis=1)
    pts = pts[keep]
    if len(pts) < 2:
        return pts, True
    ranges = los_threat_ranges(raw, obst)
    out, a, clear = [0], 0, True
    n = len(pts)
    while a < n - 1:
        cand = np.arange(n - 1, a, -1)
        hit = los_blocked(obst, pts[a], pts[cand], ranges)
        free = np.flatnonzero(~hit)
        if len(free):
            a = int(cand[free[0]])
        else:
            a += 1
            clear = False
        out.append(a)
    return pts[out], clear


#: Fractions tried for each corner move, from the neighbour (or the chord) back to the corner.
_PULL = np.linspace(0.0, 1.0, 17)[:-1]


def tighten(points_m: np.ndarray, obst: Obstacles, threat_ranges_m: np.ndarray,
            sweeps: int = 10, tol_m: float = 1e-3) -> np.ndarray:
    """Pull a line-of-sight path taut (beyond the thesis).

    Greedy line of sight can only jump between the roadmap path's nodes, which lie where the
    Voronoi diagram put them, often far from the zone the path goes around. Each corner ``v``
    between ``a`` and ``b`` is replaced by the shortest clear choice among points slid along
    its legs (``a``-``v`` or ``v``-``b``, keeping one leg on the old path) and points moved
    towards the chord ``a``-``b``; by the triangle inequality every move shortens the path,
    and the path keeps its side of every obstacle, so the roadmap still decides the route.
    """
    p = np.asarray(points_m, dtype=float).copy()
    f = _PULL[:, None]
    radii = obst.los_radii(threat_ranges_m)
    starts = np.empty((4 * len(f), 2))
    ends = np.empty((4 * len(f), 2))
    for _ in range(sweeps):
        gained = 0.0
        j = 1
        while j < len(p) - 1:
            a, v, b = p[j - 1], p[j], p[j + 1]
            ab = b - a
            L2 = float(ab @ ab)
            t = 0.0 if L2 == 0.0 else min(max(float((v - a) @ ab) / L2, 0.0), 1.0)
            w = a + t * ab
            slide_a = a + f * (v - a)      # new leg to b must clear
            slide_b = b + f * (v - b)      # new leg from a must clear
            pull = w + f * (v - w)         # both new legs must clear
            n = len(f)
            starts[:n], starts[n:3 * n], starts[3 * n:] = slide_a, a, pull
            ends[:n], ends[n:2 * n], ends[2 * n:3 * n], ends[3 * n:] = b, slide_b, pull, b
            hit = obst.los.blocked(starts, ends, radii)
            ok = np.concatenate([~hit[:n], ~hit[n:2 * n], ~(hit[2 * n:3 * n] | hit[3 * n:])])
            cand = np.vstack([slide_a, slide_b, pull])
            length = np.hypot(*(cand - a).T) + np.hypot(*(b - cand).T)
            length[~ok] = np.inf
            k = int(np.argmin(length))
            old = float(np.hypot(*(v - a)) + np.hypot(*(b - v)))
            if not np.isfinite(length[k]) or length[k] >= old - 1e-9:
                j += 1
                continue
            gained += old - float(length[k])
            c = cand[k]
            if np.hypot(*(c - a)) < 1e-9 or np.hypot(*(c - b)) < 1e-9 or _collinear(a, c, b):
                p = np.delete(p, j, axis=0)
                continue
            p[j] = c
            j += 1
        if gained < tol_m:
            break
    return p


def _collinear(a: np.ndarray, c: np.ndarray, b: np.ndarray) -> bool:
    u, w = c - a, b - c
    return abs(u[0] * w[1] - u[1] * w[0]) <= 1e-9 * max(np.hypot(*u) * np.hypot(*w), 1e-12) and u @ w >= 0
