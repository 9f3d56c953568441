"""The combined planner's limits: the model's size is checked before building, and the
wall-clock limit covers building and diagnosing, not only HiGHS's run (issue 14 point 4)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from cosim.errors import NoPlanError
from cosim.planners.combined import build, plan_combined, prepare
from cosim.planners.combined.diagnose import explain_infeasible
from cosim.planners.combined.problem import MAX_MODEL_COLUMNS, MAX_MODEL_ROWS, check_size, size_lower_bound
from cosim.scenario.load import load_scenario
from cosim.scenario.model import Target


def _many_targets(repo_root, n: int, **options):
    """m1 with ``n`` known targets spread over the field, clear of its zones."""
    sc = load_scenario(repo_root / "scenarios" / "m1.yaml")
    rng = np.random.default_rng(0)
    pts: list[tuple[float, float]] = []
    while len(pts) < n:
        q = (float(rng.uniform(100, 1900)), float(rng.uniform(100, 1900)))
        if all(z.signed_distance_m(q) > 60 for z in sc.nfz):
            pts.append(q)
    combined = dataclasses.replace(sc.planner.combined, **options)
    return dataclasses.replace(sc, targets=tuple(Target(f"t{i}", q) for i, q in enumerate(pts)),
                               planner=dataclasses.replace(sc.planner, combined=combined))


@pytest.mark.parametrize("formulation", ["thesis", "improved"])
def test_size_lower_bound_is_a_lower_bound(repo_root, formulation):
    for n, steps in ((5, 12), (30, 10)):
        pb = prepare(_many_targets(repo_root, n, formulation=formulation, time_steps=steps))
        cols, rows = size_lower_bound(pb)
        milp = build(pb)
        assert cols <= milp.columns and rows <= milp.rows
        # ... and not a vacuous one: the visit and zone families are most of the model.
        assert cols >= 0.5 * milp.columns and rows >= 0.5 * milp.rows


def test_a_model_over_the_size_limit_is_refused_before_building(repo_root, monkeypatch):
    # 200 targets, 4 UAVs, 20 steps: once built for minutes past its 60 s limit (issue 14).
    sc = _many_targets(repo_root, 200, time_steps=20, time_limit_s=60.0)
    built = []
    monkeypatch.setattr("cosim.planners.combined.build_improved", lambda *a, **k: built.append(1))
    with pytest.raises(NoPlanError, match=f"over its limit of {MAX_MODEL_COLUMNS} columns and {MAX_MODEL_ROWS} rows"):
        plan_combined(sc)
    assert not built
    # m1 itself is well inside the limit.
    check_size(prepare(load_scenario(repo_root / "scenarios" / "m1.yaml")))


def test_time_limit_covers_building_the_model(repo_root, monkeypatch):
    # 40 targets at 10 steps: about 300 reachability LPs before HiGHS is even called.
    sc = _many_targets(repo_root, 40, time_steps=10, time_limit_s=0.05, warm_start=False)
    runs = []
    from cosim.planners.combined import lexico

    monkeypatch.setattr(lexico, "solve_lexicographic", lambda *a, **k: runs.append(1))
    with pytest.raises(NoPlanError, match=r"no plan within time_limit_s = 0.05 s: it ran out while building "
                                          r"the model \(reachability of target \d+ of 40\)"):
        plan_combined(sc)
    assert not runs


def test_diagnosis_stops_at_the_deadline(repo_root):
    pb = prepare(_many_targets(repo_root, 5, time_steps=12))
    tried = []

    def feasible(sub):
        tried.append(sub.target_ids)
        return True

    msg = explain_infeasible(pb, feasible, deadline=0.0)
    assert not tried
    assert "time_limit_s ran out before the target at fault was found (0 of 5 tried)" in msg
    # Without a deadline every target is tried.
    explain_infeasible(pb, feasible)
    assert len(tried) == 5


@pytest.mark.parametrize("key", ["separation_m", "turn_radius_m"])
def test_state_aware_options_are_validated_by_the_loader(repo_root, key):
    from cosim.errors import InputError
    from cosim.scenario.load import parse_scenario

    text = (repo_root / "scenarios" / "m1.yaml").read_text()

    def parse(value):
        return parse_scenario(text.replace("max_nodes: 500", f"max_nodes: 500, {key}: {value}"),
                              base_dir=repo_root / "scenarios")

    assert getattr(parse(25).planner.combined, key) == 25.0
    with pytest.raises(InputError, match=f"planner.combined.{key}: must not be negative"):
        parse(-3)
    with pytest.raises(InputError, match=f"planner.combined.{key}: must be positive"):
        parse(0)


def test_a_plan_not_decided_for_want_of_time_is_not_called_optimal(repo_root):
    # s4 within 0.1 ms: the primary stage runs (it is always given MIN_STAGE_S), the length
    # stage that decides among its optima does not. That plan was reported "optimal", with a
    # mission cost of 35.7 m beside the decided plan's 30.7 m.
    sc = load_scenario(repo_root / "scenarios" / "s4.yaml")
    decided = plan_combined(sc)
    rushed = plan_combined(dataclasses.replace(sc, planner=dataclasses.replace(
        sc.planner, combined=dataclasses.replace(sc.planner.combined, time_limit_s=1e-4))))
    assert decided.status == "optimal"
    assert rushed.details["stages"]["length"]["status"] == "skipped: time_limit_s reached"
    assert rushed.status == "feasible"
