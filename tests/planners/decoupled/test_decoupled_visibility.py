"""``roadmap: visibility``: the tangent graph's paths against independently computed exact
shortest paths, and the Voronoi roadmap on the same seeds."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from cosim.errors import ScenarioError
from cosim.planners.decoupled import plan_decoupled
from cosim.planners.decoupled.obstacles import build_obstacles
from cosim.planners.decoupled.visibility import visibility_graph
from cosim.scenario.model import CircleZone

from ._reference import min_zone_clearance, optimal_cost, random_scenario

SEEDS = list(range(12))


def _roadmap(sc, roadmap):
    opts = dataclasses.replace(sc.planner.decoupled, roadmap=roadmap)
    return dataclasses.replace(sc, planner=dataclasses.replace(sc.planner, decoupled=opts))


@pytest.mark.parametrize("seed", SEEDS)
def test_visibility_is_within_one_percent_of_the_exact_optimum(seed):
    """The exact optimum around the inflated zones is computed on the visibility graph of
    64-gons inscribed in them (shapely predicates, scipy Dijkstra, the optimal assignment),
    which is below it by under 0.12 % (1 - cos(pi / 64) of the arcs)."""
    sc = _roadmap(random_scenario(seed), "visibility")
    plan = plan_decoupled(sc)
    exact = optimal_cost(sc, sc.planner.decoupled.inflate, quad_segs=16)
    assert abs(plan.cost_m - exact) <= 0.01 * exact, (plan.cost_m, exact)
    for up in plan.uavs.values():
        assert min_zone_clearance(sc, up.path.sample(0.05, 0.05)) >= -1e-6, up.uav_id


@pytest.mark.parametrize("seed", SEEDS)
def test_voronoi_is_within_five_percent_and_two_metres_on_the_same_seeds(seed):
    sc = random_scenario(seed)
    exact = optimal_cost(sc, sc.planner.decoupled.inflate, quad_segs=16)
    assert plan_decoupled(sc).cost_m <= 1.05 * exact + 2.0


def test_the_reference_tells_a_wrong_side_apart():
    """The 1 % bound is not vacuous: going round the far side of a zone is 10 % longer."""
    sc = _roadmap(random_scenario(3), "visibility")
    exact = optimal_cost(sc, sc.planner.decoupled.inflate, quad_segs=16)
    assert optimal_cost(sc, 1.6 * sc.planner.decoupled.inflate, quad_segs=16) > 1.01 * exact


def test_tangent_edges_clear_the_zones_and_circle_the_arcs():
    zones = (CircleZone("a", (20.0, 0.0), 5.0), CircleZone("b", (40.0, 3.0), 4.0))
    obst = build_obstacles(zones, (), 1.15, np.array([[0.0, 0.0], [60.0, 0.0]]), ["s", "g"])
    g = visibility_graph(np.array([[0.0, 0.0], [60.0, 0.0]]), obst, 100.0)
    a, b = g.nodes_m[g.edges[:, 0]], g.nodes_m[g.edges[:, 1]]
    assert not obst.inflated.blocked(a, b).any()
    # No direct edge between the terminals (zone a is in the way), and every node lies
    # outside the inflated circles.
    assert not any(set(e) == {0, 1} for e in g.edges.tolist())
    d = np.linalg.norm(g.nodes_m[:, None, :] - obst.inflated.centres_m[None], axis=2)
    assert (d > obst.inflated.radii_m[None, :]).all()


def test_roadmap_option_is_validated(parse):
    head = "battlefield: [0, 0, 50, 50]\naltitude_m: 50\naircraft: mav85\n" \
           "uavs:\n  - {id: u, position: [5, 5], velocity: [13, 0]}\ntargets:\n  - {id: t, position: [40, 40]}\n"
    assert parse(head + "planner: {decoupled: {roadmap: visibility}}\n").planner.decoupled.roadmap == "visibility"
    assert parse(head).planner.decoupled.roadmap == "voronoi"
    with pytest.raises(ScenarioError, match="planner.decoupled.roadmap: must be one of voronoi, visibility"):
        parse(head + "planner: {decoupled: {roadmap: grid}}\n")
