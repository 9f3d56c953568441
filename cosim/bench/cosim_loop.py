"""Co-simulation benchmark: recording overhead and real-time factor for 1, 6 and 20 UAVs.

The overhead is the time of the same flight (planning, set-up, flight, summary) with the MCAP
recorder against the :class:`~cosim.record.writer.NullRecorder`, the two runs interleaved, in
CPU seconds of the process (every thread, so the writer's own work counts; on a machine
shared with other work the wall clock measures the scheduler as much as the run, and its
ratio is a column beside it). The real-time factor (simulated / wall seconds) is reported per
fleet size; it depends on the machine, so it is a row, not a target.
"""

from __future__ import annotations

import gc
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from cosim.bench.workloads import write_fleet_scenario
from cosim.scenario import load_scenario
from cosim.sim.options import FlyOptions
from cosim.sim.run import fly

#: Largest allowed time ratio, recorded / not recorded (issue 6; issue 15 point 7: 1.15).
MAX_RECORD_OVERHEAD = 1.15
#: Recorded / not recorded flight pairs per repeat of the benchmark (plus 3).
PAIRS_PER_REPEAT = 4


def _flight(path: Path, mcap: Path | None) -> tuple[float, float]:
    """(wall s, simulated s) of planning and flying ``path``."""
    wall, _, sim_s = _timed_flight(path, mcap)
    return wall, sim_s


def _timed_flight(path: Path, mcap: Path | None) -> tuple[float, float, float]:
    """(wall s, CPU s, simulated s) of planning and flying ``path``."""
    sc = load_scenario(path)
    t0, c0 = time.perf_counter(), time.process_time()
    result = fly(sc, "decoupled", options=FlyOptions(), mcap_path=mcap, scenario_text=path.read_text())
    return time.perf_counter() - t0, time.process_time() - c0, result.sim_s


def _pair(path: Path, mcap: Path, recorded_first: bool) -> tuple[tuple[float, float], tuple[float, float]]:
    """(wall s, CPU s) of ``path`` flown without and with recording, in that order or the other."""
    out: dict[bool, tuple[float, float]] = {}
    for rec in (recorded_first, not recorded_first):
        gc.collect()
        wall, cpu, _ = _timed_flight(path, mcap if rec else None)
        out[rec] = (wall, cpu)
    return out[False], out[True]


def run(quick: bool = False) -> dict[str, Any]:
    repeats = 1 if quick else 3
    leg_m = 100.0 if quick else 200.0
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        files = {n: write_fleet_scenario(folder, n, leg_m=leg_m) for n in (1, 6, 20)}
        for n, path in files.items():
            walls, sims = [], []
            for _ in range(repeats if n < 20 else 1):
                w, s = _flight(path, None)
                walls.append(w)
                sims.append(s)
            wall = statistics.median(walls)
            rows.append({"case": f"{n} UAV", "sim_s": round(sims[0], 2), "wall_s": round(wall, 3),
                         "real_time_factor": round(sims[0] / wall, 1),
                         "uav_steps_per_s": round(n * sims[0] * 120.0 / wall)})
        ratios, wall_ratios, plain_cpu, rec_cpu = [], [], [], []
        # Pairs of 0.2 s flights: many, each side first in turn and started with the garbage
        # collector's counts at zero, so that the median is the recorder's cost and not the
        # order or a collection brought due by the other side (5 pairs gave 1.06-1.33 on one
        # idle machine, 15 alternating pairs 1.12-1.14).
        for k in range(PAIRS_PER_REPEAT * repeats + 3):
            (w_plain, c_plain), (w_rec, c_rec) = _pair(files[6], folder / f"run{k}.mcap", k % 2 == 1)
            ratios.append(c_rec / c_plain)
            wall_ratios.append(w_rec / w_plain)
            plain_cpu.append(c_plain)
            rec_cpu.append(c_rec)
        ratio = statistics.median(ratios)
        rows.append({"case": "6 UAV recorded / not recorded", "ratio": round(ratio, 3),
                     "wall_ratio": round(statistics.median(wall_ratios), 3),
                     "cpu_s_not_recorded": round(statistics.median(plain_cpu), 3),
                     "cpu_s_recorded": round(statistics.median(rec_cpu), 3),
                     "mcap_bytes": (folder / "run0.mcap").stat().st_size})
    return {"name": "co-simulation loop", "rows": rows,
            "targets": [{"what": "CPU time with MCAP / without (6 UAVs)", "value": ratio,
                         "limit": MAX_RECORD_OVERHEAD, "cmp": "<=", "ok": ratio <= MAX_RECORD_OVERHEAD}]}
