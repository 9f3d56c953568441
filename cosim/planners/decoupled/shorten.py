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

from cosim.planners.decoupled.obstacles import DIRECT_PAIRS, Obstacles, point_segment_distance


#: Nodes tested per round when looking for the farthest visible one.
LOS_CHUNK = 12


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
    # The path's distance to each threat, as shapely.distance of its line (the minimum over
    # its segments of GEOS's point-to-segment distance), without building the line.
    a = raw_m[:-1] if len(raw_m) > 1 else raw_m[:1]
    b = raw_m[1:] if len(raw_m) > 1 else raw_m[:1]
    c = obst.threat_xy_m
    d = point_segment_distance(a[:, 0, None], a[:, 1, None], b[:, 0, None], b[:, 1, None],
                               c[:, 0], c[:, 1]).min(axis=0)
    inside = d < ranges
    ranges[inside] = 0.995 * d[inside]
    return ranges


def shorten_many(raws_m: list[np.ndarray], obst: Obstacles, split_segments: int
                 ) -> list[tuple[np.ndarray, bool, np.ndarray]]:
    """Shorten roadmap paths by line of sight, all paths stepping together.

    Parameters
    ----------
    raws_m : list of ndarray, shape (n, 2)
        Roadmap paths' nodes, start to goal, metres (each non-empty).
    obst : Obstacles
    split_segments : int
        Parts each edge is split into (the thesis: 10).

    Returns
    -------
    list of (points, clear, threat_ranges)
        The shortened polyline; ``clear`` is False if some step had no line of sight and had
        to follow the roadmap edge (which then crosses an obstacle); the threat ranges used
        for line of sight (shrunk where the roadmap path crosses a range).
    """
    if not raws_m:
        return []
    pts_l, ranges_l = [], []
    for raw in raws_m:
        raw = np.asarray(raw, dtype=float).reshape(-1, 2)
        pts = split_polyline(raw, split_segments)
        keep = np.ones(len(pts), dtype=bool)
        keep[1:] = np.any(np.abs(np.diff(pts, axis=0)) > 1e-12, axis=1)
        pts_l.append(pts[keep])
        ranges_l.append(los_threat_ranges(raw, obst))
    m = len(pts_l)
    # Every line of sight joins two of a path's points: only obstacles touching their convex
    # hull can block it.
    lens = np.array([len(p) for p in pts_l], dtype=int)
    radii = np.array([obst.los_radii(r) for r in ranges_l], dtype=float).reshape(m, -1)
    pts = np.vstack(pts_l)
    base = np.concatenate([[0], np.cumsum(lens)[:-1]])
    pos = np.zeros(m, dtype=int)
    # The farthest visible node is looked for in chunks from the goal backwards: the first
    # chunk with a visible node holds the farthest one, and most steps end in the first chunk.
    hi = lens - 1
    clear = np.ones(m, dtype=bool)
    active = lens >= 2
    moves_c, moves_p = [np.zeros(m, dtype=int) + np.arange(m)], [np.zeros(m, dtype=int)]
    # The regions' obstacles are found once, unless the problem is small enough to test all.
    # A round tests at most LOS_CHUNK * m segments, so below that size blocked_grouped tests
    # them directly and never looks at the regions: the hulls are then not built at all.
    if LOS_CHUNK * m * len(obst.los.radii_m) > DIRECT_PAIRS:
        hulls = shapely.convex_hull(shapely.multipoints(np.vstack(pts_l), indices=np.repeat(np.arange(m), lens)))
        members = obst.los.region_members(hulls, radii)
    else:
        hulls, members = np.full(m, None, dtype=object), None
    while active.any():
        idx = np.flatnonzero(active)
        lo = np.maximum(pos[idx] + 1, hi[idx] - LOS_CHUNK + 1)
        cnt = hi[idx] - lo + 1
        rep = np.repeat(np.arange(len(idx)), cnt)
        local = lo[rep] + np.arange(len(rep)) - np.repeat(np.cumsum(cnt) - cnt, cnt)
        c = idx[rep]
        hit = obst.los.blocked_grouped(pts[base[c] + pos[c]], pts[base[c] + local], c, hulls, radii,
                                       members)
        best = np.full(len(idx), -1)
        np.maximum.at(best, rep, np.where(hit, -1, local))
        found = best >= 0
        retry = ~found & (lo > pos[idx] + 1)
        forced = ~found & ~retry
        hi[idx[retry]] = lo[retry] - 1
        step = idx[found | forced]
        pos[idx[found]] = best[found]
        pos[idx[forced]] += 1
        clear[idx[forced]] = False
        hi[step] = lens[step] - 1
        moves_c.append(step)
        moves_p.append(pos[step].copy())
        active[step[pos[step] >= lens[step] - 1]] = False
    mc = np.concatenate(moves_c)
    mp = np.concatenate(moves_p)
    order = np.argsort(mc, kind="stable")
    mc, mp = mc[order], mp[order]
    cuts = np.searchsorted(mc, np.arange(m + 1))
    return [(pts_l[k][mp[cuts[k]:cuts[k + 1]]] if lens[k] >= 2 else pts_l[k], bool(clear[k]), ranges_l[k])
            for k in range(m)]


def shorten(raw_m: np.ndarray, obst: Obstacles, split_segments: int) -> tuple[np.ndarray, bool]:
    """One path through :func:`shorten_many`: the shortened polyline and ``clear``."""
    pts, clear, _ = shorten_many([raw_m], obst, split_segments)[0]
    return pts, clear
