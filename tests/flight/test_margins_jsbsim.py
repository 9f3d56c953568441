"""The design's gain margins hold in JSBSim, and the margin targets hold on the design.

Each loop's gains are scaled (which scales the loop broken at its controller output, where
the design reads the margin) to 1.5 dB below and 1.5 dB above the predicted gain margin;
the aircraft, released with a small command step, must settle below and oscillate with a
growing amplitude above. A growing oscillation is judged on the loop's controller output less its moving average
over one period (which removes the slow command response): an oscillation that
does not decay over the last third of the flight (30 periods of the predicted oscillation)
is unstable, since a growing one soon saturates a servo into a limit cycle.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import yaml
from flight_helpers import AIRCRAFT, AIRCRAFT_DIR, ALT_M, vehicle, wrap_pi

from cosim.flight.autopilot import load_gains
from cosim.flight.vehicle import FlightDiverged

#: Loop -> (gains scaled together, the JSBSim property of its controller output).
LOOPS = {"roll": (("roll_kp", "roll_kd"), "fcs/aileron-cmd-norm"),
         "yaw damper": (("yaw_kd",), "fcs/rudder-cmd-norm"),
         "sideslip": (("beta_kp", "beta_ki"), "ap/rudder-rad"),
         "course": (("course_kp", "course_ki"), "ap/roll-cmd-rad"),
         "pitch": (("pitch_kp", "pitch_kd"), "fcs/elevator-cmd-norm"),
         "altitude": (("alt_kp", "alt_ki"), "ap/theta-pi-rad"),
         "airspeed": (("speed_kp", "speed_ki"), "fcs/throttle-cmd-norm")}
TOL_DB = 1.5


def _design(name: str) -> dict:
    return yaml.safe_load((AIRCRAFT_DIR / name / "autopilot.yaml").read_text())["design"]


def grows(name: str, loop: str, factor: float, periods: float = 30.0) -> bool:
    """Whether the loop, its gains times ``factor``, oscillates with a growing amplitude."""
    report = _design(name)["loops"][loop]
    w180 = float(report["phase_crossover_rps"])
    keys, prop = LOOPS[loop]
    g = load_gains(AIRCRAFT_DIR / name)
    g = dataclasses.replace(g, **{k: getattr(g, k) * factor for k in keys})
    veh = vehicle(AIRCRAFT_DIR / name, gains=g)
    node = veh.adapter.raw_node(prop)
    v0 = veh.gains.trim_airspeed_mps
    seconds = max(3.0, periods * 2 * math.pi / w180)
    n = int(seconds / veh.dt_s)
    y = np.empty(n)
    try:
        for k in range(n):
            # A small step in every command: course 1 deg, airspeed 0.2 m/s, altitude 0.3 m.
            veh.step(wrap_pi(math.radians(1.0)), v0 + 0.2, ALT_M + 0.3)
            y[k] = node.get()
    except FlightDiverged:
        return True
    finally:
        veh.close()
    # Less a moving average over one period of the predicted oscillation: what is left is
    # the oscillation, without the slow response to the command step.
    m = max(2, int(round(2 * math.pi / w180 / veh.dt_s)))
    d = np.abs(y[m - 1:] - np.convolve(y, np.ones(m) / m, mode="valid"))
    third = len(d) // 3
    mid, last = float(np.max(d[third:2 * third])), float(np.max(d[2 * third:]))
    # Unstable loops grow until a servo or a limit saturates them into a limit cycle, so
    # "does not decay" is the test; stable ones 1.5 dB inside the margin decay severalfold
    # over ten periods.
    return last > 0.7 * mid and last > 1e-4   # 1e-4 of full travel: above the slow trend


CASES = [(a, loop) for a in AIRCRAFT for loop in LOOPS if loop in _design(a)["loops"]]


@pytest.mark.slow
@pytest.mark.parametrize(("name", "loop"), CASES)
def test_gain_margin_holds_in_jsbsim(name, loop):
    gm_db = float(_design(name)["loops"][loop]["gm_db"])
    below = 10 ** ((gm_db - TOL_DB) / 20)
    above = 10 ** ((gm_db + TOL_DB) / 20)
    assert not grows(name, loop, below), f"{name} {loop}: unstable at GM - {TOL_DB} dB"
    assert grows(name, loop, above), f"{name} {loop}: still stable at GM + {TOL_DB} dB"


@pytest.mark.parametrize("name", AIRCRAFT)
def test_margin_targets(name):
    for loop, r in _design(name)["loops"].items():
        assert r["stable"], (name, loop)
        assert float(r["gm_db"]) >= 6.0, (name, loop, r["gm_db"])
        assert float(r["pm_deg"]) >= 45.0, (name, loop, r["pm_deg"])
        assert float(r["delay_margin_frames"]) >= 2.0, (name, loop, r["delay_margin_frames"])


@pytest.mark.parametrize("name", AIRCRAFT)
def test_heading_step_alpha_stays_below_stall_protection(name):
    # A 90 deg heading step at cruise: the dynamic angle of attack of the roll-in and
    # roll-out must stay below the threshold where the stall protection starts to act.
    veh = vehicle(AIRCRAFT_DIR / name, course_rad=0.0)
    alpha = veh.adapter.node("alpha_rad")
    g = veh.gains
    peak = 0.0
    try:
        for _ in range(int(6.0 / veh.dt_s)):
            veh.step(math.pi / 2, g.trim_airspeed_mps, ALT_M)
            peak = max(peak, alpha.get())
        course = veh.state().course_rad
    finally:
        veh.close()
    assert abs(wrap_pi(course - math.pi / 2)) < math.radians(5.0)
    assert peak > g.alpha_trim_rad + math.radians(2.0)      # it did pull into the turn
    assert peak < g.alpha_limit_rad, (math.degrees(peak), math.degrees(g.alpha_limit_rad))
