"""Sweep benchmark: the speed-up of a Monte Carlo sweep from 1 to 2 local workers.

Both sweeps run the same seeded runs, one after the other, so the speed-up is measured side
by side on this machine (issue 8 asks for at least 1.6 on 2 cores).
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path
from typing import Any

from cosim.bench.workloads import write_fleet_scenario
from cosim.sweep import Perturbation, run_sweep

MIN_SPEEDUP = 1.6
#: Leg of the fleet scenario swept, metres: 6 UAVs flying it take about a second of CPU per
#: run (400 m took 0.3 s once the loop got faster, and the worker processes' start-up then
#: weighed on the 2-worker sweep: speed-ups 1.31-1.84 on one idle machine).
SWEEP_LEG_M = 1600.0


def run(quick: bool = False) -> dict[str, Any]:
    runs = 4 if quick else 8
    with tempfile.TemporaryDirectory() as tmp:
        # Runs of a second or two each, so that process start-up does not dominate.
        path = write_fleet_scenario(Path(tmp), 6, leg_m=SWEEP_LEG_M)
        pert = Perturbation(position_m=2.0, heading_deg=5.0)
        walls, flown = {}, {}
        for workers in (1, 2):
            t0 = time.perf_counter()
            res = run_sweep(path, planner="decoupled", runs=runs, seed=1, perturbation=pert, workers=workers)
            walls[workers] = time.perf_counter() - t0
            flown[workers] = res.stats["flown"]
    speedup = walls[1] / walls[2]
    # A speed-up only counts when every run of both sweeps flew.
    ok = speedup >= MIN_SPEEDUP and flown[1] == flown[2] == runs
    return {"name": "sweep", "rows": [{"runs": runs, "flown": flown, "cpus": os.cpu_count(),
                                       "wall_1_worker_s": round(walls[1], 2),
                                       "wall_2_workers_s": round(walls[2], 2), "speedup": round(speedup, 3)}],
            "targets": [{"what": "sweep speed-up, 2 workers / 1", "value": speedup, "limit": MIN_SPEEDUP,
                         "cmp": ">=", "ok": ok}]}
