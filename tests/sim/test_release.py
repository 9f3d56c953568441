"""The release check: can a UAV stay out of the zones from the state it is released in?"""

from __future__ import annotations

import math

import numpy as np
import pytest

from cosim.flight.autopilot import load_gains
from cosim.flight.envelope import load_envelope
from cosim.flight.vehicle import Vehicle
from cosim.scenario import load_scenario
from cosim.scenario.model import CircleZone, PolygonZone
from cosim.sim.release import G_MPS2, best_escape, manoeuvre_track, release_horizon_s

V = 13.41
BANK = math.radians(74.0)
RATE = math.radians(200.0)
LIMITS = dict(speed_mps=V, bank_limit_rad=BANK, bank_rate_rps=RATE)
R_MIN = V ** 2 / (G_MPS2 * math.tan(BANK))  # 5.04 m


def test_a_zone_behind_the_aircraft_is_no_threat():
    e = best_escape((0.0, 0.0), 0.0, [CircleZone("z", (0.0, -10.0), 3.0)], **LIMITS)
    assert not e.unavoidable
    assert e.manoeuvre == "straight" and e.depth_m == 0.0 and e.zone_id is None


def test_a_zone_far_ahead_is_avoided_by_either_turn():
    # Straight on enters 60 m ahead (beyond the horizon at 13.41 m/s, so also clear): turns are
    # clear anyway. Nearer, straight on enters and a turn does not.
    e = best_escape((0.0, 0.0), 0.0, [CircleZone("z", (0.0, 14.0), 3.0)], **LIMITS)
    assert e.depths_m["straight"] > 2.9
    assert e.depths_m["left"] == 0.0 and e.depths_m["right"] == 0.0
    assert not e.unavoidable and e.manoeuvre == "left"  # ties go to the first turn


def test_a_zone_dead_ahead_is_symmetric_and_the_offset_side_decides():
    ahead = best_escape((0.0, 0.0), 0.0, [CircleZone("z", (0.0, 5.5), 3.0)], **LIMITS)
    assert ahead.unavoidable
    assert ahead.depths_m["left"] == pytest.approx(ahead.depths_m["right"], abs=1e-9)
    # Centre a little right of the course (east of north): turning left is the escape.
    right = best_escape((0.0, 0.0), 0.0, [CircleZone("z", (1.0, 5.5), 3.0)], **LIMITS)
    assert right.manoeuvre == "left"
    assert right.depths_m["left"] < right.depths_m["right"]


def test_an_instant_roll_turns_on_the_minimum_radius_circle():
    # With a near-instant roll the left turn is the circle of radius V^2 / (g tan phi) through
    # the release point; its closest approach to a zone centre is |C - c| - R in closed form.
    c = np.array([-1.0, 5.0])
    e = best_escape((0.0, 0.0), 0.0, [CircleZone("z", tuple(c), 3.0)], speed_mps=V,
                    bank_limit_rad=BANK, bank_rate_rps=1e6, dt_s=0.001)
    centre = np.array([-R_MIN, 0.0])  # left of a northbound course
    expected = 3.0 - (np.linalg.norm(c - centre) - R_MIN)
    assert expected > 0
    # Within 1 cm: the first step rolls in, so the circle starts half a step (7 mm) late.
    assert e.depths_m["left"] == pytest.approx(expected, abs=0.01)
    track = manoeuvre_track((0.0, 0.0), 0.0, -1, speed_mps=V, bank_limit_rad=BANK,
                            bank_rate_rps=1e6, dt_s=0.001)
    assert np.abs(np.linalg.norm(track - centre, axis=1) - R_MIN).max() < 0.01
    # Half a turn: the course has reversed at the end of the horizon.
    assert track[-1][1] == pytest.approx(0.0, abs=0.05)
    assert track[-1][0] == pytest.approx(-2 * R_MIN, abs=0.05)


def test_a_faster_roll_never_goes_deeper():
    zone = [CircleZone("z", (1.0, 5.5), 3.0)]
    depths = [best_escape((0.0, 0.0), 0.0, zone, speed_mps=V, bank_limit_rad=BANK,
                          bank_rate_rps=math.radians(r)).depth_m for r in (100, 200, 300, 400, 600)]
    assert all(a >= b for a, b in zip(depths[:-1], depths[1:], strict=True))
    assert depths[0] > depths[-1]


def test_polygon_zones_are_checked_with_their_true_boundary():
    square = PolygonZone("sq", ((-2.0, 4.0), (2.0, 4.0), (2.0, 8.0), (-2.0, 8.0)))
    e = best_escape((0.0, 0.0), 0.0, [square], **LIMITS)
    # Through its middle; samples every V * DT_S = 6.7 cm straddle the peak of the depth.
    assert e.depths_m["straight"] == pytest.approx(2.0, abs=0.04)
    assert e.zone_id in (None, "sq")


def test_bad_arguments_are_rejected():
    with pytest.raises(ValueError, match="turn"):
        manoeuvre_track((0.0, 0.0), 0.0, 2, **LIMITS)
    with pytest.raises(ValueError):
        manoeuvre_track((0.0, 0.0), 0.0, 1, speed_mps=V, bank_limit_rad=math.radians(95), bank_rate_rps=RATE)
    with pytest.raises(TypeError):
        best_escape((0.0, 0.0), 0.0, [], **LIMITS, bank_rate_dps=200.0)


def test_horizon_is_roll_in_plus_half_a_turn():
    assert release_horizon_s(**LIMITS) == pytest.approx(BANK / RATE + math.pi * R_MIN / V)


def test_the_ideal_escape_is_a_lower_bound_of_what_the_mav85_flies(scenarios_dir):
    """s1's uav2, flown in JSBSim by the autopilot at its hardest left (course commands far
    left, then the first leg's course), goes at least as deep as the ideal escape says."""
    sc = load_scenario(scenarios_dir / "s1.yaml")
    u = next(x for x in sc.uavs if x.id == "uav2")
    zone = sc.nfz[0]
    gains, env = load_gains(sc.aircraft_dir), load_envelope(sc.aircraft_dir)
    ideal = best_escape(u.position_m, u.course_rad, [zone], speed_mps=env.cruise_mps,
                        bank_limit_rad=env.bank_limit_rad, bank_rate_rps=gains.bank_rate_rps)
    assert ideal.unavoidable and ideal.manoeuvre == "left"
    v = Vehicle(sc.aircraft_dir, origin=sc.origin, position_m=u.position_m, altitude_m=sc.altitude_m,
                course_rad=u.course_rad, airspeed_mps=env.cruise_mps, gains=gains, envelope=env)
    try:
        depth = 0.0
        for _ in range(int(1.0 / v.dt_s)):
            st = v.state()
            depth = max(depth, -zone.signed_distance_m((st.x_m, st.y_m)))
            v.step(st.course_rad - math.radians(120.0), env.cruise_mps, sc.altitude_m)
    finally:
        v.close()
    assert depth >= ideal.depth_m


def test_an_aircraft_already_banked_away_escapes_sooner():
    zone = [CircleZone("z", (1.0, 5.5), 3.0)]
    level = best_escape((0.0, 0.0), 0.0, zone, **LIMITS)
    banked_left = best_escape((0.0, 0.0), 0.0, zone, **LIMITS, bank0_rad=-math.radians(60))
    banked_right = best_escape((0.0, 0.0), 0.0, zone, **LIMITS, bank0_rad=math.radians(60))
    assert banked_left.depths_m["left"] < level.depths_m["left"] < banked_right.depths_m["left"]
    # Rolling from 60 deg right to 74 deg left takes 0.67 s; the horizon grows by the roll.
    t = manoeuvre_track((0.0, 0.0), 0.0, -1, **LIMITS, bank0_rad=math.radians(60), dt_s=0.01)
    assert len(t) == pytest.approx((release_horizon_s(**LIMITS) + math.radians(60) / RATE) / 0.01, abs=2)
    with pytest.raises(ValueError, match="bank0_rad"):
        manoeuvre_track((0.0, 0.0), 0.0, -1, **LIMITS, bank0_rad=math.radians(80))
