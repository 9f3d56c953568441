"""Flight-loop benchmark: the whole co-simulation loop against bare JSBSim, 6 and 20 UAVs.

The whole loop is what ``cosim fly --no-record`` does per guidance tick (40 Hz): every
flying UAV's state read, its guidance, track sample, zone and path checks, its JSBSim steps,
then the mission's snapshot and events. It is timed over the ticks of a fleet flight
(:func:`cosim.bench.workloads.fleet_scenario_doc`; planning and set-up excluded, they are
rows of :mod:`cosim.bench.cosim_loop`). The reference is a bare ``FGFDMExec.run()`` loop of
as many aircraft of the same model (the same aircraft file, so the same autopilot system
running inside JSBSim), stepping as many times each, in the same process, the two
interleaved. Both are timed in CPU seconds of this process (``time.process_time``): on a
machine shared with other work the wall clock measures the scheduler as much as the loop (on
an idle machine the two agree; the wall-clock ratio is a column beside it). Their ratio is
the cost of cosim's Python layer: 1.0 would be a loop that costs nothing beside JSBSim.

Beside it, for information: ``Vehicle.step`` + ``state()`` of one aircraft alone (the
adapter's share of the loop) and the model with its autopilot system switched off.
"""

from __future__ import annotations

import gc
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from cosim.bench.workloads import write_fleet_scenario
from cosim.flight.jsbsim_adapter import JSBSimAdapter
from cosim.flight.vehicle import Vehicle
from cosim.record.null import NullRecorder
from cosim.scenario import load_scenario
from cosim.scenario.aircraft_path import find_aircraft
from cosim.scenario.model import Origin, Scenario
from cosim.sim.loop import CoSimulation
from cosim.sim.options import FlyOptions

AIRCRAFT = "mav85"
#: Guidance command rate of the loop, Hz (the default of :class:`FlyOptions`).
COMMAND_HZ = FlyOptions().guidance_hz
#: Smallest whole-loop / bare-JSBSim ratio (issue 15 point 7; the physical limit is 1.0).
MIN_RATIO = 0.6
#: Fleet sizes of the whole-loop target.
FLEETS = (6, 20)


def _whole_loop(sc: Scenario) -> tuple[float, float, int, int]:
    """(CPU s, wall s of the ticks, JSBSim steps per aircraft, steps per tick) of one flight."""
    sim = CoSimulation(sc, "decoupled", options=FlyOptions(), recorder=NullRecorder())
    sim.run()
    steps = [round(a.state.t_s / a.vehicle.dt_s) for a in sim.agents.values()]
    per_tick = max(1, round(1.0 / (COMMAND_HZ * next(iter(sim.agents.values())).vehicle.dt_s)))
    for a in sim.agents.values():
        a.vehicle.close()
    return sim.loop_cpu_s, sim.loop_wall_s, round(statistics.mean(steps)), per_tick


def _bare_fleet(sc: Scenario, steps_each: int, per_tick: int) -> tuple[float, float]:
    """CPU and wall seconds of ``steps_each`` bare ``FGFDMExec.run()`` calls of every aircraft of
    ``sc`` (the same model, started where the scenario starts them), tick by tick."""
    folder = sc.aircraft_dir
    if folder is None:
        raise FileNotFoundError(f"scenario {sc.name}: no aircraft folder")
    vehicles = [Vehicle(folder, origin=sc.origin, position_m=u.position_m, altitude_m=sc.altitude_m,
                        course_rad=u.course_rad, airspeed_mps=13.41) for u in sc.uavs]
    runs = [v.adapter.fdm.run for v in vehicles]
    try:
        t0, c0 = time.perf_counter(), time.process_time()
        for _ in range(steps_each // per_tick):
            for run in runs:
                for _ in range(per_tick):
                    run()
        return time.process_time() - c0, time.perf_counter() - t0
    finally:
        for v in vehicles:
            v.close()


def _fleet_rows(n_uavs: int, leg_m: float, repeats: int) -> tuple[dict[str, Any], float]:
    """The whole-loop row of one fleet size and its median loop/bare ratio."""
    with tempfile.TemporaryDirectory() as tmp:
        sc = load_scenario(write_fleet_scenario(Path(tmp), n_uavs, leg_m=leg_m))
    ratios, wall_ratios, loop_sps, bare_sps = [], [], [], []
    for _ in range(repeats):
        # Each side starts with the garbage collector's counts at zero, so that neither is
        # charged a full collection the other's allocations (or the planning) brought due.
        gc.collect()
        cpu, wall, steps_each, per_tick = _whole_loop(sc)
        gc.collect()
        bare_cpu, bare_wall = _bare_fleet(sc, steps_each, per_tick)
        total = n_uavs * (steps_each // per_tick) * per_tick
        loop_sps.append(n_uavs * steps_each / cpu)
        bare_sps.append(total / bare_cpu)
        ratios.append(loop_sps[-1] / bare_sps[-1])
        wall_ratios.append(n_uavs * steps_each / wall / (total / bare_wall))
    ratio = statistics.median(ratios)
    row = {"case": f"whole loop of cosim fly --no-record, {n_uavs} UAV",
           "steps_per_cpu_s": round(statistics.median(loop_sps)),
           "bare_steps_per_cpu_s": round(statistics.median(bare_sps)),
           "ratio": round(ratio, 3), "wall_ratio": round(statistics.median(wall_ratios), 3),
           "steps_per_tick": per_tick,
           # cosim's own CPU time per UAV and guidance tick, beside JSBSim's.
           "python_us_per_uav_tick": round(1e6 * per_tick * (1.0 / statistics.median(loop_sps)
                                                             - 1.0 / statistics.median(bare_sps)), 1),
           "repeats": repeats}
    return row, ratio


def _vehicle() -> Vehicle:
    folder = find_aircraft(AIRCRAFT)
    if folder is None:
        raise FileNotFoundError(f"aircraft {AIRCRAFT} not found")
    return Vehicle(folder, origin=Origin(39.65, -79.95, 300.0), position_m=(0.0, 0.0),
                   altitude_m=50.0, course_rad=0.0, airspeed_mps=13.41)


def _vehicle_loop(sim_s: float) -> tuple[float, float]:
    """(Vehicle.step + state() steps/s, bare steps/s) of one aircraft over ``sim_s``."""
    veh = _vehicle()
    try:
        n = max(1, round(1.0 / (COMMAND_HZ * veh.dt_s)))
        periods = int(sim_s * COMMAND_HZ)
        t0 = time.process_time()
        for i in range(periods):
            s = veh.state()
            # A slowly turning course command, as guidance along a curved path gives.
            veh.step(s.course_rad + 0.3 * ((i % 200) / 100.0 - 1.0), 13.41, 50.0, n)
        full = periods * n / (time.process_time() - t0)
    finally:
        veh.close()
    veh = _vehicle()
    try:
        run = veh.adapter.fdm.run
        t0 = time.process_time()
        for _ in range(periods * n):
            run()
        bare = periods * n / (time.process_time() - t0)
    finally:
        veh.close()
    return full, bare


def _bare_airframe(steps: int) -> float:
    """Bare steps/s of the model with its autopilot system switched off (for reference)."""
    folder = find_aircraft(AIRCRAFT)
    if folder is None:
        raise FileNotFoundError(f"aircraft {AIRCRAFT} not found")
    fdm = JSBSimAdapter(folder, 1.0 / 120.0)
    fdm.initialise(lat_deg=0.0, lon_deg=0.0, h_sl_m=1000.0, heading_rad=0.0,
                   airspeed_mps=13.41, alpha_rad=0.03)
    run = fdm.fdm.run
    t0 = time.process_time()
    for _ in range(steps):
        run()
    dt = time.process_time() - t0
    fdm.close()
    return steps / dt


def run(quick: bool = False) -> dict[str, Any]:
    """The whole loop / bare JSBSim ratio for 6 and 20 UAVs (the targets), and rows.

    Returns
    -------
    dict
        ``{"name", "rows": [{"case", ...}], "targets": [...]}``.
    """
    leg_m = 100.0 if quick else 200.0
    repeats = 1 if quick else 3
    rows, targets = [], []
    for n in FLEETS:
        row, ratio = _fleet_rows(n, leg_m, repeats)
        rows.append(row)
        targets.append({"what": f"whole loop / bare JSBSim steps per second, {n} UAV", "value": ratio,
                        "limit": MIN_RATIO, "ok": ratio >= MIN_RATIO})
    full, bare = _vehicle_loop(10.0 if quick else 30.0)
    rows.append({"case": f"Vehicle.step + state() at {COMMAND_HZ:g} Hz commands, 1 UAV (information)",
                 "steps_per_s": round(full), "bare_steps_per_s": round(bare), "ratio": round(full / bare, 3)})
    rows.append({"case": "bare FGFDMExec.run(), autopilot system off, 1 UAV",
                 "steps_per_s": round(_bare_airframe(round(bare)))})
    return {"name": "flight loop", "rows": rows, "targets": targets}
