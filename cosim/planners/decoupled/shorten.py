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


def split_polyline(points_m: np.ndarray, parts: int) -> np.ndarray:
    """Every segment of ``points_m`` split into ``parts`` equal parts (end points kept,
    repeated points dropped)."""
    return _split_many([np.asarray(points_m, dtype=float).reshape(-1, 2)], parts)[0]


def _split_many(polylines: list[np.ndarray], parts: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`split_polyline` of every polyline (each non-empty), all in one array.

    Returns
    -------
    points : ndarray, shape (N, 2)
        The split polylines one after the other.
    lengths : ndarray of int
        Points of each.
    is_vertex : ndarray of bool, shape (N,)
        Where a point of the input is (a dropped repeat is where the point kept before it is).
    """
    raw = np.concatenate(polylines)
    n = np.array([len(p) for p in polylines], dtype=int)
    owner = np.repeat(np.arange(len(n)), n)
    last = np.zeros(len(raw), dtype=bool)
    last[np.cumsum(n) - 1] = True
    # Each point but a polyline's last gives `parts` points along its edge to the next.
    per = np.where(last, 1, max(parts, 1))
    src = np.repeat(np.arange(len(raw)), per)
    first = np.cumsum(per) - per
    f = (np.arange(len(src)) - np.repeat(first, per)) / max(parts, 1)
    nxt = np.where(last[src], src, np.minimum(src + 1, len(raw) - 1))
    pts = raw[nxt] - raw[src]
    pts *= f[:, None]
    pts += raw[src]
    keep = np.ones(len(pts), dtype=bool)
    keep[1:] = np.any(np.abs(np.diff(pts, axis=0)) > 1e-12, axis=1)
    keep[first[np.r_[0, np.cumsum(n)[:-1]]]] = True
    is_vertex = np.zeros(len(pts), dtype=bool)
    is_vertex[(np.cumsum(keep) - 1)[first]] = True
    lengths = np.bincount(owner[src[keep]], minlength=len(n))
    return pts[keep], lengths, is_vertex[: int(keep.sum())]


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
    pts, lens, is_vertex = _split_many(raws, split_segments)
    radii = np.concatenate([np.broadcast_to(obst.inflated.radii_m, (len(raws), len(obst.inflated.radii_m))),
                            ranges], axis=1)
    moves, clear = _walk(pts, lens, is_vertex, radii, obst)
    base = np.cumsum(lens) - lens
    return [(pts[b + mv], ok, rg) for b, mv, ok, rg in zip(base.tolist(), moves, clear, ranges, strict=True)]


def _walk(pts: np.ndarray, lens: np.ndarray, is_vertex: np.ndarray, radii: np.ndarray, obst: Obstacles
          ) -> tuple[list[np.ndarray], list[bool]]:
    """The line-of-sight walk of every path, all paths stepping together.

    From each path's current node ``p``, the farthest node with a clear line is found in two
    rounds of tests. First the *coarse* nodes: the next node and every roadmap vertex after it
    (``is_vertex``; ``pts`` holds the paths' nodes one after the other, ``lens`` of each), with
    the circles that block each line. The nodes between two consecutive coarse nodes lie on the
    segment between them, and the points ``q`` whose line from ``p`` meets a disc form a convex
    set (the disc and its shadow): where one circle blocks the lines to both ends, it blocks
    every line in between, and that run is skipped. Then the nodes of the other runs beyond the
    farthest visible coarse node. A step with no visible node follows the roadmap edge to the
    next node (the path is then not clear).

    Returns
    -------
    moves : list of ndarray of int
        Per path, the indices of the nodes it keeps (the first and the last included).
    clear : list of bool
    """
    m = len(lens)
    n_c = len(obst.los.radii_m)
    tests = _SegmentTests(pts, radii, obst)
    base = np.cumsum(lens) - lens
    owner = np.repeat(np.arange(m), lens)
    local = np.arange(len(pts)) - base[owner]
    pos = np.zeros(m, dtype=int)
    clear = np.ones(m, dtype=bool)
    active = lens >= 2
    moves_c, moves_p = [np.arange(m)], [np.zeros(m, dtype=int)]
    while active.any():
        at = pos[owner]
        coarse = np.flatnonzero(active[owner] & (local > at) & (is_vertex | (local == at + 1)))
        c = owner[coarse]
        hit, seg, circ = tests.blocked_pairs(base[c] + pos[c], coarse, c)
        best = np.full(m, -1)
        np.maximum.at(best, c, np.where(hit, -1, local[coarse]))
        # Run q lies between coarse nodes q and q + 1 of the same path; one circle blocking
        # the lines to both ends blocks the whole run.
        key = seg * n_c + circ
        dead = np.zeros(len(coarse), dtype=bool)
        dead[seg[np.isin(key + n_c, key)]] = True
        last = np.append(c[1:] != c[:-1], True)
        live = np.flatnonzero(~dead & ~last)
        live = live[(coarse[live + 1] - coarse[live] > 1) & (local[coarse[live + 1]] > best[c[live]])]
        if len(live):
            cnt = coarse[live + 1] - coarse[live] - 1
            fine = np.repeat(coarse[live] + 1 - np.cumsum(cnt) + cnt, cnt) + np.arange(int(cnt.sum()))
            f = owner[fine]
            ok = ~tests.blocked_pairs(base[f] + pos[f], fine, f)[0]
            np.maximum.at(best, f[ok], local[fine[ok]])
        idx = np.flatnonzero(active)
        found = idx[best[idx] >= 0]
        forced = idx[best[idx] < 0]
        pos[found] = best[found]
        pos[forced] += 1
        clear[forced] = False
        moves_c.append(idx)
        moves_p.append(pos[idx].copy())
        active[idx[pos[idx] >= lens[idx] - 1]] = False
    mc = np.concatenate(moves_c)
    mp = np.concatenate(moves_p)
    order = np.argsort(mc, kind="stable")
    mc, mp = mc[order], mp[order]
    cuts = np.searchsorted(mc, np.arange(m + 1))
    return [mp[cuts[k]:cuts[k + 1]] for k in range(m)], clear.tolist()


class _SegmentTests:
    """:meth:`.obstacles.ZoneSet.blocked_pairs` of the line-of-sight set for segments between
    split nodes, each distinct segment tested once.

    The paths of one source share their first nodes, so most lines the walk tests are
    repeats (85 % at 100 x 100): a segment is its two points (by coordinates) and its path's
    radii, and its repeats take its result.
    """

    def __init__(self, pts: np.ndarray, radii: np.ndarray, obst: Obstacles) -> None:
        self.pts, self.radii, self.zones = pts, radii, obst.los
        # (Complex numbers sort natively, rows of a 2-D array do not: 5x faster.)
        self.point_id = np.unique(pts[:, 0] + 1j * pts[:, 1], return_inverse=True)[1].reshape(-1)
        ids: dict[bytes, int] = {}
        self.radii_id = np.array([ids.setdefault(r.tobytes(), len(ids)) for r in radii], dtype=np.int64)
        self.n_points, self.n_radii = int(self.point_id.max(initial=0)) + 1, len(ids)

    def blocked_pairs(self, start: np.ndarray, end: np.ndarray, rows: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Whether each segment ``pts[start[i]]``-``pts[end[i]]`` (with radii row ``rows[i]``)
        is blocked, and its (segment, circle) pairs, as ``blocked_pairs`` gives them."""
        key = (self.point_id[start] * self.n_points + self.point_id[end]) * self.n_radii + self.radii_id[rows]
        _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
        hit, seg, circ = self.zones.blocked_pairs(self.pts[start[first]], self.pts[end[first]], self.radii,
                                                  rows=rows[first])
        # Each segment takes its representative's pairs: pairs sorted by representative,
        # then each segment's run of them.
        order = np.argsort(seg, kind="stable")
        seg, circ = seg[order], circ[order]
        count = np.bincount(seg, minlength=len(first))
        at = np.cumsum(count) - count
        n = count[inverse]
        out_seg = np.repeat(np.arange(len(key)), n)
        out_circ = circ[np.repeat(at[inverse] - np.cumsum(n) + n, n) + np.arange(int(n.sum()))]
        return hit[inverse], out_seg, out_circ


def shorten(raw_m: np.ndarray, obst: Obstacles, split_segments: int) -> tuple[np.ndarray, bool]:
    """One path through :func:`shorten_many`: the shortened polyline and ``clear``."""
    pts, clear, _ = shorten_many([raw_m], obst, split_segments)[0]
    return pts, clear
