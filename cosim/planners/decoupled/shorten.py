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

from cosim.planners.decoupled.distances import point_segment_distance
from cosim.planners.decoupled.obstacles import DIRECT_PAIRS, Obstacles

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
    # The path's distance to each threat: the least shapely.distance over its segments
    # (that of its line).
    a = raw_m[:-1] if len(raw_m) > 1 else raw_m[:1]
    b = raw_m[1:] if len(raw_m) > 1 else raw_m[:1]
    c = obst.threat_xy_m
    d = point_segment_distance(a[:, 0, None], a[:, 1, None], b[:, 0, None], b[:, 1, None],
                               c[:, 0], c[:, 1]).min(axis=0)
    inside = d < ranges
    ranges[inside] = 0.995 * d[inside]
    return ranges


def prepared_paths(raws_m: list[np.ndarray], obst: Obstacles, split_segments: int
                   ) -> tuple[list[np.ndarray], np.ndarray]:
    """Split nodes and line-of-sight threat ranges of every roadmap path, all paths at once.

    Per path the same as :func:`split_polyline` (with repeated points dropped) and
    :func:`los_threat_ranges`: the operations act elementwise on the concatenated segments,
    and the closest approach to a threat is a minimum (exact in any order).

    Returns
    -------
    points : list of ndarray, shape (n_k, 2)
        Each path's split nodes without repeats.
    ranges : ndarray, shape (m, T)
        Each path's threat ranges for line of sight.
    """
    flat, counts, ranges = _prepared(raws_m, obst, split_segments)
    return _blocks(flat, counts), ranges


def _blocks(flat: np.ndarray, counts: list[int]) -> list[np.ndarray]:
    """Consecutive row blocks of ``counts`` rows (views)."""
    out, at = [], 0
    for c in counts:
        out.append(flat[at:at + c])
        at += c
    return out


def _prepared(raws_m: list[np.ndarray], obst: Obstacles, split_segments: int
              ) -> tuple[np.ndarray, list[int], np.ndarray]:
    """:func:`prepared_paths` with the points of all paths one after the other in one array."""
    raws = [np.asarray(r, dtype=float).reshape(-1, 2) for r in raws_m]
    m = len(raws)
    lens = [len(r) for r in raws]
    base = [0]
    for n in lens[:-1]:
        base.append(base[-1] + n)
    every = np.concatenate(raws)
    # Segment ends in ``every``; a one-point path has none.
    ia = [i for b0, n in zip(base, lens) for i in range(b0, b0 + n - 1)]
    a, b = every[ia], every[[i + 1 for i in ia]]
    ranges = np.broadcast_to(obst.threat_range_m, (m, len(obst.threat_range_m))).copy()
    if ranges.shape[1]:
        # A one-point path is its point (a zero-length segment), as in los_threat_ranges.
        sa, sb = a, b
        first = [0]
        for n in lens[:-1]:
            first.append(first[-1] + max(n - 1, 1))
        if min(lens) < 2:
            ja = [i for b0, n in zip(base, lens) for i in (range(b0, b0 + n - 1) if n > 1 else [b0])]
            jb = [i + 1 if n > 1 else i for b0, n in zip(base, lens)
                  for i in (range(b0, b0 + n - 1) if n > 1 else [b0])]
            sa, sb = every[ja], every[jb]
        c = obst.threat_xy_m
        d = point_segment_distance(sa[:, 0, None], sa[:, 1, None], sb[:, 0, None], sb[:, 1, None],
                                   c[:, 0], c[:, 1])
        d = np.minimum.reduceat(d, first, axis=0)
        inside = d < ranges
        ranges[inside] = 0.995 * d[inside]
    parts = split_segments if split_segments > 1 else 1
    inner = ((a[:, None, :] + (np.arange(parts) / parts)[None, :, None] * (b[:, None, :] - a[:, None, :]))
             .reshape(-1, 2) if parts > 1 and len(a) else None)
    # Every path's split nodes: its segments' parts, then its last node (or its nodes as
    # they are), one block each.
    blocks, sizes, seg = [], [], 0
    for b0, n in zip(base, lens):
        if n >= 2 and inner is not None:
            blocks.append(inner[seg * parts:(seg + n - 1) * parts])
            blocks.append(every[b0 + n - 1:b0 + n])
            sizes.append((n - 1) * parts + 1)
        else:
            blocks.append(every[b0:b0 + n])
            sizes.append(n)
        seg += max(n - 1, 0)
    q = np.concatenate(blocks)
    keep = np.ones(len(q), dtype=bool)
    keep[1:] = np.any(np.abs(np.diff(q, axis=0)) > 1e-12, axis=1)
    # Each path's first node is kept (its predecessor in q belongs to the path before).
    firsts = np.cumsum([0] + sizes[:-1])
    keep[firsts] = True
    counts = np.add.reduceat(keep, firsts).tolist() if len(q) else [0] * len(sizes)
    return q[keep], counts, ranges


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
    flat, counts, ranges = _prepared(raws_m, obst, split_segments)
    pts_l = _blocks(flat, counts)
    radii = np.concatenate([np.broadcast_to(obst.inflated.radii_m, (len(pts_l), len(obst.inflated.radii_m))),
                            ranges], axis=1)
    m = len(pts_l)
    if LOS_CHUNK * m * len(obst.los.radii_m) > DIRECT_PAIRS:
        moves, clear = _walk_grouped(pts_l, radii, obst)
    else:
        moves, clear = _walk_small(flat, counts, radii, obst)
    return [(pts_l[k][moves[k]] if len(pts_l[k]) >= 2 else pts_l[k], clear[k], ranges[k]) for k in range(m)]


def _walk_small(pts: np.ndarray, lens: list[int], radii: np.ndarray, obst: Obstacles
                ) -> tuple[list[list[int]], list[bool]]:
    """The line-of-sight walk of every path (see :func:`_walk_grouped`), bookkept in Python;
    the paths' nodes come one after the other in ``pts`` (``lens`` of each).

    For snapshots where a round's segments are few enough for :meth:`ZoneSet.blocked`'s
    direct test, which :meth:`ZoneSet.blocked_grouped` then takes: each round is one such
    call, the chunks and steps around it are plain Python on a handful of paths. While
    every node ahead of every path fits in one direct call, a round looks at all of them at
    once: the farthest visible node is the same as the chunks find, without the rounds
    that only step back a chunk.
    """
    base = [0]
    for n in lens[:-1]:
        base.append(base[-1] + n)
    pos = [0] * len(lens)
    hi = [n - 1 for n in lens]
    clear = [True] * len(lens)
    moves = [[0] for _ in lens]
    active = [k for k, n in enumerate(lens) if n >= 2]
    n_circ = len(obst.los.radii_m)
    while active:
        starts, ends, rows, spans = [], [], [], []
        whole = sum(lens[k] - 1 - pos[k] for k in active) * n_circ <= DIRECT_PAIRS
        for k in active:
            lo = pos[k] + 1 if whole else max(pos[k] + 1, hi[k] - LOS_CHUNK + 1)
            n_try = hi[k] - lo + 1
            spans.append((k, lo, len(starts), n_try))
            starts.extend([base[k] + pos[k]] * n_try)
            ends.extend(range(base[k] + lo, base[k] + hi[k] + 1))
            rows.extend([k] * n_try)
        hit = obst.los.blocked(pts[starts], pts[ends], radii[rows]).tolist()
        still = []
        for k, lo, at, n_try in spans:
            tried = hit[at:at + n_try]
            if False in tried:
                # The farthest visible node: the last one not blocked.
                pos[k] = lo + n_try - 1 - tried[::-1].index(False)
            elif lo > pos[k] + 1:
                # Nothing visible in this chunk: the next chunk towards the current node.
                hi[k] = lo - 1
                still.append(k)
                continue
            else:
                # Not even the next node is visible: follow the roadmap edge.
                pos[k] += 1
                clear[k] = False
            hi[k] = lens[k] - 1
            moves[k].append(pos[k])
            if pos[k] < lens[k] - 1:
                still.append(k)
        active = still
    return moves, clear


def _walk_grouped(pts_l: list[np.ndarray], radii: np.ndarray, obst: Obstacles
                  ) -> tuple[list[np.ndarray], list[bool]]:
    """The line-of-sight walk of every path, all paths stepping together in numpy.

    From each path's current node, the farthest node with a clear line is looked for in
    chunks from the goal backwards: the first chunk with a visible node holds the farthest
    one, and most steps end in the first chunk. A step with no visible node follows the
    roadmap edge to the next node (the path is then not clear).

    Returns
    -------
    moves : list of ndarray of int
        Per path, the indices of the nodes it keeps.
    clear : list of bool
    """
    m = len(pts_l)
    # Every line of sight joins two of a path's points: only obstacles touching their convex
    # hull can block it.
    lens = np.array([len(p) for p in pts_l], dtype=int)
    pts = np.vstack(pts_l)
    base = np.concatenate([[0], np.cumsum(lens)[:-1]])
    pos = np.zeros(m, dtype=int)
    hi = lens - 1
    clear = np.ones(m, dtype=bool)
    active = lens >= 2
    moves_c, moves_p = [np.zeros(m, dtype=int) + np.arange(m)], [np.zeros(m, dtype=int)]
    # The regions' obstacles are found once.
    hulls = shapely.convex_hull(shapely.multipoints(np.vstack(pts_l), indices=np.repeat(np.arange(m), lens)))
    members = obst.los.region_members(hulls, radii)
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
    return [mp[cuts[k]:cuts[k + 1]] for k in range(m)], clear.tolist()


def shorten(raw_m: np.ndarray, obst: Obstacles, split_segments: int) -> tuple[np.ndarray, bool]:
    """One path through :func:`shorten_many`: the shortened polyline and ``clear``."""
    pts, clear, _ = shorten_many([raw_m], obst, split_segments)[0]
    return pts, clear
