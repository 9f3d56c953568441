"""UAVs, targets and the base joined to the roadmap (``connect_vrn.m``), with the Eq. 4 costs
of their connections and, on first use, of the roadmap's own edges.

:func:`.roadmap.connect` tests the nearest vertices of every terminal against the inflated
zones; :func:`.costs.edge_costs` then tests the chosen connections again, zones and threats,
and the roadmap's edges the same way. On a small snapshot each of those calls is the same
elementwise numpy test (:func:`.costs.segment_tests`), so here they are one call: the
roadmap's edges and every tried connection, against the zones and the threats together; the
chosen connections take their results from it. Otherwise the calls are made as before.
"""

from __future__ import annotations

import numpy as np

from cosim.planners.decoupled.costs import costs_from_tests, direct_tests, edge_costs, segment_tests
from cosim.planners.decoupled.obstacles import Obstacles
from cosim.planners.decoupled.roadmap import connect


def _tried(vertices_m: np.ndarray, points_m: np.ndarray, k: int) -> np.ndarray:
    """The vertices :func:`.roadmap.connect` tries for each point, nearest first."""
    e = points_m[:, None, :] - vertices_m[None, :, :]
    # np.linalg.norm(e, axis=2): the same sum of squares and root, without its overhead.
    d = np.sqrt(e[..., 0] * e[..., 0] + e[..., 1] * e[..., 1])
    n_try = min(len(vertices_m), 4 * k)
    return np.argsort(d, axis=1, kind="stable")[:, :n_try]


def _lengths(d: np.ndarray) -> np.ndarray:
    """``np.linalg.norm(d, axis=1)`` of (n, 2) vectors: the same sum of squares and root."""
    return np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1])


def _choose(order: np.ndarray, hit: np.ndarray, k: int) -> tuple[np.ndarray, list[int]]:
    """:func:`.roadmap.connect`'s choice: the nearest ``k`` free vertices, filled up with the
    nearest blocked ones. Returns the pairs and each pair's row among the tried ones."""
    n_try = order.shape[1]
    pairs, rows = [], []
    blocked = hit.tolist()
    vert = order.tolist()
    for i, row in enumerate(blocked):
        cols = [c for c in range(n_try) if not row[c]][:k]
        if len(cols) < k:
            cols += [c for c in range(n_try) if row[c]][:k - len(cols)]
        pairs.extend((i, vert[i][c]) for c in cols)
        rows.extend(i * n_try + c for c in cols)
    return np.array(pairs, dtype=int).reshape(-1, 2), rows


def join_terminals(vertices_m: np.ndarray, edges: np.ndarray, points_m: np.ndarray, obst: Obstacles,
                   k: int, penalty: float, roadmap_costs: tuple[np.ndarray, np.ndarray] | None = None
                   ) -> tuple[np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray]]:
    """Each point joined to its ``k`` nearest roadmap vertices, with the costs of the edges.

    Parameters
    ----------
    vertices_m : ndarray, shape (V, 2)
    edges : ndarray of int, shape (E, 2)
        The roadmap's edges.
    points_m : ndarray, shape (K, 2)
        The terminals, metres.
    obst : Obstacles
    k : int
        Vertices per terminal.
    penalty : float
        Eq. 3's threat penalty.
    roadmap_costs : (cost, nfz), optional
        The roadmap edges' :func:`.costs.edge_costs` cost and zone flags, if already known.

    Returns
    -------
    pairs : ndarray of int, shape (M, 2)
        (point index, vertex index), as :func:`.roadmap.connect`.
    cost : ndarray, shape (M,)
        Eq. 4's cost of each connection, as :func:`.costs.edge_costs`.
    roadmap_costs : (cost, nfz)
        The roadmap edges' cost and zone flags (given or computed).
    """
    pts = np.asarray(points_m, dtype=float).reshape(-1, 2)
    v = vertices_m
    ra, rb = (v[edges[:, 0]], v[edges[:, 1]]) if roadmap_costs is None else (np.zeros((0, 2)),) * 2
    if len(pts) and len(v):
        order = _tried(v, pts, k)
        ta, tb = pts.repeat(order.shape[1], axis=0), v[order.reshape(-1)]
        if direct_tests(len(ra), obst) and direct_tests(len(ta), obst):
            # The tests and costs are elementwise: all segments at once, then the chosen
            # connections' entries (a connection's segment is the tried one, bit for bit).
            a, b = np.concatenate([ra, ta]), np.concatenate([rb, tb])
            nfz, hit = segment_tests(a, b, obst)
            cost = costs_from_tests(_lengths(b - a), nfz, hit, obst, penalty)
            nr = len(ra)
            if roadmap_costs is None:
                roadmap_costs = (cost[:nr], nfz[:nr])
            pairs, rows = _choose(order, nfz[nr:].reshape(order.shape), k)
            return pairs, cost[nr:][rows], roadmap_costs
    if roadmap_costs is None:
        rcost, _, rnfz = edge_costs(ra, rb, obst, penalty)
        roadmap_costs = (rcost, rnfz)
    pairs = connect(v, pts, obst, k)
    cost, _, _ = edge_costs(pts[pairs[:, 0]], v[pairs[:, 1]], obst, penalty)
    return pairs, cost, roadmap_costs
