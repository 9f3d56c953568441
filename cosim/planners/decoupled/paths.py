"""Cheapest roadmap paths (``cheapest_paths.m``) with Dijkstra from scipy's csgraph."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import csgraph, csr_matrix

#: Added to every edge so that zero-length edges (a UAV on a vertex) stay edges in csgraph.
_EPS = 1e-9

#: Up to this many edges, :meth:`Graph.matrix` sorts them on Python lists.
SMALL_EDGES = 256


@dataclass(frozen=True)
class Graph:
    """A roadmap graph: node positions and undirected weighted edges.

    Attributes
    ----------
    nodes_m : ndarray, shape (N, 2)
    edges : ndarray of int, shape (E, 2)
    cost : ndarray, shape (E,)
        Eq. 4's cost per edge; every edge may be flown both ways.
    """

    nodes_m: np.ndarray
    edges: np.ndarray
    cost: np.ndarray

    def matrix(self) -> csr_matrix:
        """Sparse adjacency, both ways: Dijkstra on it as a directed graph is csgraph's
        undirected Dijkstra on the upper triangle. Repeated edges keep the cheapest,
        self-loops are dropped.

        csgraph's undirected search scans a node's row of the upper triangle, then its row
        of the transpose (sorted by column); each row here holds those entries in that
        order, so the directed search relaxes the same edges in the same order (and skips
        building the transpose).
        """
        n = len(self.nodes_m)
        if len(self.edges) <= SMALL_EDGES:
            data, cols, indptr = _small_rows(n, self.edges.tolist(), self.cost.tolist())
            return csr_matrix((np.array(data, dtype=float), np.array(cols, dtype=np.int32),
                               np.array(indptr, dtype=np.int32)), shape=(n, n))
        i = np.minimum(self.edges[:, 0], self.edges[:, 1])
        j = np.maximum(self.edges[:, 0], self.edges[:, 1])
        keep = i != j
        key = i[keep] * n + j[keep]
        w = self.cost[keep] + _EPS
        order = np.lexsort((w, key))
        key, w = key[order], w[order]
        first = np.ones(len(key), dtype=bool)
        first[1:] = key[1:] != key[:-1]
        key, w = key[first], w[first]
        up_r, up_c = key // n, key % n
        # Each row: its upper entries (ascending columns), then its lower ones (ascending).
        rows = np.concatenate([up_r, up_c])
        cols = np.concatenate([up_c, up_r])
        order = np.lexsort((cols, cols < rows, rows))
        rows, cols = rows[order], cols[order]
        indptr = np.searchsorted(rows, np.arange(n + 1))
        # int32 indices, which csr_matrix would otherwise make by copying.
        return csr_matrix((np.concatenate([w, w])[order], cols.astype(np.int32), indptr.astype(np.int32)),
                          shape=(n, n))


def _small_rows(n: int, edges: list[list[int]], cost: list[float]) -> tuple[list[float], list[int], list[int]]:
    """:meth:`Graph.matrix`'s rows on Python lists, for a few edges: the same entries in
    the same order (the same ``cost + _EPS`` floats, the cheapest of repeated edges).

    Returns
    -------
    data, cols, indptr : list
        The csr arrays' contents.
    """
    best: dict[tuple[int, int], float] = {}
    for (a, b), c in zip(edges, cost):
        if a != b:
            key = (a, b) if a < b else (b, a)
            w = c + _EPS
            if key not in best or w < best[key]:
                best[key] = w
    upper: list[list[tuple[int, float]]] = [[] for _ in range(n)]
    lower: list[list[tuple[int, float]]] = [[] for _ in range(n)]
    # In key order, each row's upper and lower entries come in ascending columns.
    for (i, j), w in sorted(best.items()):
        upper[i].append((j, w))
        lower[j].append((i, w))
    data, cols, indptr = [], [], [0]
    for up, low in zip(upper, lower):
        for c, w in up + low:
            cols.append(c)
            data.append(w)
        indptr.append(len(cols))
    return data, cols, indptr


def cheapest_paths(graph: Graph, sources: np.ndarray, goals: np.ndarray
                   ) -> tuple[np.ndarray, list[list[list[int]]]]:
    """Dijkstra from every source to every goal.

    Parameters
    ----------
    graph : Graph
    sources, goals : ndarray of int
        Node indices.

    Returns
    -------
    cost : ndarray, shape (len(sources), len(goals))
        Path costs; ``inf`` where no path exists.
    nodes : list of list of list of int
        ``nodes[i][j]``: node indices of the path from ``sources[i]`` to ``goals[j]``
        (empty where there is none).
    """
    sources = np.asarray(sources, dtype=int)
    goals = np.asarray(goals, dtype=int)
    if len(sources) == 0:
        return np.zeros((0, len(goals))), []
    dist, pred = csgraph.dijkstra(graph.matrix(), directed=True, indices=sources,
                                  return_predecessors=True)
    cost = dist[:, goals]
    # The walks back along the predecessors in Python lists (numpy scalars cost more).
    finite = np.isfinite(cost).tolist()
    preds = pred.tolist()
    nodes: list[list[list[int]]] = []
    for i, s in enumerate(sources.tolist()):
        row = []
        back = preds[i]
        for ok, g in zip(finite[i], goals.tolist()):
            if not ok:
                row.append([])
                continue
            seq = [g]
            while seq[-1] != s:
                seq.append(back[seq[-1]])
            row.append(seq[::-1])
        nodes.append(row)
    return cost, nodes
