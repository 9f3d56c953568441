"""Cheapest roadmap paths (``cheapest_paths.m``) with Dijkstra from scipy's csgraph."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import csgraph, csr_matrix

#: Added to every edge so that zero-length edges (a UAV on a vertex) stay edges in csgraph.
_EPS = 1e-9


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
        """Sparse upper-triangular adjacency (csgraph's undirected form): of repeated edges
        the cheapest is kept, self-loops are dropped."""
        n = len(self.nodes_m)
        i = np.minimum(self.edges[:, 0], self.edges[:, 1])
        j = np.maximum(self.edges[:, 0], self.edges[:, 1])
        keep = i != j
        key = i[keep] * n + j[keep]
        w = self.cost[keep] + _EPS
        # Sorted by edge, then cost: the first of each run of equal edges is its cheapest.
        order = np.lexsort((w, key))
        key, w = key[order], w[order]
        first = np.ones(len(key), dtype=bool)
        first[1:] = key[1:] != key[:-1]
        key, w = key[first], w[first]
        return csr_matrix((w, (key // n, key % n)), shape=(n, n))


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
    dist, pred = csgraph.dijkstra(graph.matrix(), directed=False, indices=sources,
                                  return_predecessors=True)
    cost = dist[:, goals]
    # The walks back along the predecessors in Python lists (numpy scalars cost more).
    finite = np.isfinite(cost).tolist()
    preds = pred.tolist()
    nodes: list[list[list[int]]] = []
    for i, s in enumerate(sources.tolist()):
        row: list[list[int]] = []
        back = preds[i]
        for ok, g in zip(finite[i], goals.tolist(), strict=True):
            if not ok:
                row.append([])
                continue
            seq = [g]
            while seq[-1] != s:
                seq.append(back[seq[-1]])
            row.append(seq[::-1])
        nodes.append(row)
    return cost, nodes
