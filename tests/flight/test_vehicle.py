"""Vehicle: flights in JSBSim under the autopilot, the interface, and divergence."""

from __future__ import annotations

import dataclasses
import math

import pytest
from flight_helpers import ALT_M, ORIGIN, fly, settle_2pct_s, step_metrics, vehicle, wrap_pi

from cosim.errors import FlightError
from cosim.flight.autopilot import load_gains
from cosim.flight.envelope import load_envelope
from cosim.flight.vehicle import AircraftState, FlightDiverged, Vehicle
from cosim.geo import geodetic_to_local
from cosim.scenario.wind import Wind

#: Heading-step requirement per aircraft: (time to stay within 5 deg, s). mav85: 2 s (the
#: brief). zagi: its fastest 90 deg turn at its 50 deg bank limit takes 2.4 s of turning
#: (mav85's takes 0.6 s at 74 deg), so the same requirement scaled by that ratio is ~8 s;
#: 6 s is asked.
HEADING_STEP_S = {"mav85": 2.0, "zagi": 6.0}


def _finite(s: AircraftState) -> bool:
    return all(math.isfinite(v) for v in s)


@pytest.mark.slow
def test_level_flight_holds_altitude_60_s(aircraft_dir):
    env = load_envelope(aircraft_dir)
    veh = vehicle(aircraft_dir, course_rad=1.0)
    states = fly(veh, 60.0, 1.0, env.cruise_mps, n=4)
    assert all(_finite(s) for s in states)
    assert max(abs(s.altitude_m - ALT_M) for s in states) < 0.5
    assert max(abs(s.airspeed_mps - env.cruise_mps) for s in states) < 0.2
    assert max(abs(wrap_pi(s.course_rad - 1.0)) for s in states) < math.radians(1.0)
    # 60 s at cruise along course 1 rad.
    last = states[-1]
    assert last.t_s == pytest.approx(60.0, abs=veh.dt_s)
    assert math.hypot(last.x_m - 10.0, last.y_m + 5.0) == pytest.approx(60 * env.cruise_mps,
                                                                        rel=0.01)


@pytest.mark.slow
def test_mav85_turn_at_bank_limit_is_within_6p5_m(mav85_dir):
    import numpy as np

    from cosim.flight.measure import fit_circle

    env = load_envelope(mav85_dir)
    assert env.cruise_mps == pytest.approx(13.41)
    veh = vehicle(mav85_dir)
    xs, ys, alt = [], [], []
    for _ in range(int(14.0 / (6 * veh.dt_s))):
        s = veh.state()
        veh.step(s.course_rad + math.pi / 2, 13.41, ALT_M, 6)
        s = veh.state()
        assert _finite(s)
        alt.append(abs(s.altitude_m - ALT_M))
        if s.t_s > 6.0:
            xs.append(s.x_m)
            ys.append(s.y_m)
            assert abs(s.bank_rad) <= env.bank_limit_rad + math.radians(1.0)
    _, _, r = fit_circle(np.array(xs), np.array(ys))
    assert r <= 6.5 * 1.05
    assert max(alt) <= 2.0
    # The envelope's published minimum radius is what was flown.
    assert r == pytest.approx(env.min_turn_radius_m, rel=0.02)


@pytest.mark.slow
def test_heading_step_90_deg(aircraft_dir):
    env = load_envelope(aircraft_dir)
    veh = vehicle(aircraft_dir, course_rad=0.0)
    target = math.pi / 2
    states = fly(veh, 10.0, target, env.cruise_mps)
    t_in, over = step_metrics(states, target, target, math.radians(5.0))
    assert t_in < HEADING_STEP_S[aircraft_dir.name]
    assert over < 0.10
    assert max(abs(s.altitude_m - ALT_M) for s in states) < 1.0
    assert all(_finite(s) for s in states)


@pytest.mark.slow
def test_heading_step_left_mav85(mav85_dir):
    veh = vehicle(mav85_dir, course_rad=math.radians(10.0))
    target = math.radians(280.0)  # 90 deg to the left, through north
    states = fly(veh, 4.0, target, 13.41)
    t_in, over = step_metrics(states, target, -math.pi / 2, math.radians(5.0))
    assert t_in < 2.0 and over < 0.10
    assert min(s.bank_rad for s in states) < -math.radians(60.0)


@pytest.mark.slow
def test_speed_step_2_mps(aircraft_dir):
    env = load_envelope(aircraft_dir)
    for dv in (2.0, -2.0):
        veh = vehicle(aircraft_dir)
        v1 = env.cruise_mps + dv
        states = fly(veh, 6.0, 0.0, v1)
        late = [s for s in states if s.t_s >= 3.0]
        assert all(abs(s.airspeed_mps - v1) < 0.1 * abs(dv) for s in late), dv
        assert max(abs(s.altitude_m - ALT_M) for s in states) < 1.0, dv


def test_start_state_matches_the_request(mav85_dir):
    veh = vehicle(mav85_dir, course_rad=math.radians(300.0))
    s = veh.state()
    assert s.t_s == 0.0
    assert (s.x_m, s.y_m) == pytest.approx((10.0, -5.0), abs=1e-3)
    assert s.altitude_m == pytest.approx(ALT_M, abs=1e-6)
    assert s.course_rad == pytest.approx(math.radians(300.0), abs=1e-3)
    assert 0.0 <= s.heading_rad < 2 * math.pi
    assert s.airspeed_mps == pytest.approx(13.41, abs=1e-3)
    assert s.groundspeed_mps == pytest.approx(math.hypot(s.vx_mps, s.vy_mps))
    assert veh.dt_s == pytest.approx(1 / 120)
    x, y, _ = geodetic_to_local(ORIGIN.lat_deg, ORIGIN.lon_deg, ORIGIN.ground_m, s.lat_deg,
                                s.lon_deg, ORIGIN.ground_m + s.altitude_m)
    assert (x, y) == pytest.approx((s.x_m, s.y_m), abs=1e-6)


def test_rate_and_steps(mav85_dir):
    veh = vehicle(mav85_dir, rate_hz=240.0)
    assert veh.dt_s == pytest.approx(1 / 240)
    veh.step(0.0, 13.41, ALT_M, n=24)
    assert veh.state().t_s == pytest.approx(0.1, abs=1e-9)
    veh.close()
    with pytest.raises(FlightError):
        veh.step(0.0, 13.41, ALT_M)


def test_unknown_keyword_is_rejected(mav85_dir):
    with pytest.raises(TypeError):
        Vehicle(mav85_dir, origin=ORIGIN, position_m=(0, 0), altitude_m=50.0,
                course_rad=0.0, airspeed_mps=13.41, bogus=1)
    with pytest.raises(TypeError):  # keywords only after the folder
        Vehicle(mav85_dir, ORIGIN, (0, 0), 50.0, 0.0, 13.41)


def test_crosswind_start_and_course_hold(mav85_dir):
    wind = Wind(east_mps=3.0, north_mps=0.0)
    veh = vehicle(mav85_dir, course_rad=0.0, wind=wind)
    s0 = veh.state()
    states = [s0] + fly(veh, 10.0, 0.0, 13.41, n=4)
    # The aircraft crabs into the wind from the start: course north, heading west of north.
    for s in states:
        assert abs(wrap_pi(s.course_rad)) < math.radians(2.0)
        assert abs(s.altitude_m - ALT_M) < 0.5
    assert wrap_pi(states[-1].heading_rad) == pytest.approx(-math.asin(3.0 / 13.41), abs=0.02)
    assert states[-1].airspeed_mps == pytest.approx(13.41, abs=0.05)
    assert states[-1].groundspeed_mps == pytest.approx(math.sqrt(13.41 ** 2 - 9.0), abs=0.05)


@pytest.mark.slow
def test_turbulence_is_flyable_repeatable_and_scaled(mav85_dir):
    import statistics

    def run(level: str, seed: int = 7) -> list[AircraftState]:
        veh = vehicle(mav85_dir, wind=Wind(east_mps=2.0, turbulence=level, seed=seed))
        out = fly(veh, 20.0, 0.0, 13.41, n=6)
        veh.close()
        return out

    a, b = run("light"), run("light")
    assert a == b
    assert run("light", seed=8) != a
    assert max(abs(s.altitude_m - ALT_M) for s in a) < 5.0
    calm = fly(vehicle(mav85_dir, wind=Wind(east_mps=2.0)), 20.0, 0.0, 13.41, n=6)
    spread = [statistics.pstdev(s.airspeed_mps for s in r[60:])
              for r in (calm, a, run("moderate"))]
    assert spread[0] < 0.01 < spread[1] < spread[2]


def test_divergence_is_raised_not_returned(mav85_dir):
    # A bank loop of the wrong sign rolls the aircraft over: step() must raise, never NaN.
    g = load_gains(mav85_dir)
    bad = dataclasses.replace(g, roll_kp=-g.roll_kp, roll_kd=-g.roll_kd)
    veh = vehicle(mav85_dir, gains=bad)
    with pytest.raises(FlightDiverged) as exc:
        fly(veh, 10.0, 1.5, 13.41)
    assert isinstance(exc.value, FlightError)
    assert exc.value.reason
    assert _finite(veh.state())


def test_commanded_climb_is_not_divergence(mav85_dir):
    veh = vehicle(mav85_dir)
    states = fly(veh, 20.0, 0.0, 13.41, altitude_m=ALT_M + 45.0, n=6)
    assert states[-1].altitude_m == pytest.approx(ALT_M + 45.0, abs=1.0)


def test_airspeed_command_clipped_to_envelope(mav85_dir):
    env = load_envelope(mav85_dir)
    veh = vehicle(mav85_dir)
    # Far below the slowest steady speed. The throttle sits at idle for the first ~8 s and
    # the speed undershoots to ~6.3 m/s on the back side of the drag curve; judged after that
    # plus the airspeed loop's 2 % settling time of the design.
    states = fly(veh, 15.0 + settle_2pct_s(mav85_dir, "airspeed"), 0.0, 2.0, n=6)
    assert states[-1].airspeed_mps == pytest.approx(env.min_speed_mps, abs=0.3)


def test_nan_in_the_model_is_divergence(mav85_dir):
    g = load_gains(mav85_dir)
    veh = vehicle(mav85_dir, gains=dataclasses.replace(g, pitch_kp=float("nan")))
    with pytest.raises(FlightDiverged, match="NaN"):
        fly(veh, 2.0, 0.0, 13.41)


def test_library_code_prints_nothing(mav85_dir, capfd):
    veh = vehicle(mav85_dir)
    veh.step(0.0, 13.41, ALT_M, 120)
    veh.state()
    veh.close()
    out, err = capfd.readouterr()
    assert out == "" and err == ""
