"""Replans from a banked aircraft, flown (issue #16: the state-aware start "for replans alike").

Each case flies an aircraft in JSBSim round a held right turn at the plan's radius, then, as
the co-simulation's replan does (:meth:`cosim.sim.loop.CoSimulation.replan`), plans a new
path with the decoupled planner from the state after the tick's step (position, velocity,
bank and the roll rate over that step) to a target at a bearing from its course, and flies
it with the default follower. Before the fix (planned from the bank alone, at the tick's
state), the flown cross-track off the new path peaked at 3.55 m (zagi reversing out of its
turn towards a target 60 deg left), 7.02 m (zagi at the turn's bank, target dead ahead: a
zero-length arc), 6.08 m (zagi caught rolling in through 18 deg, reversing), 0.60 m (zagi
rolling in, on into the turn) and 4.46 m (mav85 rolling in through 55 deg, reversing); now
0.83, 0.44, 0.77, 0.77 and 0.65 m.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from cosim.flight.course_loop import CourseLoop
from cosim.flight.guidance import PathFollower, make_law
from cosim.flight.vehicle import Vehicle
from cosim.planners import make_plan
from cosim.planners.path import Arc, Line, Path
from cosim.scenario import load_scenario
from cosim.scenario.model import Target, Uav
from cosim.sim.aircraft_files import AircraftFiles
from cosim.sim.capture import path_errors
from cosim.sim.options import FlyOptions
from cosim.sim.track import TrackRecorder

#: The flown cross-track off the new path, at most, metres (issue #16's bound for s1-s5).
MAX_XTRACK_M = 1.0
#: How long the new path is flown, seconds; the target's distance, metres.
AFTER_S = 10.0
TARGET_M = 300.0
#: Guidance rate of the co-simulation, Hz (FlyOptions' default).
GUIDANCE_HZ = FlyOptions().guidance_hz


def _scenario(tmp_path, aircraft: str, radius_m: float):
    text = f"""
name: replan
battlefield: [-1000, -1000, 1000, 1000]
origin: {{lat_deg: 39.65, lon_deg: -79.95, ground_m: 300}}
altitude_m: 120
aircraft: {aircraft}
uavs:
  - {{id: uav1, position: [0, 0], velocity: [0, 10]}}
targets:
  - {{id: t1, position: [0, 500]}}
planner:
  decoupled: {{min_turn_radius_m: {radius_m}}}
"""
    f = tmp_path / f"{aircraft}.yaml"
    f.write_text(text)
    return load_scenario(f)


def _fly_replan(tmp_path, aircraft: str, radius_m: float, replan_s: float, bearing_deg: float
                ) -> tuple[float, float, Path]:
    """Fly north, then round a right turn at ``radius_m``; replan at ``replan_s`` to a
    target ``bearing_deg`` clockwise from the course. Returns the peak cross-track off the
    new path (m), the bank at the replan (rad) and the new path."""
    sc = _scenario(tmp_path, aircraft, radius_m)
    opts = FlyOptions()
    files = AircraftFiles.load(sc.aircraft_dir, opts)
    env, d = files.envelope, files.design
    centre = (radius_m, 20.0)
    turn = Path((Line((0.0, 0.0), (0.0, 20.0)), Arc(centre, radius_m, math.pi, -1.5 * math.pi)))
    vehicle = Vehicle(files.folder, origin=sc.origin, position_m=(0.0, 0.0), altitude_m=sc.altitude_m,
                      course_rad=0.0, airspeed_mps=env.cruise_mps, rate_hz=opts.rate_hz, envelope=env,
                      gains=files.gains)
    loop = CourseLoop(d.course_kp, d.course_ki, env.bank_limit_rad, d.bank_rate_rps)
    follower = PathFollower(turn, law=make_law("l1", loop, radius_m, files.l1), airspeed_mps=env.cruise_mps,
                            turn_radius_m=radius_m, loop=loop)
    n = max(1, round(1.0 / (vehicle.dt_s * GUIDANCE_HZ)))
    track = TrackRecorder()
    new: Path | None = None
    t0 = bank0 = 0.0  # the new path's start time, s, and the bank it is planned from, rad
    try:
        while True:
            st = vehicle.state()
            if new is not None and st.t_s > t0 + AFTER_S:
                break
            cmd = follower.update(st.t_s, st.x_m, st.y_m, st.course_rad, st.groundspeed_mps)
            track.append(st, cmd.course_cmd_rad, cmd.xtrack_m)
            vehicle.step(cmd.course_cmd_rad, cmd.airspeed_cmd_mps, sc.altitude_m, n)
            if new is None and st.t_s >= replan_s:
                # As the loop's replan: after the tick's step, from the state there.
                st, before = vehicle.state(), st
                chi = st.course_rad + math.radians(bearing_deg)
                target = Target("t1", (st.x_m + TARGET_M * math.sin(chi), st.y_m + TARGET_M * math.cos(chi)))
                rate = (st.bank_rad - before.bank_rad) / (st.t_s - before.t_s)
                uav = Uav("uav1", (st.x_m, st.y_m), (st.vx_mps, st.vy_mps), st.bank_rad, rate)
                new = make_plan(dataclasses.replace(sc, uavs=(uav,), targets=(target,)), "decoupled").uavs["uav1"].path
                follower.replace_path(new)  # first followed at the state it was planned from
                t0, bank0 = st.t_s, st.bank_rad
    finally:
        vehicle.close()
    flown = track.freeze()
    after = flown.t_s >= t0
    xt, _ = path_errors(flown.xy_m[after], flown.column("course_rad")[after], new)
    assert not follower.issues, follower.issues
    return float(xt.max()), bank0, new


@pytest.mark.parametrize(("aircraft", "radius_m", "replan_s", "bearing_deg", "bank_deg"), [
    ("zagi", 30.0, 3.0, -60.0, (40.0, 48.0)),   # held turn, reversal (before: 3.55 m)
    ("zagi", 30.0, 1.6, 0.0, (46.0, 50.0)),     # at the turn's bank, dead ahead (7.02 m)
    ("zagi", 30.0, 0.9, -60.0, (10.0, 30.0)),   # rolling in, reversal (6.08 m)
    ("zagi", 30.0, 1.1, 60.0, (30.0, 40.0)),    # rolling in, on into the turn (0.60 m)
    ("mav85", 6.5, 1.5, -60.0, (45.0, 65.0)),   # rolling in, reversal (4.46 m)
])
def test_a_replan_from_a_banked_aircraft_is_flown_within_a_metre(tmp_path, aircraft, radius_m, replan_s,
                                                                 bearing_deg, bank_deg):
    peak, bank0, new = _fly_replan(tmp_path, aircraft, radius_m, replan_s, bearing_deg)
    lo, hi = bank_deg
    assert lo <= math.degrees(bank0) <= hi  # the case is the one described
    assert peak <= MAX_XTRACK_M, f"{aircraft}: {peak:.2f} m off the new path"
    # The new path starts at the aircraft, on its course (the roll's first piece goes on with
    # the turn it is in: a right turn).
    first = new.segments[0]
    assert isinstance(first, Arc) and first.sweep_rad < 0
    assert np.all(np.isfinite([s.length_m for s in new.segments]))
