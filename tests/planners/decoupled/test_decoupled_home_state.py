"""The path home from an aircraft's state mid-mission: course and bank (issue #16)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from cosim.planners.decoupled import plan_home
from cosim.planners.decoupled.aircraft_data import roll_time_s
from cosim.planners.decoupled.heading import final_direction, initial_direction
from cosim.planners.decoupled.obstacles import build_obstacles
from cosim.planners.decoupled.start import G_MPS2, leads_many, side_lead
from cosim.planners.path import Arc, Line, Path

SPEED = 13.41
ROLL_S = 0.6
R = 6.5
#: The bank of a minimum-radius turn at SPEED, radians.
TURN_BANK = math.atan(SPEED ** 2 / (G_MPS2 * R))

#: The pop-up-wall mission of tests/sim/test_mission.py when t1 is destroyed (10.35 s): the
#: UAV's state then, and the wall 14.5 m ahead.
WALL_STATE = {"position": (61.489, 28.879), "course_deg": 279.05, "bank_deg": 28.29}
WALL = """
battlefield: [0, 0, 80, 60]
altitude_m: 50
aircraft: mav85
base: [8, 8]
uavs:
  - {id: uav1, position: [5, 30], velocity: [13.41, 0]}
targets:
  - {id: t1, position: [60, 30]}
nfz:
  - {id: wall, center: [44, 30], radius_m: 3}
"""


def _course_change(segments):
    return sum(s.sweep_rad for s in segments if isinstance(s, Arc))


def _smooth(path):
    """Whether each segment starts along the direction the one before ends in."""
    for a, b in zip(path.segments, path.segments[1:], strict=False):
        da, db = final_direction(Path((a,))), initial_direction(Path((b,)))
        if da is not None and db is not None and not np.allclose(da, db, atol=1e-6):
            return False
    return True


def _clearance(sc, path):
    pts = path.sample(0.05, 0.05)
    return min(z.signed_distance_m(tuple(p)) for z in sc.nfz for p in pts)


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_from_wings_level_the_roll_is_a_straight_roll_in(side):
    lead = side_lead(np.array([[0.0, 0.0], [30.0, 30.0]]), (0.0, SPEED), R, ROLL_S, side)
    roll, arc = lead.segments
    assert isinstance(roll, Line) and roll.length_m == pytest.approx(SPEED * ROLL_S)
    assert isinstance(arc, Arc) and arc.radius_m == pytest.approx(R) and np.sign(arc.sweep_rad) == side
    # Wings level is the default of the zone-tested leads too.
    obst = build_obstacles((), (), 1.15, np.zeros((0, 2)), [])
    poly = np.array([[0.0, 0.0], [30.0, 30.0]])
    assert [ld.segments for ld in leads_many([poly], [(0.0, SPEED)], R, ROLL_S, obst)[0]] == [
        ld.segments for ld in leads_many([poly], [(0.0, SPEED)], R, ROLL_S, obst, [0.0])[0]]


def test_a_turn_under_way_goes_on_with_the_rest_of_the_roll():
    poly = np.array([[0.0, 0.0], [30.0, -30.0]])  # north, the corner to the right
    half = side_lead(poly, (0.0, SPEED), R, ROLL_S, -1.0, bank_rad=TURN_BANK / 2)
    roll, arc = half.segments
    # Half the roll is left, flown at the current turn's radius.
    assert isinstance(roll, Arc) and roll.sweep_rad < 0
    assert roll.length_m == pytest.approx(SPEED * ROLL_S / 2)
    assert roll.radius_m == pytest.approx(SPEED ** 2 / (G_MPS2 * math.tan(TURN_BANK / 2)))
    assert arc.radius_m == pytest.approx(R) and arc.sweep_rad < 0
    # At the turn's bank the minimum-radius arc starts where the aircraft is.
    full = side_lead(poly, (0.0, SPEED), R, ROLL_S, -1.0, bank_rad=TURN_BANK)
    assert len(full.segments) == 1 and np.allclose(full.segments[0].start_m, (0.0, 0.0))
    assert full.length_m < half.length_m < side_lead(poly, (0.0, SPEED), R, ROLL_S, -1.0).length_m


def test_a_turn_the_other_way_first_rolls_to_wings_level():
    poly = np.array([[0.0, 0.0], [-30.0, 30.0]])  # north, the corner to the left
    bank = math.radians(50.0)  # banked right
    lead = side_lead(poly, (0.0, SPEED), R, ROLL_S, 1.0, bank_rad=bank)
    out, roll_in, arc = lead.segments
    t_out = ROLL_S * bank / TURN_BANK
    assert isinstance(out, Arc) and out.length_m == pytest.approx(SPEED * t_out)
    # The course turns right as much as rolling out linearly from 50 deg turns it.
    assert -out.sweep_rad == pytest.approx(G_MPS2 * t_out * -math.log(math.cos(bank)) / (SPEED * bank))
    assert isinstance(roll_in, Line) and roll_in.length_m == pytest.approx(SPEED * ROLL_S)
    assert arc.sweep_rad > 0 and lead.roll_in_m == pytest.approx(out.length_m + roll_in.length_m)


@pytest.fixture
def wall(parse):
    # As the mission knows the world then: t1 destroyed.
    return dataclasses.replace(parse(WALL), targets=())


def test_home_from_a_right_turn_beside_a_wall_goes_on_turning_right(wall):
    """Banked right, heading at a wall 14.5 m ahead with the base behind it to the left: the
    path home goes on turning right, round the loop and past the wall (main planned a straight
    line, whose bank reversal flew into the wall)."""
    s = WALL_STATE
    path = plan_home(wall, s["position"], math.radians(s["course_deg"]), bank_rad=math.radians(s["bank_deg"]))
    assert np.allclose(path.start_m, s["position"]) and np.allclose(path.end_m, (8.0, 8.0))
    first, second = path.segments[:2]
    assert isinstance(first, Arc) and first.sweep_rad < 0 and first.radius_m > 20.0
    assert isinstance(second, Arc) and second.sweep_rad < -math.pi and second.radius_m == pytest.approx(R)
    assert np.allclose(initial_direction(path), (math.sin(math.radians(s["course_deg"])),
                                                 math.cos(math.radians(s["course_deg"]))), atol=1e-9)
    assert _smooth(path)
    # Clear of the wall by more than its inflated margin: the leg after the loop leaves room
    # for the roll-out drift.
    assert _clearance(wall, path) > 0.15 * 3


def test_home_from_a_left_turn_in_the_same_place_goes_on_turning_left(wall):
    s = WALL_STATE
    path = plan_home(wall, s["position"], math.radians(s["course_deg"]), bank_rad=-math.radians(s["bank_deg"]))
    assert _course_change(path.segments[:2]) > 0 and all(
        getattr(seg, "sweep_rad", 0.0) >= 0 for seg in path.segments[:2])
    assert path.length_m < 0.7 * plan_home(wall, s["position"], math.radians(s["course_deg"]),
                                           bank_rad=math.radians(s["bank_deg"])).length_m
    assert _smooth(path) and _clearance(wall, path) > 0.15 * 3


def test_home_turn_is_aimed_at_the_path_from_its_end(wall):
    """Wings level, the turn onto the line home from the release point leaves a leg that
    passes the wall too close; the path from the turn's end goes round a corner, and the
    turn is tangent to that path's first leg."""
    s = WALL_STATE
    path = plan_home(wall, s["position"], math.radians(s["course_deg"]))
    assert isinstance(path.segments[0], Line) and isinstance(path.segments[1], Arc)
    assert len(path.segments) > 3 and _smooth(path)
    assert _clearance(wall, path) > 0.15 * 3


def test_home_with_no_turn_that_fits_starts_along_its_first_leg(wall):
    """5 m from the wall and flying at its centre: no roll and turn keeps out of it; the path is
    the one along its first leg (the release check's verdict stands)."""
    pos, course = (52.0, 30.0), math.radians(270.0)
    path = plan_home(wall, pos, course, bank_rad=math.radians(20.0))
    assert path.length_m == pytest.approx(plan_home(wall, pos).length_m)
    assert isinstance(path.segments[0], Line)


def test_home_with_turn_in_off_ignores_the_state(wall):
    sc = dataclasses.replace(wall, planner=dataclasses.replace(
        wall.planner, decoupled=dataclasses.replace(wall.planner.decoupled, turn_in=False)))
    s = WALL_STATE
    path = plan_home(sc, s["position"], math.radians(s["course_deg"]), bank_rad=math.radians(s["bank_deg"]))
    assert path.length_m == pytest.approx(plan_home(sc, s["position"]).length_m)
    assert roll_time_s(sc) > 0


def test_a_replan_from_a_banked_uav_goes_on_with_its_turn(wall):
    """The task planner's start takes the UAV's bank too: banked right with the target to the
    right, the path starts with the rest of the roll, flown at the current turn's radius."""
    from cosim.planners.decoupled import plan_decoupled
    from cosim.scenario.model import Target, Uav

    sc = dataclasses.replace(wall, targets=(Target("t1", (40.0, 10.0)),))
    level = Uav("uav1", (20.0, 10.0), (0.0, SPEED))
    banked = dataclasses.replace(level, bank_rad=TURN_BANK / 2)
    first_level = plan_decoupled(dataclasses.replace(sc, uavs=(level,))).uavs["uav1"].path.segments[0]
    path = plan_decoupled(dataclasses.replace(sc, uavs=(banked,))).uavs["uav1"].path
    assert isinstance(first_level, Line)
    first = path.segments[0]
    assert isinstance(first, Arc) and first.sweep_rad < 0 and first.radius_m > 2 * R
    assert first.length_m == pytest.approx(first_level.length_m / 2, rel=0.05) and _smooth(path)
