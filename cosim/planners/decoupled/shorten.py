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
