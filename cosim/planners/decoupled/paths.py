"""Cheapest roadmap paths (``cheapest_paths.m``) with Dijkstra from scipy's csgraph, and the
other routes tried beside them (:func:`routes_from`)."""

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


#: Other roadmap routes tried per path (:func:`routes_from`), and the factor on the
#: edges of the routes found so far.
ALTERNATIVES = 2
ALTERNATIVE_PENALTY = 3.0


def routes_from(graph: Graph, source: int, goals: np.ndarray, count: int = ALTERNATIVES
                ) -> tuple[np.ndarray, list[list[np.ndarray]]]:
    """The cheapest roadmap route from ``source`` to each goal and up to ``count`` others.

    Line of sight and tightening only shorten a route within its way round the zones, so a
    cheapest roadmap route on the wrong side of a zone stays there (15 % longer than the
    shortest path was seen). Each round multiplies the cost of every edge the source's
    routes so far use by :data:`ALTERNATIVE_PENALTY` and runs Dijkstra again: the next
    cheapest routes that leave those edges. :func:`refine_many` keeps the best of them after
    shortening.

    Every route is a row of node indices (:func:`.paths.cheapest_routes`), the rounds'
    routes compared as rows.

    Routes are not merged by homotopy class (around the zones and threat ranges): two
    distinct Voronoi routes enclose a Voronoi cell between them, so they pass its site on
    different sides, and every inner site is an obstacle; measured at 100 x 100 x 30 zones,
    0.5 % of the alternatives repeat an earlier route's class (through a terminal's
    connections). After line of sight 4.5 % do, but their tightened lengths differ by up to
    59 m (the tightener stops after a few sweeps), so a class is not a result.

    Returns
    -------
    cost : ndarray, shape (len(goals),)
        The cheapest route's cost to each goal (``inf``: none).
    routes : list of list of ndarray, shape (n, 2)
        ``routes[j]``: the node positions of the cheapest route to ``goals[j]`` (empty if
        none), then the other routes (repeats of an earlier route left out).
    """
    n = len(graph.nodes_m)
    lo = np.minimum(graph.edges[:, 0], graph.edges[:, 1])
    key = lo * n + np.maximum(graph.edges[:, 0], graph.edges[:, 1])
    cost, seqs, lengths = cheapest_routes(graph, np.array([source]), goals)
    rounds, sizes = [seqs[0]], [lengths[0]]
    weight = graph.cost
    for _ in range(count):
        a, b = rounds[-1][:, :-1], rounds[-1][:, 1:]
        step = b >= 0
        used = np.minimum(a[step], b[step]) * n + np.maximum(a[step], b[step])
        weight = np.where(np.isin(key, used), weight * ALTERNATIVE_PENALTY, weight)
        _, seqs, lengths = cheapest_routes(graph, np.array([source]), goals, weight)
        rounds.append(seqs[0])
        sizes.append(lengths[0])
    width = max(r.shape[1] for r in rounds)
    padded = np.stack([np.pad(r, ((0, 0), (0, width - r.shape[1])), constant_values=-1) for r in rounds])
    # Round q's route to goal j is new if it exists and equals no earlier round's.
    new = np.stack(sizes) > 0
    for q in range(1, len(rounds)):
        new[q] &= ~(padded[:q] == padded[q]).all(axis=2).any(axis=0)
    new[0] = True
    # One gather per round; each route is a view of its row.
    xy = graph.nodes_m[padded]
    size = np.stack(sizes).tolist()
    routes = [[xy[q, j, :size[q][j]] for q in np.flatnonzero(new[:, j]).tolist()] for j in range(len(goals))]
    return cost[0], routes
