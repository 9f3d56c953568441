"""Roadmap routes: Dijkstra's paths as index rows and the alternatives, against plain
reference implementations (a predecessor walk per goal, a COO matrix, a loop of rounds)."""

from __future__ import annotations

from itertools import pairwise

import numpy as np
import pytest
from scipy.sparse import csgraph, csr_matrix

from cosim.bench.decoupled import large_scenario
from cosim.planners.decoupled.aircraft_data import roll_time_s
from cosim.planners.decoupled.context import make_context, roadmap_graph
from cosim.planners.decoupled.paths import ALTERNATIVE_PENALTY, Graph, cheapest_paths, cheapest_routes, routes_from


def _graph(seed: int) -> tuple[Graph, np.ndarray, np.ndarray]:
    sc = large_scenario(seed=seed, n_uav=5, n_target=7, n_zone=10, n_threat=4, size_m=800.0)
    terminals = np.array([u.position_m for u in sc.uavs] + [t.position_m for t in sc.targets])
    names = [u.id for u in sc.uavs] + [t.id for t in sc.targets]
    ctx = make_context(sc.nfz, sc.threats, sc.planner.decoupled, terminals, terminals, names, roll_time_s(sc), 13.41)
    return roadmap_graph(ctx, terminals), np.arange(5), 5 + np.arange(7)


def _matrix(g: Graph, cost: np.ndarray) -> csr_matrix:
    """The adjacency as a COO matrix of each node pair's cheapest edge."""
    n = len(g.nodes_m)
    best: dict[tuple[int, int], float] = {}
    for (a, b), c in zip(g.edges.tolist(), (cost + 1e-9).tolist(), strict=True):
        if a != b:
            k = (min(a, b), max(a, b))
            best[k] = min(best.get(k, np.inf), c)
    keys = sorted(best)
    return csr_matrix(([best[k] for k in keys], ([k[0] for k in keys], [k[1] for k in keys])), shape=(n, n))


def _walk(pred: np.ndarray, s: int, g: int) -> list[int]:
    seq = [g]
    while seq[-1] != s:
        seq.append(int(pred[seq[-1]]))
    return seq[::-1]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_cheapest_routes_are_the_predecessor_walks(seed):
    g, sources, goals = _graph(seed)
    # A repeated edge (dearer) and a self-loop: the cheapest is kept, the loop dropped.
    g = Graph(g.nodes_m, np.vstack([g.edges, g.edges[:1, ::-1], [[3, 3]]]), np.r_[g.cost, 2 * g.cost[0] + 1, 0.0])
    cost = g.cost * np.random.default_rng(seed).uniform(1, 3, len(g.cost))
    ref = _matrix(g, cost)
    assert (abs(g.matrix(cost) - ref)).max() == 0.0
    dist, pred = csgraph.dijkstra(ref, directed=False, indices=sources, return_predecessors=True)
    got, seqs, lengths = cheapest_routes(g, sources, goals, cost)
    assert np.array_equal(got, dist[:, goals])
    _, nodes = cheapest_paths(g, sources, goals, cost)
    for i, s in enumerate(sources.tolist()):
        for j, t in enumerate(goals.tolist()):
            want = _walk(pred[i], s, t)
            assert nodes[i][j] == want
            assert seqs[i][j, :lengths[i, j]].tolist() == want and (seqs[i][j, lengths[i, j]:] == -1).all()


def test_an_unreachable_goal_and_a_goal_at_the_source():
    nodes = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [5.0, 5.0]])
    g = Graph(nodes, np.array([[0, 1], [1, 2]]), np.array([1.0, 1.0]))
    cost, seqs, lengths = cheapest_routes(g, np.array([0]), np.array([2, 3, 0]))
    assert cost.tolist() == [[2.0 + 2e-9, np.inf, 0.0]]
    assert lengths.tolist() == [[3, 0, 1]]
    assert cheapest_paths(g, np.array([0]), np.array([2, 3, 0]))[1] == [[[0, 1, 2], [], [0]]]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_alternatives_are_the_rounds_of_penalised_dijkstra(seed):
    """Each round multiplies the edges of the previous round's routes (to every goal) by the
    penalty; a route equal to an earlier one of its goal is left out."""
    g, sources, goals = _graph(seed)
    for s in sources.tolist():
        cost, routes = routes_from(g, s, goals, count=2)
        weight = g.cost.copy()
        _, first = cheapest_paths(g, np.array([s]), goals)
        seen = [[tuple(q)] for q in first[0]]
        latest = first[0]
        key = [tuple(sorted(e)) for e in g.edges.tolist()]
        for _ in range(2):
            used = {tuple(sorted(e)) for q in latest for e in pairwise(q)}
            weight = np.array([w * ALTERNATIVE_PENALTY if k in used else w for k, w in zip(key, weight, strict=True)])
            _, nodes = cheapest_paths(g, np.array([s]), goals, weight)
            latest = nodes[0]
            for j, q in enumerate(latest):
                if q and tuple(q) not in seen[j]:
                    seen[j].append(tuple(q))
        assert np.array_equal(cost, cheapest_paths(g, np.array([s]), goals)[0][0])
        for j in range(len(goals)):
            assert len(routes[j]) == len(seen[j])
            for r, q in zip(routes[j], seen[j], strict=True):
                assert np.array_equal(r, g.nodes_m[list(q)])
        assert any(len(r) > 1 for r in routes)
