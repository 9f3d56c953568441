"""No plan: the planner raises NoPlanError (exit code 3) with a reason naming the cause."""

from __future__ import annotations

import dataclasses
import math

import pytest

from cosim.errors import NoPlanError
from cosim.planners.combined import plan_combined
from cosim.scenario.load import load_scenario
from cosim.scenario.model import Battlefield, CircleZone, CombinedOptions, PlannerOptions, Scenario, Target, Uav


def _scenario(targets, nfz=(), **opts) -> Scenario:
    return Scenario(name="far", battlefield=Battlefield(0, 0, 100, 60), altitude_m=50, aircraft="mav85",
                    uavs=(Uav("uav1", (10.0, 30.0), (13.41, 0.0)),), targets=tuple(targets), nfz=tuple(nfz),
                    planner=PlannerOptions(combined=CombinedOptions(**opts)))


@pytest.mark.parametrize("formulation", ["thesis", "improved"])
def test_unreachable_target_is_named_before_solving(formulation):
    sc = _scenario([Target("targ1", (30.0, 30.0)), Target("targ2", (90.0, 30.0))], formulation=formulation,
                   warm_start=False)
    with pytest.raises(NoPlanError, match=r"^targ2 cannot be reached in 3 steps of 1 s; raise time_steps") as exc:
        plan_combined(sc)
    assert exc.value.exit_code == 3
    assert "80.0 m away" in str(exc.value)


def test_blocked_target_is_named_after_solving():
    """Close enough by distance (so no pre-check fires), but the zone leaves no way round."""
    sc = _scenario([Target("targ1", (36.0, 30.0))], nfz=[CircleZone("wall", (23.0, 30.0), 6.0)],
                   formulation="improved", time_steps=2, warm_start=False)
    with pytest.raises(NoPlanError, match=r"^targ1 cannot be reached in 2 steps of 1 s within the speed, force "
                                          r"and no-fly-zone limits; raise time_steps"):
        plan_combined(sc)
    # ... and with time to go round, there is a plan.
    ok = plan_combined(dataclasses.replace(sc, planner=PlannerOptions(combined=dataclasses.replace(
        sc.planner.combined, time_steps=4))))
    assert ok.uavs["uav1"].targets == ("targ1",)


def test_targets_that_cannot_be_served_together():
    sc = _scenario([Target("targ1", (30.0, 45.0)), Target("targ2", (30.0, 15.0))], formulation="improved",
                   time_steps=2, warm_start=False)
    with pytest.raises(NoPlanError, match="the targets cannot all be visited in 2 steps of 1 s"):
        plan_combined(sc)


def test_target_inside_a_modelled_zone():
    sc = _scenario([Target("targ1", (30.0, 33.2))], nfz=[CircleZone("hill", (30.0, 30.0), 3.0)],
                   formulation="improved", warm_start=False)
    # 3.2 m due north of the centre: beyond the octagon's top face (tangent at 3 m): solvable.
    plan_combined(sc)
    # 3.1 m out towards a corner of the octagon (22.5 deg, corner at 3.25 m): outside the
    # circle but inside the polygon the MILP avoids, so no plan can visit it.
    corner = (30.0 + 3.1 * math.cos(math.radians(22.5)), 30.0 + 3.1 * math.sin(math.radians(22.5)))
    sc_corner = _scenario([Target("targ1", corner)], nfz=[CircleZone("hill", (30.0, 30.0), 3.0)],
                          formulation="improved", warm_start=False)
    with pytest.raises(NoPlanError, match="targ1 lies inside the polygon the improved formulation uses for "
                                          "no-fly zone hill"):
        plan_combined(sc_corner)


def test_no_plan_within_the_time_limit_is_exit_3(repo_root):
    sc = load_scenario(repo_root / "scenarios" / "s4.yaml")
    sc = dataclasses.replace(sc, planner=dataclasses.replace(sc.planner, combined=dataclasses.replace(
        sc.planner.combined, formulation="improved", time_steps=30, dt_s=0.1, time_limit_s=0.001,
        warm_start=False)))
    with pytest.raises(NoPlanError, match="no plan within time_limit_s"):
        plan_combined(sc)
