"""The tangent (reduced visibility) graph of the inflated zones: exact shortest paths.

``planner.decoupled.roadmap: visibility`` replaces the Voronoi roadmap with this graph. A
shortest path among discs and polygons is made of straight pieces tangent to the discs (or
through polygon vertices) and of arcs along the discs. The nodes are the terminals, the
polygon vertices, and on every circle the tangent points of the lines from the terminals and
vertices and of the four common tangents of every pair of circles; the edges are those lines
where they clear every inflated zone, plus the arcs along each circle between its
neighbouring tangent points. An arc is replaced by the polygon circumscribed about it, in
pieces of at most :data:`ARC_STEP_RAD` (each piece tangent to the circle), so every path is a
polyline outside the zones and at most ``1/cos(ARC_STEP_RAD / 2) - 1`` (0.4 %) longer on its
arcs than the exact one. Threat ranges are circles of the graph too (a path may go round
them), but not obstacles: an edge through one costs Eq. 3's penalty, as on the roadmap.

The circles are grown by :data:`GROW` (relative) + :data:`GROW_M` before the tangents are
built, so that each tangent passes its own circle by a margin rounding cannot undo, and
polygon vertices are taken from the polygon grown by :data:`GROW_M`. Shortest paths then come
from :func:`.paths.cheapest_paths` (scipy csgraph), the zone tests from shapely
(:mod:`.obstacles`).
"""

from __future__ import annotations

import math
from itertools import combinations

import numpy as np
import shapely

from cosim.planners.decoupled.costs import edge_costs
from cosim.planners.decoupled.obstacles import Obstacles
from cosim.planners.decoupled.paths import Graph

#: Largest angle of one piece of an arc's circumscribed polygon, radians.
ARC_STEP_RAD = math.radians(10.0)
#: Growth of the circles for the tangents (relative, plus absolute metres).
GROW = 1e-9
GROW_M = 1e-6


class _Nodes:
    """Node positions, with the tangent points each circle carries (angle, node index)."""

    def __init__(self, first_m: np.ndarray, n_circles: int) -> None:
        self.points: list[np.ndarray] = [np.asarray(first_m, dtype=float).reshape(-1, 2)]
        self.count = len(self.points[0])
        self.on_circle: list[list[tuple[float, int]]] = [[] for _ in range(n_circles)]

    def add(self, xy: np.ndarray) -> np.ndarray:
        """Add points (shape (n, 2)); returns their node indices."""
        xy = np.asarray(xy, dtype=float).reshape(-1, 2)
        idx = np.arange(self.count, self.count + len(xy))
        self.points.append(xy)
        self.count += len(xy)
        return idx

    def tangent(self, circle: np.ndarray, angle: np.ndarray, idx: np.ndarray) -> None:
        for c, a, i in zip(circle.tolist(), angle.tolist(), idx.tolist(), strict=True):
            self.on_circle[c].append((a % (2 * math.pi), i))

    def all(self) -> np.ndarray:
        return np.concatenate(self.points)


def _circles(obst: Obstacles, clearance_m: float) -> tuple[np.ndarray, np.ndarray]:
    """Centres and grown radii of the graph's circles: the inflated circular zones (grown by
    ``clearance_m`` too), then the inflated threat ranges."""
    c = np.concatenate([obst.inflated.centres_m, obst.threats.centres_m]).reshape(-1, 2)
    r = np.concatenate([obst.inflated.radii_m + clearance_m, obst.threats.radii_m])
    return c, r * (1.0 + GROW) + GROW_M


def _vertices(obst: Obstacles, clearance_m: float) -> np.ndarray:
    """Vertices of the inflated polygons, grown by ``clearance_m`` + :data:`GROW_M`
    (mitred), shape (V, 2)."""
    rings = [np.asarray(shapely.buffer(p, clearance_m + GROW_M, join_style="mitre").exterior.coords)[:-1]
             for p in obst.inflated.polygons]
    return np.concatenate(rings) if rings else np.zeros((0, 2))


def _point_tangents(nodes: _Nodes, points: np.ndarray, ids: np.ndarray, centres: np.ndarray,
                    radii: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lines from each point to its two tangent points on every circle it lies outside."""
    d = points[:, None, :] - centres[None, :, :]
    dist = np.hypot(d[..., 0], d[..., 1])
    pi, ci = np.nonzero(dist > radii[None, :])
    phi = np.arctan2(d[pi, ci, 1], d[pi, ci, 0])
    half = np.arccos(radii[ci] / dist[pi, ci])
    a_list, b_list = [], []
    for sign in (1.0, -1.0):
        ang = phi + sign * half
        xy = centres[ci] + radii[ci, None] * np.column_stack([np.cos(ang), np.sin(ang)])
        idx = nodes.add(xy)
        nodes.tangent(ci, ang, idx)
        a_list.append(ids[pi])
        b_list.append(idx)
    return np.concatenate(a_list), np.concatenate(b_list)


def _common_tangents(nodes: _Nodes, centres: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The (up to) four common tangents of every pair of circles, as node pairs."""
    a_list, b_list = [], []
    for i, j in combinations(range(len(radii)), 2):
        v = centres[j] - centres[i]
        d = float(np.hypot(*v))
        theta = math.atan2(v[1], v[0])
        # Outer tangents: the normal n has n.(cj - ci) = ri - rj, touching at ci + ri n, cj + rj n;
        # inner ones: n.(cj - ci) = ri + rj, touching at ci + ri n, cj - rj n.
        for k, inner in ((radii[i] - radii[j], False), (radii[i] + radii[j], True)):
            if d <= abs(k):
                continue
            alpha = math.acos(k / d)
            for sign in (1.0, -1.0):
                ang = theta + sign * alpha
                n = np.array([math.cos(ang), math.sin(ang)])
                ti, tj = centres[i] + radii[i] * n, centres[j] + (-radii[j] if inner else radii[j]) * n
                idx = nodes.add(np.vstack([ti, tj]))
                nodes.tangent(np.array([i, j]), np.array([ang, ang + math.pi if inner else ang]), idx)
                a_list.append(idx[:1])
                b_list.append(idx[1:])
    if not a_list:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
    return np.concatenate(a_list), np.concatenate(b_list)


def _arcs(nodes: _Nodes, centres: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each circle's neighbouring tangent points joined by the polygon circumscribed about
    the arc between them (new nodes at its corners), as node pairs of its pieces."""
    a_list, b_list = [], []
    for c, pts in enumerate(nodes.on_circle):
        if len(pts) < 2:
            continue
        pts.sort()
        for (a0, i0), (a1, i1) in zip(pts, pts[1:] + [(pts[0][0] + 2 * math.pi, pts[0][1])], strict=True):
            gap = a1 - a0
            if gap <= 0:
                continue
            k = max(1, math.ceil(gap / ARC_STEP_RAD))
            step = gap / k
            mid = a0 + step * (np.arange(k) + 0.5)
            corners = centres[c] + (radii[c] / math.cos(step / 2)) * np.column_stack([np.cos(mid), np.sin(mid)])
            chain = np.concatenate([[i0], nodes.add(corners), [i1]])
            a_list.append(chain[:-1])
            b_list.append(chain[1:])
    if not a_list:
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
    return np.concatenate(a_list), np.concatenate(b_list)


def visibility_graph(terminals_m: np.ndarray, obst: Obstacles, penalty: float, clearance_m: float = 0.0) -> Graph:
    """The tangent graph of ``obst``'s inflated zones and threat ranges, with ``terminals_m``
    as nodes ``0..K-1``.

    Parameters
    ----------
    terminals_m : ndarray, shape (K, 2)
        UAV starts, targets (and the base), metres.
    obst : Obstacles
    penalty : float
        Eq. 3's threat penalty per unit POK.
    clearance_m : float
        Extra distance the paths keep from the inflated zones, metres (the state-aware
        start's roll-out drift, so that a turn onto a tangent first leg clears it:
        :func:`.start.roll_out_drift_m`).

    Returns
    -------
    Graph
        Edges that clear every inflated zone, costed as Eq. 4 (length plus threat penalty).
    """
    terms = np.asarray(terminals_m, dtype=float).reshape(-1, 2)
    centres, radii = _circles(obst, clearance_m)
    verts = _vertices(obst, clearance_m)
    nodes = _Nodes(terms, len(radii))
    vid = nodes.add(verts)
    points = np.concatenate([terms, verts])
    pids = np.concatenate([np.arange(len(terms)), vid])
    # Terminal-terminal, terminal-vertex and vertex-vertex lines; lines to the tangent points.
    pa, pb = np.triu_indices(len(points), k=1)
    parts = [(pids[pa], pids[pb]), _point_tangents(nodes, points, pids, centres, radii),
             _common_tangents(nodes, centres, radii), _arcs(nodes, centres, radii)]
    a = np.concatenate([p[0] for p in parts]).astype(int)
    b = np.concatenate([p[1] for p in parts]).astype(int)
    xy = nodes.all()
    cost, _, nfz = edge_costs(xy[a], xy[b], obst, penalty)
    keep = ~nfz
    return Graph(nodes_m=xy, edges=np.column_stack([a[keep], b[keep]]).reshape(-1, 2), cost=cost[keep])
