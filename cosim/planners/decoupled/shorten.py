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

from cosim.planners.decoupled.obstacles import Obstacles, lines_of

#: Nodes tested per round when looking for the farthest visible one.
LOS_CHUNK = 12


def split_polyline(points_m: np.ndarray, parts: int) -> np.ndarray:
    """Every segment of ``points_m`` split into ``parts`` equal parts (end points kept,
    repeated points dropped)."""
    p = np.asarray(points_m, dtype=float).reshape(-1, 2)
    if len(p) >= 2 and parts > 1:
        f = (np.arange(parts) / parts)[None, :, None]
        inner = p[:-1, None, :] + f * (p[1:, None, :] - p[:-1, None, :])
        p = np.vstack([inner.reshape(-1, 2), p[-1:]])
    keep = np.ones(len(p), dtype=bool)
    keep[1:] = np.any(np.abs(np.diff(p, axis=0)) > 1e-12, axis=1)
    return p[keep]


def los_threat_ranges(raws_m: list[np.ndarray], obst: Obstacles) -> np.ndarray:
    """Threat ranges used for line of sight by each roadmap path, shape (paths, T): shrunk
    to 99.5 % of the path's closest approach where the path crosses a range."""
    ranges = np.broadcast_to(obst.threat_range_m, (len(raws_m), len(obst.threat_range_m))).copy()
    if ranges.size == 0:
        return ranges
    lines = lines_of(raws_m)
    d = shapely.distance(lines[:, None], obst.threats.points[None, :])
    inside = d < ranges
    ranges[inside] = 0.995 * d[inside]
    return ranges


def shorten_many(raws_m: list[np.ndarray], obst: Obstacles, split_segments: int
                 ) -> list[tuple[np.ndarray, bool, np.ndarray]]:
    """Shorten roadmap paths by line of sight.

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
    raws = [np.asarray(r, dtype=float).reshape(-1, 2) for r in raws_m]
    ranges = los_threat_ranges(raws, obst)
    pts = [split_polyline(r, split_segments) for r in raws]
    radii = np.concatenate([np.broadcast_to(obst.inflated.radii_m, (len(pts), len(obst.inflated.radii_m))),
                            ranges], axis=1)
    moves, clear = _walk(pts, radii, obst)
    return [(p[mv], ok, rg) for p, mv, ok, rg in zip(pts, moves, clear, ranges, strict=True)]


def _walk(pts_l: list[np.ndarray], radii: np.ndarray, obst: Obstacles) -> tuple[list[np.ndarray], list[bool]]:
    """The line-of-sight walk of every path, all paths stepping together.

    From each path's current node, the farthest node with a clear line is looked for in
    chunks of :data:`LOS_CHUNK` from the goal backwards: the first chunk with a visible node
    holds the farthest one, and most steps end in the first chunk. A step with no visible
    node follows the roadmap edge to the next node (the path is then not clear).

    Returns
    -------
    moves : list of ndarray of int
        Per path, the indices of the nodes it keeps (the first and the last included).
    clear : list of bool
    """
    m = len(pts_l)
    lens = np.array([len(p) for p in pts_l], dtype=int)
    pts = np.vstack(pts_l)
    base = np.concatenate([[0], np.cumsum(lens)[:-1]])
    pos = np.zeros(m, dtype=int)
    hi = lens - 1
    clear = np.ones(m, dtype=bool)
    active = lens >= 2
    moves_c, moves_p = [np.arange(m)], [np.zeros(m, dtype=int)]
    while active.any():
        idx = np.flatnonzero(active)
        lo = np.maximum(pos[idx] + 1, hi[idx] - LOS_CHUNK + 1)
        cnt = hi[idx] - lo + 1
        rep = np.repeat(np.arange(len(idx)), cnt)
        local = lo[rep] + np.arange(len(rep)) - np.repeat(np.cumsum(cnt) - cnt, cnt)
        c = idx[rep]
        hit = obst.los.blocked(pts[base[c] + pos[c]], pts[base[c] + local], radii[c])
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
    return [mp[cuts[k]:cuts[k + 1]] for k in range(m)], clear.tolist()


def shorten(raw_m: np.ndarray, obst: Obstacles, split_segments: int) -> tuple[np.ndarray, bool]:
    """One path through :func:`shorten_many`: the shortened polyline and ``clear``."""
    pts, clear, _ = shorten_many([raw_m], obst, split_segments)[0]
    return pts, clear
