"""Benchmark of the partially decoupled planner: thesis scenarios s1-s5, a large generated
scenario (20 UAVs, 20 targets, 15 no-fly zones, 10 threats, fixed seed) and, in the full run,
the swarm-scale cases of issue #16 (100 x 100 and 200 x 200 with 30 zones on a 2 km field).

The swarm rows carry their targets against the figures measured on main before issue #16
(9.9 s and 566 MB at 100 x 100; 39 s and 1.6 GB at 200 x 200, both from the issue): a fifth
of each. Those figures come from another machine and load, so the rows report the measured
time and peak memory (the planning process's own, :func:`peak_resident_mb`) beside them; the planners' side-by-side
comparison on s1-s5 is in :mod:`cosim.bench.planners`."""

from __future__ import annotations

import json
import math
import resource
import statistics
import subprocess
import sys
import time
from typing import Any

import numpy as np

from cosim.planners.decoupled import plan_decoupled
from cosim.scenario import load_scenario
from cosim.scenario.aircraft_path import REPO_ROOT
from cosim.scenario.model import Battlefield, CircleZone, Scenario, Target, Threat, Uav

#: The large case must plan within this median time, seconds.
LARGE_LIMIT_S = 0.5
#: Swarm cases (UAVs = targets) and issue #16's measurements before it, (seconds, MB).
SWARM_BEFORE = {100: (9.9, 566.0), 200: (39.0, 1600.0)}
#: The swarm targets: this fraction of the time and memory before.
SWARM_FRACTION = 0.2


def large_scenario(seed: int = 20261213, n_uav: int = 20, n_target: int = 20, n_zone: int = 15,
                   n_threat: int = 10, size_m: float = 2000.0) -> Scenario:
    """A generated scenario: zones spread over a square field, UAVs in the south-west band,
    targets in the north-east band, threats of catalogue-like ranges in between."""
    rng = np.random.default_rng(seed)
    zones: list[CircleZone] = []
    while len(zones) < n_zone:
        c = rng.uniform(0.15 * size_m, 0.85 * size_m, 2)
        r = float(rng.uniform(0.02, 0.05) * size_m)
        if all(math.dist(c, z.center_m) > r + z.radius_m + 0.03 * size_m for z in zones):
            zones.append(CircleZone(f"nfz{len(zones) + 1}", (float(c[0]), float(c[1])), r))

    def free_point(lo: float, hi: float) -> tuple[float, float]:
        while True:
            p = rng.uniform(lo * size_m, hi * size_m, 2)
            if all(math.dist(p, z.center_m) > 1.3 * z.radius_m for z in zones):
                return (float(p[0]), float(p[1]))

    uavs = []
    for k in range(n_uav):
        p = free_point(0.02, 0.45)
        heading = rng.uniform(0, 2 * math.pi)
        uavs.append(Uav(f"uav{k + 1}", p, (13.41 * math.cos(heading), 13.41 * math.sin(heading))))
    targets = [Target(f"targ{k + 1}", free_point(0.55, 0.98), float(rng.integers(1, 10) * 10))
               for k in range(n_target)]
    threats = [Threat(f"thr{k + 1}", free_point(0.2, 0.8), float(rng.uniform(0.01, 0.03) * size_m),
                      float(rng.uniform(0.2, 0.8))) for k in range(n_threat)]
    return Scenario(name=f"large-{n_uav}x{n_target}", battlefield=Battlefield(0, 0, size_m, size_m),
                    altitude_m=50.0, aircraft="mav85", uavs=tuple(uavs), targets=tuple(targets),
                    nfz=tuple(zones), threats=tuple(threats))


def _median_s(scenario: Scenario, repeats: int) -> float:
    plan_decoupled(scenario)  # warm-up: imports and caches
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        plan_decoupled(scenario)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def run(quick: bool = False) -> dict[str, Any]:
    """Median planning times.

    Parameters
    ----------
    quick : bool
        Fewer repeats (a smoke run).

    Returns
    -------
    dict
        ``{"name", "rows": [{"case", "median_s", "repeats"}], "targets": [...]}``.
    """
    small_n, large_n = (5, 2) if quick else (50, 7)
    rows = []
    for name in ("s1", "s2", "s3", "s4", "s5"):
        sc = load_scenario(REPO_ROOT / "scenarios" / f"{name}.yaml")
        rows.append({"case": name, "median_s": _median_s(sc, small_n), "repeats": small_n})
    big = large_scenario()
    t_big = _median_s(big, large_n)
    rows.append({"case": "large 20x20, 15 zones, 10 threats", "median_s": t_big, "repeats": large_n})
    targets = [{"what": "large scenario median < 0.5 s", "value": t_big, "limit": LARGE_LIMIT_S,
                "ok": t_big < LARGE_LIMIT_S}]
    if not quick:
        for n, (before_s, before_mb) in SWARM_BEFORE.items():
            row = _swarm(n)
            rows.append(row)
            targets += [{"what": f"swarm {n}x{n} time <= {SWARM_FRACTION:g} x {before_s:g} s", "value": row["time_s"],
                         "limit": SWARM_FRACTION * before_s, "ok": row["time_s"] <= SWARM_FRACTION * before_s},
                        {"what": f"swarm {n}x{n} peak memory <= {SWARM_FRACTION:g} x {before_mb:g} MB",
                         "value": row["peak_mb"], "limit": SWARM_FRACTION * before_mb,
                         "ok": row["peak_mb"] <= SWARM_FRACTION * before_mb}]
    return {"name": "decoupled planner", "rows": rows, "targets": targets}


def _swarm(n: int) -> dict[str, Any]:
    """One swarm-scale plan in a fresh process, so that its peak memory is its own: the peak
    resident size of the new process image (``VmHWM``, Linux). ``ru_maxrss`` would not do
    there: a child keeps its parent's peak across ``exec`` (119 MB reported for a 109 MB plan
    when the parent had planned s1-s5 and the large case first); it is the fallback where
    ``/proc`` is not."""
    code = ("import json, resource, time\n"
            "from cosim.bench.decoupled import large_scenario, peak_resident_mb\n"
            "from cosim.planners.decoupled import plan_decoupled\n"
            f"sc = large_scenario(n_uav={n}, n_target={n}, n_zone=30)\n"
            "t0 = time.perf_counter()\n"
            "plan_decoupled(sc, progress=lambda m: None)\n"
            "print(json.dumps([time.perf_counter() - t0, peak_resident_mb()]))\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    t, mb = json.loads(out.stdout.strip().splitlines()[-1])
    return {"case": f"swarm {n}x{n}, 30 zones, 2 km", "time_s": t, "peak_mb": mb}


def peak_resident_mb() -> float:
    """This process image's peak resident size, MB: ``VmHWM`` from ``/proc/self/status``
    (Linux), else ``ru_maxrss`` (which includes a parent's peak before ``exec``)."""
    try:
        with open("/proc/self/status", encoding="ascii") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return float(line.split()[1]) / 1024.0
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
