"""The combined planner returns one decided plan, whichever equal optimum HiGHS meets first.

HiGHS picks among equally good plans by its random seed, its heuristics and its version;
the lexicographic solve (:mod:`cosim.planners.combined.lexico`) must not. Each test
re-plans with a HiGHS option that changes which optimum HiGHS finds first and checks that
the plan (every step's position, the visits) is the same.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from cosim.planners.combined import plan_combined
from cosim.planners.combined import solve as solve_mod
from cosim.planners.combined.lexico import LENGTH_ABS_GAP_M
from cosim.scenario.load import load_scenario

#: HiGHS options that each make HiGHS meet another optimum first (seen on s1, s2 and s5).
PERTURBATIONS = ({"random_seed": 4}, {"random_seed": 2}, {"mip_heuristic_effort": 0.3})


def _steps(plan) -> np.ndarray:
    return np.array([plan.details["steps"][u] for u in sorted(plan.details["steps"])])


def _perturbed(monkeypatch, options):
    load = solve_mod.load

    def perturbed_load(*args, **kwargs):
        h = load(*args, **kwargs)
        for key, value in options.items():
            h.setOptionValue(key, value)
        return h

    monkeypatch.setattr(solve_mod, "load", perturbed_load)


def _assert_same(a, b) -> None:
    assert a.status == b.status == "optimal"
    assert a.details["visits"] == b.details["visits"]
    assert a.objective == pytest.approx(b.objective, abs=1e-9)
    # The length stage's gap lets the shortest length differ by LENGTH_ABS_GAP_M; the plan
    # moves by about as much.
    assert np.abs(_steps(a) - _steps(b)).max() < 10 * LENGTH_ABS_GAP_M


@pytest.mark.parametrize("name", ["s1", "s2", "s3", "s4", "s5"])
def test_thesis_scenarios_plan_the_same_under_other_seeds(repo_root, monkeypatch, name):
    sc = load_scenario(repo_root / "scenarios" / f"{name}.yaml")
    ref = plan_combined(sc)
    for options in PERTURBATIONS:
        with monkeypatch.context() as m:
            _perturbed(m, options)
            _assert_same(plan_combined(sc), ref)


def test_without_the_length_stage_the_optimum_is_not_decided(repo_root, monkeypatch):
    """The perturbations do change HiGHS's pick, so the test above can fail."""
    differs = False
    for name in ("s1", "s2", "s5"):
        sc = load_scenario(repo_root / "scenarios" / f"{name}.yaml")
        sc = dataclasses.replace(sc, planner=dataclasses.replace(sc.planner, combined=dataclasses.replace(
            sc.planner.combined, tie_break=0.0)))
        ref = plan_combined(sc)
        for options in PERTURBATIONS:
            with monkeypatch.context() as m:
                _perturbed(m, options)
                other = plan_combined(sc)
            assert other.objective == pytest.approx(ref.objective, abs=1e-9)
            differs |= bool(np.abs(_steps(other) - _steps(ref)).max() > 1e-3)
    assert differs


@pytest.mark.slow
def test_m1_first_plan_is_the_same_under_another_seed(repo_root, monkeypatch):
    """m1's first combined plan (the flyability golden's): optimal in every stage within
    its node limits, and the same under another seed."""
    sc = load_scenario(repo_root / "scenarios" / "m1.yaml")
    ref = plan_combined(sc)
    assert ref.details["stages"]["effort"]["status"] == "optimal"
    with monkeypatch.context() as m:
        _perturbed(m, {"random_seed": 1})
        _assert_same(plan_combined(sc), ref)
