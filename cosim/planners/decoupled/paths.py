"""Cheapest roadmap paths (``cheapest_paths.m``) with Dijkstra from scipy's csgraph."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import csgraph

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

    def matrix(self) -> np.ndarray:
        """Dense adjacency matrix (``inf`` = no edge); repeated edges keep the cheapest."""
        n = len(self.nodes_m)
        m = np.full((n, n), np.inf)
        i, j = self.edges[:, 0], self.edges[:, 1]
        np.minimum.at(m, (i, j), self.cost + _EPS)
        np.minimum.at(m, (j, i), self.cost + _EPS)
        return m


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
    nodes: list[list[list[int]]] = []
    for i, s in enumerate(sources):
        row = []
        for g in goals:
            if not np.isfinite(dist[i, g]):
                row.append([])
                continue
            seq = [int(g)]
            while seq[-1] != s:
                seq.append(int(pred[i, seq[-1]]))
            row.append(seq[::-1])
        nodes.append(row)
    return cost, nodes
