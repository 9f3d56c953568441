"""The final check and cost from the fillets' arrays are those of the paths they make."""

from __future__ import annotations

import math

import numpy as np
import pytest

import cosim.planners.decoupled.context as context
from cosim.bench.decoupled import large_scenario
from cosim.planners.decoupled import plan_decoupled
from cosim.planners.decoupled.checks import check_and_cost
from cosim.planners.decoupled.costs import path_costs
from cosim.planners.decoupled.obstacles import build_obstacles
from cosim.planners.decoupled.pieces import pieces_of
from cosim.planners.path import Arc, Line, Path
from cosim.scenario.model import Threat


@pytest.fixture(scope="module")
def captured() -> list:
    """fillet_and_check's arguments and results in a seeded 8 x 8 plan (leads, detours,
    threats)."""
    got = []
    real = context.fillet_and_check

    def spy(*args):  # noqa: ANN002, ANN202 - passes through whatever refine_many gives
        out = real(*args)
        got.append((args, out))
        return out

    mp = pytest.MonkeyPatch()
    mp.setattr(context, "fillet_and_check", spy)
    try:
        plan_decoupled(large_scenario(n_uav=8, n_target=8, n_zone=30), progress=lambda m: None)
    finally:
        mp.undo()
    return got


def test_lengths_costs_and_checks_are_the_paths(captured: list) -> None:
    n_lead = 0
    for (_, leads, _, obst, penalty), out in captured:
        paths = [c.make_path() for c in out]
        n_lead += sum(bool(ld) for ld in leads)
        for ld, c, p in zip(leads, out, paths, strict=True):
            assert p.segments[:len(ld)] == ld
            assert c.length_m == p.length_m
        lengths = np.array([p.length_m for p in paths])
        bad, cost = check_and_cost(pieces_of([p.segments for p in paths]), lengths, obst, penalty,
                                   [lambda p=p: p for p in paths], [c.points_m for c in out])
        np.testing.assert_array_equal(bad, [c.bad for c in out])
        np.testing.assert_array_equal(cost, [c.cost for c in out])
    assert n_lead > 0


@pytest.mark.parametrize(("gap_m", "paid"), [(-1e-4, True), (1e-4, False)])
def test_threat_penalty_of_an_arc(gap_m: float, paid: bool) -> None:
    """An arc whose middle comes within a threat's range pays Eq. 3's penalty; one just
    outside does not (no sampled chord decides it)."""
    arc = Arc((0.0, 0.0), 30.0, -math.pi / 2, math.pi)  # from (0, -30) round (30, 0) to (0, 30)
    path = Path((Line((-50.0, -30.0), (0.0, -30.0)), arc, Line((0.0, 30.0), (-50.0, 30.0))))
    rng_m = 20.0
    threat = Threat("t", (30.0 + rng_m + gap_m, 0.0), rng_m, 0.5)
    obst = build_obstacles((), (threat,), 1.0, np.zeros((0, 2)), [])
    cost = path_costs(np.array([path.length_m]), obst, 100.0, pieces_of([path.segments]))
    assert cost[0] == pytest.approx(path.length_m + (50.0 if paid else 0.0), abs=1e-9)


def test_candidate_path_is_made_once() -> None:
    made = []
    path = large_scenario  # any object: the candidate hands back what its source made

    def source():  # noqa: ANN202
        made.append(1)
        return path

    c = context.Candidate(np.zeros((0, 2)), 0.0, np.zeros((0, 2)), source, 1.0, 1.0)
    assert c.feasible and c.path is path and c.path is path and made == [1]
    assert not context.Candidate(np.zeros((0, 2)), 0.0, np.zeros((0, 2)), None, 1.0, 1.0).feasible
