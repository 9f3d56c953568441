"""Cheapest roadmap paths (``cheapest_paths.m``) with Dijkstra from scipy's csgraph."""

from __future__ import annotations

from dataclasses import dataclass, field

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
    _cache: dict = field(default_factory=dict, compare=False, repr=False)

    def matrix(self, cost: np.ndarray | None = None) -> csr_matrix:
        """Sparse upper-triangular adjacency (csgraph's undirected form): of repeated edges
        the cheapest is kept, self-loops are dropped.

        ``cost`` replaces :attr:`cost` (the edges stay): the structure (which edges, in
        which order) is built once per graph, each call only takes the cheapest weight of
        each run of equal edges.
        """
        edge, group, indices, indptr = self._structure()
        w = (self.cost if cost is None else cost)[edge] + _EPS
        n = len(self.nodes_m)
        data = np.minimum.reduceat(w, group) if len(w) else w
        return csr_matrix((data, indices, indptr), shape=(n, n))

    def _structure(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The edges (not self-loops) sorted by (row, column), the start of each run of
        equal ones, and the CSR column indices and row pointers of the distinct ones."""
        if "csr" not in self._cache:
            n = len(self.nodes_m)
            i = np.minimum(self.edges[:, 0], self.edges[:, 1])
            j = np.maximum(self.edges[:, 0], self.edges[:, 1])
            edge = np.flatnonzero(i != j)
            key = i[edge] * n + j[edge]
            order = np.argsort(key, kind="stable")
            key = key[order]
            first = np.ones(len(key), dtype=bool)
            first[1:] = key[1:] != key[:-1]
            group = np.flatnonzero(first)
            distinct = key[group]
            indptr = np.searchsorted(distinct // n, np.arange(n + 1))
            self._cache["csr"] = (edge[order], group, distinct % n, indptr)
        return self._cache["csr"]


def cheapest_paths(graph: Graph, sources: np.ndarray, goals: np.ndarray, cost: np.ndarray | None = None
                   ) -> tuple[np.ndarray, list[list[list[int]]]]:
    """Dijkstra from every source to every goal.

    Parameters
    ----------
    graph : Graph
    sources, goals : ndarray of int
        Node indices.
    cost : ndarray, optional
        Edge costs in place of the graph's.

    Returns
    -------
    cost : ndarray, shape (len(sources), len(goals))
        Path costs; ``inf`` where no path exists.
    nodes : list of list of list of int
        ``nodes[i][j]``: node indices of the path from ``sources[i]`` to ``goals[j]``
        (empty where there is none).
    """
    dist, seqs, lengths = cheapest_routes(graph, sources, goals, cost)
    nodes = [[row[:n] for row, n in zip(s.tolist(), ln.tolist(), strict=True)]
             for s, ln in zip(seqs, lengths, strict=True)]
    return dist, nodes


def cheapest_routes(graph: Graph, sources: np.ndarray, goals: np.ndarray, cost: np.ndarray | None = None
                    ) -> tuple[np.ndarray, list[np.ndarray], np.ndarray]:
    """:func:`cheapest_paths` with the paths as arrays.

    Returns
    -------
    cost : ndarray, shape (len(sources), len(goals))
    seqs : list of ndarray of int, shape (len(goals), D)
        Per source, each goal's path as a row of node indices from the source, padded with
        -1 after its end.
    lengths : ndarray of int, shape (len(sources), len(goals))
        Nodes of each path (0 where there is none).
    """
    sources = np.asarray(sources, dtype=int)
    goals = np.asarray(goals, dtype=int)
    if len(sources) == 0:
        return np.zeros((0, len(goals))), [], np.zeros((0, len(goals)), dtype=int)
    dist, pred = csgraph.dijkstra(graph.matrix(cost), directed=False, indices=sources,
                                  return_predecessors=True)
    out = dist[:, goals]
    seqs, lengths = [], np.zeros(out.shape, dtype=int)
    for i, s in enumerate(sources.tolist()):
        seqs.append(_walk_back(pred[i], s, goals, np.isfinite(out[i])))
        lengths[i] = (seqs[-1] >= 0).sum(axis=1)
    return out, seqs, lengths


def _walk_back(pred: np.ndarray, source: int, goals: np.ndarray, reached: np.ndarray) -> np.ndarray:
    """Each reached goal's path from ``source`` along the predecessors, one step for all
    goals at a time: rows of node indices from the source, padded with -1 (a row of -1 for
    a goal not reached)."""
    back = [np.where(reached, goals, -1)]
    cur = back[0]
    while True:
        more = (cur >= 0) & (cur != source)
        if not more.any():
            break
        cur = np.where(more, pred[np.where(more, cur, 0)], -1)
        back.append(cur)
    steps = np.stack(back, axis=1)
    n = (steps >= 0).sum(axis=1)
    # Row g's path is steps[g, n-1], ..., steps[g, 0]; after it, -1.
    k = np.arange(steps.shape[1])
    col = np.where(k[None, :] < n[:, None], n[:, None] - 1 - k[None, :], 0)
    return np.where(k[None, :] < n[:, None], np.take_along_axis(steps, col, axis=1), -1)
