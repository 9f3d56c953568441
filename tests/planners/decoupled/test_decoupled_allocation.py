"""Allocation: unequal counts (thesis), several targets per UAV (MILP), min-max."""

from __future__ import annotations

import dataclasses
import itertools
import math
from itertools import pairwise

import numpy as np
import pytest

from cosim.planners.decoupled import plan_decoupled
from cosim.planners.decoupled.allocation import assign_multi, assign_one_per_uav, make_slots
from cosim.scenario.model import Target

FIELD = """
battlefield: [0, 0, 100, 100]
altitude_m: 50
aircraft: mav85
"""


def _targets(*values):
    return tuple(Target(f"targ{k + 1}", (10.0 * k, 50.0), v) for k, v in enumerate(values))


def test_slots_duplicate_the_most_valuable_and_halve_it():
    s = make_slots(_targets(300, 100), 4)
    # 300 > 2 * 100: after one duplicate targ1 is still worth 150 > 100, so it draws a third UAV.
    assert s.slots == (0, 1, 0, 0)
    assert s.values == (300, 100, 0, 0)
    s = make_slots(_targets(150, 100), 4)
    assert s.slots == (0, 1, 0, 1)
    assert s.hidden == ()


def test_slots_hide_the_lowest_valued():
    s = make_slots(_targets(10, 50, 30, 40), 2)
    assert s.slots == (1, 3) and s.hidden == (0, 2)


def test_more_uavs_than_targets(parse):
    sc = parse(FIELD + """
uavs:
  - {id: uav1, position: [10, 10], velocity: [0, 13]}
  - {id: uav2, position: [50, 10], velocity: [0, 13]}
  - {id: uav3, position: [90, 10], velocity: [0, 13]}
targets:
  - {id: targ1, position: [20, 80], value: 300}
  - {id: targ2, position: [80, 80], value: 100}
nfz:
  - {id: nfz1, center: [50, 50], radius_m: 8}
""")
    plan = plan_decoupled(sc)
    got = sorted(t for up in plan.uavs.values() for t in up.targets)
    assert got == ["targ1", "targ1", "targ2"]
    assert plan.details["duplicates"] == ["targ1"]
    assert all(len(up.targets) == 1 for up in plan.uavs.values())


def test_more_targets_than_uavs_hides_the_lowest(parse):
    sc = parse(FIELD + """
uavs:
  - {id: uav1, position: [10, 10], velocity: [0, 13]}
  - {id: uav2, position: [90, 10], velocity: [0, 13]}
targets:
  - {id: targ1, position: [20, 80], value: 10}
  - {id: targ2, position: [40, 80], value: 50}
  - {id: targ3, position: [60, 80], value: 30}
  - {id: targ4, position: [80, 80], value: 40}
""")
    plan = plan_decoupled(sc)
    assert sorted(t for up in plan.uavs.values() for t in up.targets) == ["targ2", "targ4"]
    assert plan.details["hidden_targets"] == ["targ1", "targ3"]
    assert {c["to"] for c in plan.details["candidates"]} == {"targ2", "targ4"}


def test_assignment_matches_brute_force():
    rng = np.random.default_rng(3)
    for n in range(2, 7):
        c = rng.uniform(1, 100, (n, n))
        c[rng.uniform(size=(n, n)) < 0.2] = np.inf
        best = min((sum(c[i, p[i]] for i in range(n)), p) for p in itertools.permutations(range(n)))
        if not np.isfinite(best[0]):
            continue
        got = assign_one_per_uav(c, c, "min-sum")
        assert sum(c[i, got[i]] for i in range(n)) == pytest.approx(best[0])
        got = assign_one_per_uav(c, c, "min-max")
        best_max = min(max(c[i, p[i]] for i in range(n)) for p in itertools.permutations(range(n)))
        assert max(c[i, got[i]] for i in range(n)) == pytest.approx(best_max)


def test_min_max_uses_completion_time(parse):
    text = FIELD + """
uavs:
  - {id: uav1, position: [10, 10], velocity: [13.41, 0]}
  - {id: uav2, position: [40, 10], velocity: [2, 0]}
targets:
  - {id: targ1, position: [12, 14]}
  - {id: targ2, position: [30, 40]}
"""
    s_sum = plan_decoupled(parse(text + "planner: {decoupled: {turn_in: false}}\n"))
    s_max = plan_decoupled(parse(text + "planner: {decoupled: {objective: min-max, turn_in: false}}\n"))
    assert s_sum.uavs["uav1"].targets == ("targ1",)
    assert s_max.uavs["uav1"].targets == ("targ2",)
    speed = {"uav1": 13.41, "uav2": 2.0}

    def worst(p):
        return max(up.length_m / speed[u] for u, up in p.uavs.items())

    assert worst(s_max) < worst(s_sum)
    assert s_sum.cost_m < s_max.cost_m


def test_multi_matches_brute_force():
    rng = np.random.default_rng(7)
    for _ in range(5):
        nu, nt = 2, 4
        first = rng.uniform(5, 50, (nu, nt))
        legs = rng.uniform(5, 50, (nt, nt))
        np.fill_diagonal(legs, np.inf)
        got = assign_multi(first, legs, np.ones(nu), 3, "min-sum")

        def cost(u, seq, first=first, legs=legs):
            return first[u, seq[0]] + sum(legs[a, b] for a, b in pairwise(seq)) if seq else 0.0

        best = np.inf
        for owner in itertools.product(range(nu), repeat=nt):
            groups = [[t for t in range(nt) if owner[t] == u] for u in range(nu)]
            if any(len(g) > 3 for g in groups):
                continue
            best = min(best, sum(min(cost(u, p) for p in itertools.permutations(g)) if g else 0.0
                                 for u, g in enumerate(groups)))
        assert sorted(t for s in got for t in s) == list(range(nt))
        assert sum(cost(u, s) for u, s in enumerate(got)) == pytest.approx(best)


def test_multi_task_plan(parse):
    sc = parse(FIELD + """
uavs:
  - {id: uav1, position: [10, 10], velocity: [0, 13]}
  - {id: uav2, position: [90, 10], velocity: [0, 13]}
targets:
  - {id: targ1, position: [15, 40]}
  - {id: targ2, position: [20, 70]}
  - {id: targ3, position: [85, 50]}
  - {id: targ4, position: [80, 85]}
  - {id: targ5, position: [50, 90]}
nfz:
  - {id: nfz1, center: [18, 55], radius_m: 5}
planner: {decoupled: {allocation: multi, max_tasks_per_uav: 3}}
""")
    plan = plan_decoupled(sc)
    seen = [t for up in plan.uavs.values() for t in up.targets]
    assert sorted(seen) == ["targ1", "targ2", "targ3", "targ4", "targ5"]
    assert plan.details["hidden_targets"] == []
    for up in plan.uavs.values():
        assert len(up.targets) <= 3
        assert list(up.target_s_m) == sorted(up.target_s_m)
        for tid, s in zip(up.targets, up.target_s_m, strict=True):
            assert np.allclose(up.path.point_at(s), sc.target(tid).position_m, atol=1e-6)
        pts = up.path.sample(0.05, 0.05)
        assert (np.linalg.norm(pts - [18, 55], axis=1) >= 5 - 1e-6).all()
    # One UAV cannot do all five with max_tasks_per_uav 3; with 1 it is infeasible.
    from cosim.errors import NoPlanError
    one = dataclasses.replace(sc, planner=dataclasses.replace(
        sc.planner, decoupled=dataclasses.replace(sc.planner.decoupled, max_tasks_per_uav=2)))
    with pytest.raises(NoPlanError, match="5 targets cannot be visited by 2 UAVs"):
        plan_decoupled(one)


def test_multi_min_max_balances(parse):
    base = FIELD + """
uavs:
  - {id: uav1, position: [10, 10], velocity: [0, 13]}
  - {id: uav2, position: [14, 10], velocity: [0, 13]}
targets:
  - {id: targ1, position: [12, 30]}
  - {id: targ2, position: [12, 50]}
  - {id: targ3, position: [12, 70]}
  - {id: targ4, position: [12, 90]}
"""
    opt = "planner: {decoupled: {allocation: multi, max_tasks_per_uav: 4, objective: %s}}\n"
    p_sum = plan_decoupled(parse(base + opt % "min-sum"))
    p_max = plan_decoupled(parse(base + opt % "min-max"))
    longest = lambda p: max(up.length_m for up in p.uavs.values())  # noqa: E731
    assert longest(p_max) < longest(p_sum)
    assert p_sum.cost_m <= p_max.cost_m + 1e-9
    assert all(up.targets for up in p_max.uavs.values())


def _completion_s(starts, speeds, targets, owner):
    """Max over UAVs of (shortest straight tour of its targets / speed), seconds."""
    worst = 0.0
    for u, (start, speed) in enumerate(zip(starts, speeds, strict=True)):
        mine = [targets[k] for k in range(len(targets)) if owner[k] == u]
        length = min(sum(math.dist(p, q) for p, q in zip((start, *order), order, strict=False))
                     for order in itertools.permutations(mine))
        worst = max(worst, length / speed)
    return worst


def _brute_min_max(starts, speeds, targets):
    """The split of the targets between the UAVs (owner per target) with the least
    :func:`_completion_s`, by brute force over every split and visiting order."""
    return min(itertools.product(range(len(starts)), repeat=len(targets)),
               key=lambda owner: _completion_s(starts, speeds, targets, owner))


SLOW_FAST = FIELD + """
uavs:
  - {id: slow, position: [10, 10], velocity: [0, 3]}
  - {id: fast, position: [90, 10], velocity: [0, 15]}
targets:
  - {id: t1, position: [20, 40]}
  - {id: t2, position: [30, 60]}
  - {id: t3, position: [60, 40]}
  - {id: t4, position: [75, 70]}
planner: {decoupled: {allocation: multi, objective: min-max, max_tasks_per_uav: 4, turn_in: false}}
"""


def test_multi_min_max_weighs_uav_speed(parse):
    """A slow and a fast UAV, four targets, no zones (every path is straight): the plan's
    slowest completion time is the brute-force optimum of max(length / speed), which here is
    not the optimum of max(length) (so a planner ignoring speed fails)."""
    sc = parse(SLOW_FAST)
    starts = [u.position_m for u in sc.uavs]
    speeds = [u.speed_mps for u in sc.uavs]
    targets = [t.position_m for t in sc.targets]
    want = _completion_s(starts, speeds, targets, _brute_min_max(starts, speeds, targets))
    # The instance tells the objectives apart: the split best for max(length) is slower.
    by_length = _brute_min_max(starts, [1.0, 1.0], targets)
    assert _completion_s(starts, speeds, targets, by_length) > 1.2 * want
    plan = plan_decoupled(sc)
    got = max(plan.uavs[u.id].length_m / u.speed_mps for u in sc.uavs)
    assert got == pytest.approx(want, rel=1e-6)
    # The same through the allocation alone.
    first = np.array([[math.dist(s, t) for t in targets] for s in starts])
    legs = np.array([[math.dist(p, q) for q in targets] for p in targets])
    seqs = assign_multi(first, legs, np.array(speeds), 4, "min-max")
    times = [(first[u, sq[0]] + sum(legs[a, b] for a, b in zip(sq, sq[1:], strict=False))) / speeds[u] if sq else 0.0
             for u, sq in enumerate(seqs)]
    assert max(times) == pytest.approx(want, rel=1e-9)
