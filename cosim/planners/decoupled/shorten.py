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
    nodes = _Nodes([np.asarray(points_m, dtype=float).reshape(-1, 2)], parts)
    return nodes.points(np.arange(int(nodes.lens[0])))


class _Nodes:
    """The split nodes of many polylines, by code, none of them stored.

    Polyline ``r``'s vertices (each equal to the one before it, to 1e-12 m in both
    coordinates, dropped) are rows ``vbase[r]...`` of :attr:`vertices_m`; its node ``l``
    (``0 <= l < lens[r]``) lies ``f = l % parts`` parts along its edge ``e = l // parts``,
    and has the code ``(vbase[r] + e) * parts + f``: one route's nodes have consecutive codes.
    """

    def __init__(self, polylines: list[np.ndarray], parts: int) -> None:
        self.parts = p = max(parts, 1)
        raw = np.concatenate(polylines)
        n = np.array([len(q) for q in polylines], dtype=int)
        first = np.cumsum(n) - n
        keep = np.ones(len(raw), dtype=bool)
        keep[1:] = np.any(np.abs(np.diff(raw, axis=0)) > 1e-12, axis=1)
        keep[first] = True
        owner = np.repeat(np.arange(len(n)), n)[keep]
        self.vertices_m = raw[keep]
        nv = np.bincount(owner, minlength=len(n))
        self.vbase = np.cumsum(nv) - nv
        self.lens = (nv - 1) * p + 1
        last = np.zeros(len(self.vertices_m), dtype=bool)
        last[self.vbase + nv - 1] = True
        # Each vertex's edge runs to the next vertex; a polyline's last vertex to itself.
        self.next = np.where(last, np.arange(len(last)), np.arange(len(last)) + 1)

    def points(self, code: np.ndarray) -> np.ndarray:
        """The nodes' positions, metres: ``(next - vertex) * (f / parts) + vertex``."""
        v, f = np.divmod(code, self.parts)
        pts = self.vertices_m[self.next[v]] - self.vertices_m[v]
        pts *= (f / self.parts)[:, None]
        pts += self.vertices_m[v]
        return pts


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
    nodes = _Nodes(raws, split_segments)
    radii = np.concatenate([np.broadcast_to(obst.inflated.radii_m, (len(raws), len(obst.inflated.radii_m))),
                            ranges], axis=1)
    moves, clear = _walk(nodes, radii, obst)
    base = (nodes.vbase * nodes.parts).tolist()
    pts = nodes.points(np.concatenate([b + mv for b, mv in zip(base, moves, strict=True)]))
    cuts = np.cumsum([len(mv) for mv in moves]).tolist()
    return [(pts[a:b], ok, rg) for a, b, ok, rg in zip([0, *cuts[:-1]], cuts, clear, ranges, strict=True)]


def _walk(nodes: _Nodes, radii: np.ndarray, obst: Obstacles) -> tuple[list[np.ndarray], list[bool]]:
    """The line-of-sight walk of every path, all paths stepping together.

    From each path's current node ``p``, the farthest node with a clear line is found in two
    rounds of tests. First the *coarse* nodes: the next node and every roadmap vertex after it,
    with the circles that block each line. The nodes between two consecutive coarse nodes lie
    on the segment between them, and the points ``q`` whose line from ``p`` meets a disc form a
    convex set (the disc and its shadow): where one circle blocks the lines to both ends, it
    blocks every line in between, and that run is skipped. Then the nodes of the other runs
    beyond the farthest visible coarse node. A step with no visible node follows the roadmap
    edge to the next node (the path is then not clear). Only the vertices are held per path;
    the nodes tested are made from their codes (:class:`_Nodes`).

    Returns
    -------
    moves : list of ndarray of int
        Per path, the indices of the nodes it keeps (the first and the last included).
    clear : list of bool
    """
    lens, p = nodes.lens, nodes.parts
    m = len(lens)
    n_c = len(obst.los.radii_m)
    tests = _SegmentTests(nodes, radii, obst)
    vowner = np.repeat(np.arange(m), (lens - 1) // p + 1)
    vlocal = (np.arange(len(vowner)) - nodes.vbase[vowner]) * p
    base = nodes.vbase * p
    pos = np.zeros(m, dtype=int)
    clear = np.ones(m, dtype=bool)
    active = lens >= 2
    moves_c, moves_p = [np.arange(m)], [np.zeros(m, dtype=int)]
    while active.any():
        # The coarse nodes: the next node where it is not a vertex, and the vertices after
        # the current node, in order along each path.
        nxt = np.flatnonzero(active & ((pos + 1) % p != 0))
        ahead = np.flatnonzero(active[vowner] & (vlocal > pos[vowner]))
        c = np.concatenate([nxt, vowner[ahead]])
        loc = np.concatenate([pos[nxt] + 1, vlocal[ahead]])
        order = np.lexsort((loc, c))
        c, loc = c[order], loc[order]
        coarse = base[c] + loc
        hit, seg, circ = tests.blocked_pairs(base[c] + pos[c], coarse, c)
        best = np.full(m, -1)
        np.maximum.at(best, c, np.where(hit, -1, loc))
        # Run q lies between coarse nodes q and q + 1 of the same path; one circle blocking
        # the lines to both ends blocks the whole run.
        blocks = np.zeros((len(coarse), n_c), dtype=bool)
        blocks[seg, circ] = True
        dead = np.zeros(len(coarse), dtype=bool)
        dead[:-1] = (blocks[:-1] & blocks[1:]).any(axis=1)
        last = np.append(c[1:] != c[:-1], True)
        live = np.flatnonzero(~dead & ~last)
        live = live[(coarse[live + 1] - coarse[live] > 1) & (loc[live + 1] > best[c[live]])]
        if len(live):
            cnt = coarse[live + 1] - coarse[live] - 1
            fine = np.repeat(coarse[live] + 1 - np.cumsum(cnt) + cnt, cnt) + np.arange(int(cnt.sum()))
            f = np.repeat(c[live], cnt)
            ok = ~tests.blocked_pairs(base[f] + pos[f], fine, f)[0]
            np.maximum.at(best, f[ok], fine[ok] - base[f[ok]])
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
    split nodes (by code, :class:`_Nodes`), each distinct segment tested once.

    The paths of one source share their first nodes, so most lines the walk tests are
    repeats (85 % at 100 x 100): a segment is its two points and its path's radii, and its
    repeats take its result. A point is its edge's two vertices (by coordinates) and its
    part along it: equal ids, equal coordinates (two equal points made from different edges
    are tested apart, with the same result).
    """

    def __init__(self, nodes: _Nodes, radii: np.ndarray, obst: Obstacles) -> None:
        self.nodes, self.radii, self.zones = nodes, radii, obst.los
        v = nodes.vertices_m
        # (Complex numbers sort natively, rows of a 2-D array do not: 5x faster.)
        vid = np.unique(v[:, 0] + 1j * v[:, 1], return_inverse=True)[1].reshape(-1)
        n_v = int(vid.max(initial=0)) + 1
        edge = np.unique(vid * n_v + vid[nodes.next], return_inverse=True)[1].reshape(-1)
        self.vid, self.edge, self.n_v = vid, edge, n_v
        self.n_points = n_v + (int(edge.max(initial=0)) + 1) * (nodes.parts - 1)
        ids: dict[bytes, int] = {}
        self.radii_id = np.array([ids.setdefault(r.tobytes(), len(ids)) for r in radii], dtype=np.int64)
        self.n_radii = len(ids)

    def _point_id(self, code: np.ndarray) -> np.ndarray:
        v, f = np.divmod(code, self.nodes.parts)
        return np.where(f == 0, self.vid[v], self.n_v + self.edge[v] * (self.nodes.parts - 1) + f - 1)

    def blocked_pairs(self, start: np.ndarray, end: np.ndarray, rows: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Whether each segment between the nodes ``start[i]`` and ``end[i]`` (codes, with radii
        row ``rows[i]``) is blocked, and its (segment, circle) pairs, as ``blocked_pairs``
        gives them."""
        key = (self._point_id(start) * self.n_points + self._point_id(end)) * self.n_radii + self.radii_id[rows]
        _, first, inverse = np.unique(key, return_index=True, return_inverse=True)
        hit, seg, circ = self.zones.blocked_pairs(self.nodes.points(start[first]), self.nodes.points(end[first]),
                                                  self.radii, rows=rows[first])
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
