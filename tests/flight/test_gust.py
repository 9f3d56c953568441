"""Discrete "1 - cos" gusts: their shape, JSBSim's cosine gust flying it, and the aircraft's
answer (a crosswind gust pushes it off its course; the autopilot brings it back)."""

from __future__ import annotations

import dataclasses
import math

import pytest
from flight_helpers import ALT_M, settle_2pct_s, vehicle

from cosim.scenario.wind import Gust, Wind


def test_the_gust_profile_is_one_minus_cosine():
    g = Gust(2.0, east_mps=4.0, north_mps=-2.0, rise_s=1.0, hold_s=0.5, fall_s=2.0)
    assert g.velocity_mps(1.9) == (0.0, 0.0, 0.0)
    assert g.velocity_mps(2.5) == pytest.approx((2.0, -1.0, 0.0))     # half-way up
    assert g.velocity_mps(3.2) == pytest.approx((4.0, -2.0, 0.0))     # holding
    assert g.velocity_mps(4.5) == pytest.approx((2.0, -1.0, 0.0))     # half-way down
    assert g.velocity_mps(5.6) == (0.0, 0.0, 0.0)
    assert g.end_s == 5.5 and g.speed_mps == pytest.approx(math.sqrt(20.0))
    w = Wind(east_mps=1.0, gusts=(g,))
    assert w.velocity_mps(3.0) == pytest.approx((5.0, -2.0, 0.0))


@pytest.mark.parametrize("kw,words", [
    ({"start_s": -1.0}, "start_s"), ({"start_s": 0.0, "rise_s": 0.0}, "rise_s"),
    ({"start_s": 0.0, "hold_s": -1.0}, "hold_s"), ({"start_s": 0.0, "east_mps": math.nan}, "finite"),
])
def test_bad_gusts_are_rejected(kw, words):
    with pytest.raises(ValueError, match=words):
        Gust(**kw)


def test_gusts_come_one_after_another():
    Wind(gusts=(Gust(0.0), Gust(3.0)))  # the first ends at 3 s
    with pytest.raises(ValueError, match=r"gusts\[1\]: starts at 2 s, before gust 0 ends at 3 s"):
        Wind(gusts=(Gust(0.0), Gust(2.0)))
    with pytest.raises(TypeError):
        Gust(0.0, gust_mps=3.0)


def test_jsbsim_flies_the_profile_from_the_step_it_starts(mav85_dir):
    """The air the airframe flies in (JSBSim's total wind) is the steady wind plus the gust's
    profile, to 1e-9 m/s, one step behind (JSBSim's winds are those of the step's start); the
    gust starts at the step nearest its start time (0.53 s -> 64 steps of 1/120 s) although
    the commands change only every 12 steps."""
    g = Gust(0.53, east_mps=3.0, north_mps=-1.0, down_mps=0.5, rise_s=0.4, hold_s=0.3, fall_s=0.5)
    w = Wind(east_mps=1.0, north_mps=0.5, gusts=(g,))
    v = vehicle(mav85_dir, wind=w)
    on_grid = dataclasses.replace(w, gusts=(dataclasses.replace(g, start_s=64 * v.dt_s),))
    try:
        f, worst, n = v._fdm, 0.0, 0
        while f.get("t_s") - v._t0 < g.end_s + 0.3:
            v.step(0.0, 13.41, ALT_M, n=12)
            t = f.get("t_s") - v._t0
            now = (f.get("total_wind_east_mps"), f.get("total_wind_north_mps"), f.get("total_wind_down_mps"))
            want = on_grid.velocity_mps(t - v.dt_s)
            worst = max(worst, max(abs(a - b) for a, b in zip(now, want, strict=True)))
            n += 1
        assert n > 10 and worst < 1e-9
    finally:
        v.close()


def test_a_crosswind_gust_pushes_the_aircraft_off_and_it_comes_back(mav85_dir):
    """Flying north, a 4 m/s gust blowing east for 1.5 s: the autopilot holds the *ground*
    course, so the aircraft turns into the gust, drifts east only while the loop catches up,
    and is back on its course, speed and altitude after it: judged once the course loop's
    2 % settling time of the design has passed since the gust ended (its PI integral's tail
    decays at the loop's zero, 13.6 s to 2 % for the servo-retuned mav85)."""
    gust = Gust(1.0, east_mps=4.0, rise_s=0.5, hold_s=0.5, fall_s=0.5)
    calm, gusty = vehicle(mav85_dir), vehicle(mav85_dir, wind=Wind(gusts=(gust,)))
    horizon_s = gust.end_s + settle_2pct_s(mav85_dir, "course")
    try:
        drift, course, end = [], [], None
        for _ in range(int(horizon_s / calm.dt_s) // 12):
            calm.step(0.0, 13.41, ALT_M, n=12)
            gusty.step(0.0, 13.41, ALT_M, n=12)
            a, b = calm.state(), gusty.state()
            drift.append(b.x_m - a.x_m)
            course.append(abs(math.degrees(math.remainder(b.course_rad, 2 * math.pi))))
            end = b
        assert max(drift[:10]) == 0.0                   # nothing before the gust (t < 1 s)
        assert 0.05 < max(drift) < 1.0 and max(course) > 0.5
        assert abs(drift[-1] - drift[-10]) < 0.01       # no longer drifting at the end
        assert course[-1] < 0.1
        assert abs(end.airspeed_mps - 13.41) < 0.05 and abs(end.altitude_m - ALT_M) < 0.5
    finally:
        calm.close()
        gusty.close()
