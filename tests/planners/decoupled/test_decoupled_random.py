"""Seeded random scenarios against independently computed optima."""

from __future__ import annotations

import numpy as np
import pytest

from cosim.planners.decoupled import plan_decoupled

from ._reference import min_zone_clearance, optimal_cost, random_scenario

SEEDS = list(range(24))


@pytest.mark.parametrize("seed", SEEDS)
def test_random_scenario_against_optimum(seed):
    sc = random_scenario(seed)
    plan = plan_decoupled(sc)
    # Every target once, every UAV one target.
    assigned = [t for up in plan.uavs.values() for t in up.targets]
    assert sorted(assigned) == sorted(t.id for t in sc.targets)
    assert all(len(up.targets) == 1 for up in plan.uavs.values())
    # No path (arcs included, sampled every 5 cm) enters a true zone.
    for up in plan.uavs.values():
        assert min_zone_clearance(sc, up.path.sample(0.05, 0.05)) >= -1e-6, up.uav_id
        assert np.allclose(up.path.start_m, sc.uav(up.uav_id).position_m)
        assert np.allclose(up.path.end_m, sc.target(up.targets[0]).position_m)
    # Never below what any path outside the true zones can do; near the inflated optimum.
    lower = optimal_cost(sc, 1.0)
    upper = optimal_cost(sc, sc.planner.decoupled.inflate)
    assert plan.cost_m >= lower - 1e-6
    assert plan.cost_m <= 1.05 * upper + 2.0


def test_reference_lower_bound_is_below_the_inflated_optimum():
    """The two references bracket the planner only if the true-zone optimum is the smaller."""
    for seed in SEEDS[:6]:
        sc = random_scenario(seed)
        assert optimal_cost(sc, 1.0) <= optimal_cost(sc, 1.15) + 1e-9


def _polyline_length(points):
    p = np.asarray(points, dtype=float)
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum()) if len(p) > 1 else 0.0


@pytest.mark.parametrize("seed", SEEDS[:8])
def test_each_stage_shortens(seed):
    """Roadmap path >= greedy line of sight >= tightened polyline >= filleted path."""
    plan = plan_decoupled(random_scenario(seed))
    for c in plan.details["candidates"]:
        if c["cost"] is None or any("detour" in n for n in c["notes"]):
            continue
        raw, los, tight = (_polyline_length(c[k]) for k in ("raw", "line_of_sight", "shortened"))
        assert raw >= los - 1e-9 and los >= tight - 1e-9
        assert c["length_m"] <= tight + 1e-9
