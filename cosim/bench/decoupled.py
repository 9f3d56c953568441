"""Benchmark of the partially decoupled planner: thesis scenarios s1-s5 and a large
generated scenario (20 UAVs, 20 targets, 15 no-fly zones, 10 threats, fixed seed).

The s1-s5 target (a quarter of the combined planner's time) is a ratio of two planners:
:mod:`cosim.bench.planners` measures it, calling both in turn."""

from __future__ import annotations

import math
import statistics
import time
from typing import Any

import numpy as np

from cosim.planners.decoupled import plan_decoupled
from cosim.scenario import load_scenario
from cosim.scenario.aircraft_path import REPO_ROOT
from cosim.scenario.model import Battlefield, CircleZone, Scenario, Target, Threat, Uav

#: The large case must plan within this median time, seconds.
LARGE_LIMIT_S = 0.5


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
    return {
        "name": "decoupled planner",
        "rows": rows,
        "targets": [
            {"what": "large scenario median < 0.5 s", "value": t_big, "limit": LARGE_LIMIT_S,
             "ok": t_big < LARGE_LIMIT_S},
        ],
    }
