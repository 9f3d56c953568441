"""Flight-loop benchmark: Vehicle.step under guidance-like commands against bare JSBSim.

The full loop is what the sim loop does per UAV: every command period (40 Hz) it reads
:meth:`Vehicle.state` and calls :meth:`Vehicle.step` with a new course, airspeed and altitude
for the JSBSim steps of that period. The reference is a bare ``FGFDMExec.run()`` loop of the
same model (the same aircraft file, so the same autopilot system running inside JSBSim), in
the same process, interleaved so that machine load affects both alike. Their ratio is the cost
of cosim's Python layer.
"""

from __future__ import annotations

import math
import statistics
import time
from typing import Any

from cosim.flight.jsbsim_adapter import JSBSimAdapter
from cosim.flight.vehicle import Vehicle
from cosim.scenario.aircraft_path import find_aircraft
from cosim.scenario.model import Origin

AIRCRAFT = "mav85"
#: Guidance command rate of the full loop, Hz.
COMMAND_HZ = 40.0
MIN_RATIO = 0.5


def _vehicle() -> Vehicle:
    folder = find_aircraft(AIRCRAFT)
    if folder is None:
        raise FileNotFoundError(f"aircraft {AIRCRAFT} not found")
    return Vehicle(folder, origin=Origin(39.65, -79.95, 300.0), position_m=(0.0, 0.0),
                   altitude_m=50.0, course_rad=0.0, airspeed_mps=13.41)


def _full_loop(sim_s: float) -> tuple[float, int]:
    """Wall seconds and JSBSim steps of ``sim_s`` simulated seconds of the full loop."""
    veh = _vehicle()
    try:
        n = max(1, round(1.0 / (COMMAND_HZ * veh.dt_s)))
        periods = int(sim_s * COMMAND_HZ)
        t0 = time.perf_counter()
        for i in range(periods):
            s = veh.state()
            # A slowly turning course command, as guidance along a curved path gives.
            veh.step((s.course_rad + 0.3 * math.sin(0.05 * i)) % (2 * math.pi), 13.41, 50.0, n)
        return time.perf_counter() - t0, periods * n
    finally:
        veh.close()


def _bare_loop(steps: int) -> float:
    """Wall seconds of ``steps`` bare ``FGFDMExec.run()`` calls of the same model, flying."""
    veh = _vehicle()
    try:
        run = veh.adapter.fdm.run
        t0 = time.perf_counter()
        for _ in range(steps):
            run()
        return time.perf_counter() - t0
    finally:
        veh.close()


def _bare_airframe(steps: int) -> float:
    """Bare steps of the model with its autopilot system switched off (for reference)."""
    folder = find_aircraft(AIRCRAFT)
    fdm = JSBSimAdapter(folder, 1.0 / 120.0)
    fdm.initialise(lat_deg=0.0, lon_deg=0.0, h_sl_m=1000.0, heading_rad=0.0,
                   airspeed_mps=13.41, alpha_rad=0.03)
    run = fdm.fdm.run
    t0 = time.perf_counter()
    for _ in range(steps):
        run()
    dt = time.perf_counter() - t0
    fdm.close()
    return dt


def run(quick: bool = False) -> dict[str, Any]:
    """Steps per second of the full flight loop and of bare JSBSim, and their ratio.

    Returns
    -------
    dict
        ``{"name", "rows": [{"case", "steps_per_s", ...}], "targets": [...]}``.
    """
    sim_s = 10.0 if quick else 60.0
    repeats = 1 if quick else 3
    full, bare = [], []
    steps = 0
    for _ in range(repeats):
        wall, steps = _full_loop(sim_s)
        full.append(steps / wall)
        bare.append(steps / _bare_loop(steps))
    airframe = steps / _bare_airframe(steps)
    full_sps = statistics.median(full)
    bare_sps = statistics.median(bare)
    ratio = full_sps / bare_sps
    rate_hz = 120.0
    rows = [
        {"case": f"Vehicle.step + state() at {COMMAND_HZ:g} Hz commands", "steps_per_s":
         round(full_sps), "x_real_time": round(full_sps / rate_hz, 1), "repeats": repeats},
        {"case": "bare FGFDMExec.run(), same model (autopilot system on)", "steps_per_s":
         round(bare_sps), "x_real_time": round(bare_sps / rate_hz, 1), "repeats": repeats},
        {"case": "bare FGFDMExec.run(), autopilot system off", "steps_per_s": round(airframe),
         "x_real_time": round(airframe / rate_hz, 1), "repeats": 1},
    ]
    return {"name": "flight loop", "rows": rows,
            "targets": [{"what": "loop/bare steps per second", "value": ratio,
                         "limit": MIN_RATIO, "ok": ratio >= MIN_RATIO}]}
