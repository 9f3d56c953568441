"""Co-simulation benchmark: recording overhead and real-time factor for 1, 6 and 20 UAVs.

The overhead is the wall time of the same flight with the MCAP recorder against the
:class:`~cosim.record.writer.NullRecorder`, the two runs interleaved so that machine load
affects both alike. The real-time factor (simulated / wall seconds) is reported per fleet
size; it depends on the machine, so it is a row, not a target.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from cosim.bench.workloads import write_fleet_scenario
from cosim.scenario import load_scenario
from cosim.sim.options import FlyOptions
from cosim.sim.run import fly

#: Largest allowed wall-time ratio, recorded / not recorded (issue 6).
MAX_RECORD_OVERHEAD = 1.25


def _flight(path: Path, mcap: Path | None) -> tuple[float, float]:
    """(wall s, simulated s) of planning and flying ``path``."""
    sc = load_scenario(path)
    t0 = time.perf_counter()
    result = fly(sc, "decoupled", options=FlyOptions(), mcap_path=mcap, scenario_text=path.read_text())
    return time.perf_counter() - t0, result.sim_s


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
        ratios = []
        for k in range(repeats):
            w_plain, _ = _flight(files[6], None)
            w_rec, _ = _flight(files[6], folder / f"run{k}.mcap")
            ratios.append(w_rec / w_plain)
        ratio = statistics.median(ratios)
        rows.append({"case": "6 UAV recorded / not recorded", "ratio": round(ratio, 3),
                     "mcap_bytes": (folder / "run0.mcap").stat().st_size})
    return {"name": "co-simulation loop", "rows": rows,
            "targets": [{"what": "wall time with MCAP / without (6 UAVs)", "value": ratio,
                         "limit": MAX_RECORD_OVERHEAD, "cmp": "<=", "ok": ratio <= MAX_RECORD_OVERHEAD}]}
