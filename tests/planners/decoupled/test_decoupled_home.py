"""Return to base."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from cosim.errors import NoPlanError
from cosim.planners.decoupled import plan_decoupled, plan_home


def _clear(sc, path):
    pts = path.sample(0.05, 0.05)
    return min(z.signed_distance_m(tuple(p)) for z in sc.nfz for p in pts)


def test_home_to_origin(thesis):
    sc = thesis["s1"]
    path = plan_home(sc, "uav1")
    assert np.allclose(path.start_m, sc.uav("uav1").position_m)
    assert np.allclose(path.end_m, (0.0, 0.0))
    assert _clear(sc, path) >= -1e-6


def test_home_around_a_zone_to_the_base(parse):
    sc = parse("""
battlefield: [0, 0, 60, 60]
altitude_m: 50
aircraft: mav85
base: [5, 5]
uavs:
  - {id: uav1, position: [50, 50], velocity: [0, 13]}
targets:
  - {id: targ1, position: [55, 10]}
nfz:
  - {id: nfz1, center: [28, 28], radius_m: 8}
planner: {decoupled: {turn_in: false}}
""")
    path = plan_home(sc, (45.0, 45.0), math.radians(45.0))
    assert plan_home(sc, position_m=(45.0, 45.0)).length_m == pytest.approx(path.length_m)
    assert np.allclose(path.end_m, (5.0, 5.0))
    assert _clear(sc, path) >= -1e-6
    straight = np.hypot(40, 40)
    assert straight < path.length_m < 1.2 * straight


def test_no_targets_left_sends_everyone_home(thesis):
    sc = dataclasses.replace(thesis["s2"], targets=())
    plan = plan_decoupled(sc)
    assert plan.cost_m == 0.0
    for uid, up in plan.uavs.items():
        assert up.targets == () and up.target_s_m == ()
        assert np.allclose(up.path.start_m, sc.uav(uid).position_m)
        assert np.allclose(up.path.end_m, sc.home_m)
        assert up.return_path is up.path
        assert any("path leads home" in n for n in up.notes)
    assert set(plan.details["return_paths"]) == {"uav1", "uav2"}


def test_home_inside_a_zone_is_no_plan(parse):
    sc = parse("""
battlefield: [0, 0, 60, 60]
altitude_m: 50
aircraft: mav85
uavs:
  - {id: uav1, position: [50, 50], velocity: [0, 13]}
targets:
  - {id: targ1, position: [55, 10]}
nfz:
  - {id: nfz1, center: [2, 2], radius_m: 5}
""")
    with pytest.raises(NoPlanError, match="base"):
        plan_home(sc, "uav1")


def test_home_turn_in_from_the_current_course(thesis):
    from cosim.planners.decoupled.aircraft_data import roll_time_s
    from cosim.planners.decoupled.heading import initial_direction

    sc = thesis["s4"]
    sc = dataclasses.replace(sc, planner=dataclasses.replace(
        sc.planner, decoupled=dataclasses.replace(sc.planner.decoupled, turn_in=True)))
    course = math.radians(90.0)  # flying east, home is south-west
    path = plan_home(sc, (30.0, 27.0), course)
    # The roll-in along the course (the fastest UAV's speed times the roll time), then the turn.
    roll, turn = path.segments[:2]
    assert type(roll).__name__ == "Line" and type(turn).__name__ == "Arc"
    assert roll.length_m == pytest.approx(max(u.speed_mps for u in sc.uavs) * roll_time_s(sc))
    assert np.allclose(initial_direction(path), (1.0, 0.0), atol=1e-9)
    assert np.allclose(path.end_m, (0.0, 0.0))
    assert _clear(sc, path) >= -1e-6
