"""The thesis's scenarios against Table 3's partial column."""

from __future__ import annotations

import numpy as np
import pytest

from cosim.planners import Arc, make_plan
from cosim.planners.decoupled import plan_decoupled

#: Table 3, partial (m).
TABLE3 = {"s1": 41.5, "s2": 59.8, "s3": 38.4, "s4": 30.6, "s5": 55.6}


def test_s4_is_two_straight_lines(thesis):
    """s4 is fully legible: both UAVs fly straight past the zone (15.3 m each)."""
    plan = plan_decoupled(thesis["s4"])
    assert plan.cost_m == pytest.approx(30.6, abs=0.3)
    assert {u: p.targets for u, p in plan.uavs.items()} == {"uav1": ("targ1",), "uav2": ("targ2",)}
    for uid, up in plan.uavs.items():
        start = np.asarray(thesis["s4"].uav(uid).position_m)
        goal = np.asarray(thesis["s4"].target(up.targets[0]).position_m)
        assert up.length_m == pytest.approx(np.linalg.norm(goal - start), abs=1e-6)


@pytest.mark.parametrize("name", sorted(TABLE3))
def test_table3_partial_column(thesis, name):
    plan = plan_decoupled(thesis[name])
    assert plan.cost_m == pytest.approx(TABLE3[name], abs=1.5)
    assert sorted(t for up in plan.uavs.values() for t in up.targets) == ["targ1", "targ2"]


@pytest.mark.parametrize("name", sorted(TABLE3))
def test_plan_record(thesis, name):
    sc = thesis[name]
    plan = make_plan(sc, "decoupled")
    assert plan.planner == "decoupled" and plan.status == "optimal" and plan.objective is None
    assert list(plan.uavs) == [u.id for u in sc.uavs]
    assert 0 < plan.solve_s < 5
    for uid, up in plan.uavs.items():
        w = np.asarray(up.waypoints_m)
        assert np.allclose(w[0], sc.uav(uid).position_m)
        assert np.allclose(w[-1], sc.target(up.targets[-1]).position_m)
        assert np.allclose(w, up.path.waypoints(1.0))
        for seg in up.path.segments:
            if isinstance(seg, Arc):
                step = np.linalg.norm(np.diff(seg.sample(1.0), axis=0), axis=1)
                assert step.max() <= 1.0 + 1e-9
        assert up.length_m == pytest.approx(up.path.length_m)
        assert up.target_s_m[-1] == pytest.approx(up.length_m)
    js = plan.to_json()
    assert js["cost_m"] == pytest.approx(plan.cost_m, abs=1e-3)
