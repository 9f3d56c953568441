"""The lexicographic solve's shortcuts give the answer of the full stages, and its time is counted.

Two shortcuts of :mod:`cosim.planners.combined.lexico` and :mod:`.effort` save HiGHS work
on the thesis case: ``tbar`` tried at its lower bound instead of a separate time stage, and
each effort piece taken from its LP relaxation when that has integer witnesses. Each test
forces the long way and checks that the plan is the same.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.sparse as sp

from cosim.planners.combined import effort as effort_mod
from cosim.planners.combined import plan_combined
from cosim.planners.combined.lexico import solve_lexicographic, step_lengths
from cosim.planners.combined.model import INF, Milp
from cosim.planners.combined.problem import prepare
from cosim.planners.combined.thesis import build_thesis
from cosim.scenario.load import load_scenario

SCENARIOS = ("s1", "s2", "s3", "s4", "s5")


def _steps(plan) -> np.ndarray:
    return np.array([plan.details["steps"][u] for u in sorted(plan.details["steps"])])


@pytest.mark.parametrize("name", SCENARIOS)
def test_effort_pieces_from_the_relaxation_are_the_milp_optimum(repo_root, monkeypatch, name):
    sc = load_scenario(repo_root / "scenarios" / f"{name}.yaml")
    fast = plan_combined(sc)
    eff = fast.details["stages"]["effort"]
    assert eff["status"] == "optimal" and eff["pieces_milp"] == 0 and eff["pieces_relaxed"] >= len(sc.uavs)
    with monkeypatch.context() as m:
        m.setattr(effort_mod, "_relaxed_optimum", lambda sub, time_limit_s, runs: None)
        slow = plan_combined(sc)
    assert slow.details["stages"]["effort"]["pieces_relaxed"] == 0
    assert slow.details["stages"]["effort"]["status"] == "optimal"
    assert fast.details["visits"] == slow.details["visits"]
    assert np.abs(_steps(fast) - _steps(slow)).max() < 1e-6
    for uid, up in fast.uavs.items():
        assert np.abs(up.forces_n - slow.uavs[uid].forces_n).max() < 1e-6


def test_a_relaxation_without_integer_witnesses_is_not_taken():
    """A piece whose relaxed optimum sits inside a zone (fractional witnesses that no 0/1
    choice completes) must go to the MILP: x >= 1 - M (1 - b1), x <= -1 + M (1 - b2),
    b1 + b2 >= 1, minimise |x| (as a >= x, a >= -x)."""
    big_m = 10.0
    # Columns: x, a, b1, b2.
    a = sp.csr_matrix(np.array([[1.0, 0.0, -big_m, 0.0],
                                [1.0, 0.0, 0.0, big_m],
                                [0.0, 0.0, 1.0, 1.0],
                                [-1.0, 1.0, 0.0, 0.0],
                                [1.0, 1.0, 0.0, 0.0]]))
    sub = Milp(cost=np.array([0.0, 1.0, 0.0, 0.0]), col_lo=np.array([-5.0, 0.0, 0.0, 0.0]),
               col_hi=np.array([5.0, INF, 1.0, 1.0]), integrality=np.array([0, 0, 1, 1], np.int32),
               is_binary=np.array([False, False, True, True]), a=a,
               row_lo=np.array([1.0 - big_m, -INF, 1.0, 0.0, 0.0]),
               row_hi=np.array([INF, -1.0 + big_m, INF, INF, INF]), blocks={}, families={})
    runs: list = []
    assert effort_mod._relaxed_optimum(sub, 10.0, runs) is None
    x = effort_mod._piece_milp(sub, np.array([1.0, 1.0, 1.0, 0.0]), 10.0, None, runs)
    assert x is not None and abs(x[0]) == pytest.approx(1.0) and x[1] == pytest.approx(1.0)
    assert len(runs) == 3  # LP, witnesses, MILP


@pytest.mark.parametrize("name", SCENARIOS)
def test_tbar_at_its_lower_bound_needs_no_time_stage_and_highs_s_counts_every_stage(repo_root, name):
    plan = plan_combined(load_scenario(repo_root / "scenarios" / f"{name}.yaml"))
    stages = plan.details["stages"]
    assert stages["time"] == {"status": "optimal", "run_s": 0.0, "nodes": 0, "proof": "lower bound reached"}
    counted = sum(float(s["run_s"]) for s in stages.values())
    assert plan.details["highs_s"] == pytest.approx(counted, abs=1e-5)
    # solve_s is the whole planner's time, as the decoupled planner's.
    assert plan.solve_s >= plan.details["highs_s"]


def test_a_loose_lower_bound_falls_back_to_the_time_stage(repo_root):
    """s4 with tbar's lower bound lowered from 2 to 0 (still valid: the optimum is 2
    steps): the try at the bound fails, the time stage runs, and the plan is the same."""
    milp = build_thesis(prepare(load_scenario(repo_root / "scenarios" / "s4.yaml")))
    tb = int(milp.blocks["tbar"])
    assert milp.col_lo[tb] == 2.0
    lo = milp.col_lo.copy()
    lo[tb] = 0.0
    loose = dataclasses.replace(milp, col_lo=lo)
    kw = {"epsilon": 1e-3, "time_limit_s": 60.0, "max_nodes": None, "length_stage": True}
    tight, wide = solve_lexicographic(milp, **kw), solve_lexicographic(loose, **kw)
    assert "proof" not in wide.stages["time"] and wide.stages["time"]["status"] == "optimal"
    assert wide.solution.status == tight.solution.status == "optimal"
    assert wide.primary == pytest.approx(tight.primary, abs=1e-9)
    assert wide.length_m == pytest.approx(tight.length_m, abs=1e-6)
    xw, xt = wide.solution.x, tight.solution.x
    assert np.abs(xw[milp.blocks["s"]] - xt[milp.blocks["s"]]).max() < 1e-6
    assert np.allclose(step_lengths(milp, xw), step_lengths(milp, xt), atol=1e-6)
    # The failed try is HiGHS work too: counted in the total, in no stage.
    staged = sum(float(s["run_s"]) for s in wide.stages.values())
    assert wide.solution.run_s > staged
