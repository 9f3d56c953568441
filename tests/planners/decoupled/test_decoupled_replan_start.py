"""The state-aware start of a replan: the turn delay, the roll under way, negligible turns
(issue #16, "replans alike"; flown in tests/sim/test_replan_banked.py)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import yaml

from cosim.errors import FlightError
from cosim.planners.decoupled.aircraft_data import bank_ahead_rad, roll_time_s, turn_exit_delay_s
from cosim.planners.decoupled.obstacles import build_obstacles
from cosim.planners.decoupled.start import G_MPS2, MIN_BANK_RAD, MIN_TURN_RAD, leads_many, side_lead
from cosim.planners.path import Arc, Line
from cosim.scenario import load_scenario

from .conftest import SCENARIOS

SPEED = 18.0
ROLL_S = 0.6
R = 30.0
DELAY_S = 0.37
TURN_BANK = math.atan(SPEED ** 2 / (G_MPS2 * R))
NORTH = (0.0, SPEED)


def _obst():
    return build_obstacles((), (), 1.15, np.zeros((0, 2)), [])


def _doc(sc, name):
    return yaml.safe_load((sc.aircraft_dir / name).read_text())


def test_banked_away_from_the_turn_the_current_turn_goes_on_for_the_exit_delay_first():
    poly = np.array([[0.0, 0.0], [-60.0, 60.0]])  # north, the corner to the left
    bank = math.radians(40.0)  # banked right
    without = side_lead(poly, NORTH, R, ROLL_S, 1.0, bank_rad=bank)
    lead = side_lead(poly, NORTH, R, ROLL_S, 1.0, bank_rad=bank, exit_delay_s=DELAY_S)
    held, out, roll_in, arc = lead.segments
    assert isinstance(held, Arc) and held.sweep_rad < 0
    assert held.length_m == pytest.approx(SPEED * DELAY_S)
    assert held.radius_m == pytest.approx(SPEED ** 2 / (G_MPS2 * math.tan(bank)))
    # Then the roll-out, the straight roll-in and the turn, as without the delay.
    assert (out.length_m, roll_in.length_m) == pytest.approx(tuple(s.length_m for s in without.segments[:2]))
    assert isinstance(roll_in, Line) and arc.sweep_rad > 0 and arc.radius_m == pytest.approx(R)
    # Banked beyond the turn's bank, the held turn is no tighter than the plan's radius.
    steep = side_lead(poly, NORTH, R, ROLL_S, 1.0, bank_rad=math.radians(60.0), exit_delay_s=DELAY_S)
    assert steep.segments[0].radius_m == pytest.approx(R)


def test_at_the_turns_bank_the_arcs_end_comes_no_sooner_than_the_exit_delay():
    """Banked at the turn's bank with the corner dead ahead, the arc onto it had no length
    (a zero sweep, read as a 180 deg kink): the turn now goes on for the delay, and the
    shorter way to the corner rolls out the other way."""
    poly = np.array([[0.0, 0.0], [0.0, 300.0]])
    right = side_lead(poly, NORTH, R, ROLL_S, -1.0, bank_rad=TURN_BANK, exit_delay_s=DELAY_S)
    assert right.segments[0].length_m == pytest.approx(SPEED * DELAY_S)
    (leads,) = leads_many([poly], [NORTH], R, ROLL_S, _obst(), [TURN_BANK], DELAY_S)
    assert leads and leads[0].turn_rad > 0  # out of the right turn, a left turn onto the leg
    assert all(abs(s.sweep_rad) >= MIN_TURN_RAD for ld in leads for s in ld.segments if isinstance(s, Arc)
               and s.radius_m == pytest.approx(R))


@pytest.mark.parametrize("bank_deg", [0.0, 0.01, -0.5])
def test_a_course_within_half_a_degree_of_the_corner_needs_no_turn(bank_deg):
    """A UAV replanned on its leg (a hundredth of a degree of bank, the corner 0.003 deg
    off) was given arcs of a millimetre and loops round the corner ahead."""
    off = math.radians(0.3)
    poly = np.array([[0.0, 0.0], [500.0 * math.sin(off), 500.0 * math.cos(off)]])
    (leads,) = leads_many([poly], [NORTH], R, ROLL_S, _obst(), [math.radians(bank_deg)], DELAY_S)
    assert len(leads) == 1 and leads[0].segments == () and np.array_equal(leads[0].rest_m, poly)
    assert abs(math.radians(bank_deg)) < MIN_BANK_RAD


def test_a_negligible_turn_after_the_roll_leaves_the_arc_and_the_straight_roll_in_out():
    bank = math.radians(20.0)
    # The corner straight along the course the roll from 20 deg right ends on, far ahead.
    ref = side_lead(np.array([[0.0, 0.0], [-60.0, 60.0]]), NORTH, R, ROLL_S, 1.0, bank_rad=bank,
                    exit_delay_s=DELAY_S)
    held, out, roll_in, _ = ref.segments
    end, start = np.array(roll_in.end_m), np.array(roll_in.start_m)
    corner = end + 400.0 * (end - start) / np.linalg.norm(end - start)
    lead = side_lead(np.array([[0.0, 0.0], corner]), NORTH, R, ROLL_S, 1.0, bank_rad=bank, exit_delay_s=DELAY_S)
    assert lead.segments == (held, out) and lead.turn_rad == 0.0
    assert np.allclose(lead.rest_m[0], out.end_m) and "roll-out" in lead.note()


def test_the_bank_is_taken_a_roll_loop_lag_ahead_within_the_bank_limit():
    sc = load_scenario(SCENARIOS / "m1.yaml")  # zagi
    gains = _doc(sc, "autopilot.yaml")["gains"]
    lag, limit = gains["roll_lag_s"], gains["bank_limit_rad"]
    assert bank_ahead_rad(sc, 0.3, -1.5) == pytest.approx(0.3 - 1.5 * lag)
    assert bank_ahead_rad(sc, 0.8, 1.5) == pytest.approx(limit)
    assert bank_ahead_rad(sc, -0.8, -1.5) == pytest.approx(-limit)
    assert bank_ahead_rad(sc, 0.3, 0.0) == 0.3
    assert bank_ahead_rad(dataclasses.replace(sc, aircraft_dir=None), 0.3, -1.5) == 0.3


def test_delays_and_roll_in_come_from_the_aircraft_folder(tmp_path):
    zagi, mav85 = load_scenario(SCENARIOS / "m1.yaml"), load_scenario(SCENARIOS / "s4.yaml")
    for sc in (zagi, mav85):
        design = _doc(sc, "guidance.yaml")
        gains = _doc(sc, "autopilot.yaml")["gains"]
        assert turn_exit_delay_s(sc) == design["design"]["turn_exit_delay_s"]
        follower = design["design"]["turn_entry_delay_s"] + 0.5 * design["l1"]["preview_window_s"]
        assert roll_time_s(sc) == pytest.approx(max(gains["bank_limit_rad"] / gains["bank_rate_rps"], follower))
    # The zagi's follower needs longer than its rate-limited roll; the mav85's does not.
    assert roll_time_s(zagi) > _doc(zagi, "autopilot.yaml")["gains"]["bank_limit_rad"] / _doc(
        zagi, "autopilot.yaml")["gains"]["bank_rate_rps"]
    assert turn_exit_delay_s(dataclasses.replace(zagi, aircraft_dir=None)) == 0.0
    # A folder without the follower's design says so.
    bare = tmp_path / "bare"
    bare.mkdir()
    (bare / "autopilot.yaml").write_text((zagi.aircraft_dir / "autopilot.yaml").read_text())
    with pytest.raises(FlightError, match="guidance.yaml"):
        turn_exit_delay_s(dataclasses.replace(zagi, aircraft_dir=bare))


def test_a_broken_aircraft_file_is_one_line_naming_it_and_the_command_that_writes_it(tmp_path):
    """Not YAML, or missing: the start's readers say which file, where, and the command."""
    zagi = load_scenario(SCENARIOS / "m1.yaml")
    folder = tmp_path / "zagi"
    folder.mkdir()
    (folder / "autopilot.yaml").write_text("gains: {bank_limit_rad: 1.0,\n  bank_rate_rps: [2\n")
    sc = dataclasses.replace(zagi, aircraft_dir=folder, planner=dataclasses.replace(
        zagi.planner, decoupled=dataclasses.replace(zagi.planner.decoupled, roll_in_s=None)))
    with pytest.raises(FlightError) as err:
        roll_time_s(sc)
    text = str(err.value)
    assert text.startswith(f"{folder / 'autopilot.yaml'}: not valid YAML at line ")
    assert text.endswith("run cosim design zagi") and "\n" not in text
    with pytest.raises(FlightError, match=r"guidance\.yaml: cannot be read .*run cosim design zagi$"):
        turn_exit_delay_s(sc)
