"""Benchmark of the combined MILP planner.

* The thesis case: scenarios s1-s5 with the ``thesis`` formulation (Appendix C, Nt = 3,
  dt = 1 s): median build time (scenario to arrays to ``passModel``) and median HiGHS run
  time over repeats, and the objective.
* A scaling table: time_steps 3, 6, 12, 30 (dt = 3 / time_steps s, the same 3 s horizon)
  and 2, 4, 6 UAVs, for both formulations. The 2-UAV case is s4; the 4- and 6-UAV cases are
  generated with a fixed seed on s4's field (s4's zone plus one more, nv / 2 + 1 targets).
  Every case has a solver time limit, so slow cases report ``time_limit`` and their gap.

* The swarm row (issue 16): the improved formulation at 6 UAVs x 4 targets x 12 steps
  (``uav_case(6)``, dt = 0.25 s), every lexicographic stage (time, epsilon terms, length,
  effort) solved to proven optimality.

Targets: thesis-case median solve under 20 ms (the median over s1-s5 of each scenario's
median; the slowest scenario is shown as a row), model build under 10 % of the solve
time, the improved formulation at 30 steps under 2 s for 2 UAVs (with its default warm
start from the decoupled plan, whose own time is reported as ``decoupled_s``), and the
swarm row proved optimal within :data:`SWARM_LIMIT_S`. A row per scenario shows how much
HiGHS's time depends on its random seed.
"""

from __future__ import annotations

import dataclasses
import math
import statistics
import time
from typing import Any

import numpy as np

from cosim.errors import NoPlanError
from cosim.planners.combined import plan_combined
from cosim.scenario import load_scenario
from cosim.scenario.aircraft_path import examples_dir
from cosim.scenario.model import CircleZone, Scenario, Target, Uav

THESIS_SCENARIOS = ("s1", "s2", "s3", "s4", "s5")
#: Target: the thesis case's median HiGHS time over s1-s5, seconds.
THESIS_SOLVE_LIMIT_S = 0.020
#: Target: model build time as a fraction of the solve time.
BUILD_FRACTION_LIMIT = 0.10
#: Target: improved formulation, 30 steps, 2 UAVs, seconds.
IMPROVED_30_LIMIT_S = 2.0
SEED = 20261213
#: Target: the swarm row (6 UAVs x 4 targets x 12 steps, improved) proved optimal in every
#: stage within this wall-clock time, seconds. Measured 34 s on the shared 2-core machine
#: (182 s while it was loaded about 4x by other jobs); the limit is the planner's time_limit_s.
SWARM_LIMIT_S = 300.0
#: The swarm row's size.
SWARM_UAVS, SWARM_STEPS = 6, 12


def _with(sc: Scenario, **options: Any) -> Scenario:
    return dataclasses.replace(sc, planner=dataclasses.replace(
        sc.planner, combined=dataclasses.replace(sc.planner.combined, **options)))


def uav_case(n_uavs: int, seed: int = SEED) -> Scenario:
    """s4 itself for 2 UAVs; otherwise s4's field and zone, one more zone, ``n_uavs`` UAVs
    south-west of the zones and ``n_uavs // 2 + 1`` targets north-east of them (fixed seed)."""
    s4 = load_scenario(examples_dir() / "s4.yaml")
    if n_uavs == 2:
        return s4
    rng = np.random.default_rng(seed + n_uavs)
    zones = (*s4.nfz, CircleZone("nfz2", (27.0, 17.0), 2.5))

    def free(lo: float, hi: float, margin: float) -> tuple[float, float]:
        while True:
            p = (float(rng.uniform(lo, hi)), float(rng.uniform(lo, hi)))
            if all(z.signed_distance_m(p) > margin for z in zones):
                return p

    uavs = []
    for k in range(n_uavs):
        p = free(8.0, 22.0, 3.0)
        heading = rng.uniform(0.0, math.pi / 2)
        uavs.append(Uav(f"uav{k + 1}", p, (13.41 * math.cos(heading), 13.41 * math.sin(heading))))
    targets: list[Target] = list(s4.targets)
    while len(targets) < n_uavs // 2 + 1:
        p = free(25.0, 34.0, 2.0)
        if all(math.dist(p, t.position_m) > 3.0 for t in targets):
            targets.append(Target(f"targ{len(targets) + 1}", p))
    return dataclasses.replace(s4, name=f"s4-{n_uavs}uav", uavs=tuple(uavs), targets=tuple(targets), nfz=zones)


def _thesis_rows(repeats: int) -> list[dict[str, Any]]:
    rows = []
    for name in THESIS_SCENARIOS:
        sc = load_scenario(examples_dir() / f"{name}.yaml")
        plan_combined(sc)  # warm-up: imports and caches
        solve, build, cpu = [], [], []
        for _ in range(repeats):
            p = plan_combined(sc)
            solve.append(p.details["highs_s"])
            cpu.append(p.details["solve_cpu_s"])
            build.append(p.details["model"]["build_s"])
        rows.append({"case": f"thesis {name}", "formulation": "thesis", "uavs": len(sc.uavs),
                     "time_steps": 3, "dt_s": 1.0, "status": p.status, "objective": p.objective,
                     "gap": p.gap, "columns": p.details["model"]["columns"], "rows": p.details["model"]["rows"],
                     "binaries": p.details["model"]["binaries"], "build_s": statistics.median(build),
                     "solve_s": statistics.median(solve), "solve_cpu_s": statistics.median(cpu),
                     "cost_m": p.cost_m, "repeats": repeats})
    return rows


def _seed_rows(seeds: range) -> list[dict[str, Any]]:
    """HiGHS's run time on s1-s5 for other random seeds: how much the fixed seed matters."""
    from cosim.planners.combined import solve as highs
    from cosim.planners.combined.problem import prepare
    from cosim.planners.combined.thesis import build_thesis

    rows = []
    for name in THESIS_SCENARIOS:
        milp = build_thesis(prepare(load_scenario(examples_dir() / f"{name}.yaml")))
        times, objs = [], set()
        for seed in seeds:
            h = highs.load(milp, time_limit_s=60.0)
            h.setOptionValue("random_seed", seed)
            sol = highs.run(h)
            times.append(sol.run_s)
            if sol.objective is not None:
                objs.add(round(sol.objective, 9))
        rows.append({"case": f"thesis {name}, seeds {seeds.start}-{seeds.stop - 1}", "formulation": "thesis",
                     "solve_s_min": min(times), "solve_s_median": statistics.median(times),
                     "solve_s_max": max(times), "objectives": sorted(objs)})
    return rows


def _scaling_rows(steps: tuple[int, ...], uav_counts: tuple[int, ...], time_limit_s: float,
                  repeats_2uav_30: int) -> list[dict[str, Any]]:
    rows = []
    for formulation in ("thesis", "improved"):
        for nv in uav_counts:
            base = uav_case(nv)
            for nt in steps:
                sc = _with(base, formulation=formulation, time_steps=nt, dt_s=3.0 / nt, time_limit_s=time_limit_s)
                repeats = repeats_2uav_30 if (formulation == "improved" and nv == 2 and nt == 30) else 1
                row: dict[str, Any] = {"case": sc.name, "formulation": formulation, "uavs": nv,
                                       "targets": len(sc.targets), "time_steps": nt, "dt_s": 3.0 / nt}
                solve, build, total = [], [], []
                try:
                    for _ in range(repeats):
                        t0 = time.perf_counter()
                        p = plan_combined(sc)
                        total.append(time.perf_counter() - t0)
                        solve.append(p.details["highs_s"])
                        build.append(p.details["model"]["build_s"])
                except NoPlanError as exc:
                    row.update(status="no_plan", reason=str(exc))
                    rows.append(row)
                    continue
                ws = p.details.get("warm_start", {})
                row.update(status=p.status, objective=p.objective, gap=p.gap,
                           columns=p.details["model"]["columns"], rows=p.details["model"]["rows"],
                           binaries=p.details["model"]["binaries"], build_s=statistics.median(build),
                           solve_s=statistics.median(solve), planner_s=statistics.median(total),
                           warm_start=ws.get("status"), decoupled_s=ws.get("decoupled_s"), repeats=repeats)
                rows.append(row)
    return rows


def _swarm_row() -> dict[str, Any]:
    """The improved formulation at 6 UAVs x 4 targets x 12 steps, solved to optimality."""
    sc = _with(uav_case(SWARM_UAVS), formulation="improved", time_steps=SWARM_STEPS, dt_s=3.0 / SWARM_STEPS,
               time_limit_s=SWARM_LIMIT_S)
    row: dict[str, Any] = {"case": f"swarm: {sc.name}, improved", "formulation": "improved", "uavs": len(sc.uavs),
                           "targets": len(sc.targets), "time_steps": SWARM_STEPS, "dt_s": 3.0 / SWARM_STEPS,
                           "target": f"every stage optimal within {SWARM_LIMIT_S:g} s"}
    t0 = time.perf_counter()
    try:
        p = plan_combined(sc)
    except NoPlanError as exc:
        row.update(status="no_plan", reason=str(exc), planner_s=time.perf_counter() - t0)
        return row
    stages = p.details["stages"]
    row.update(status=p.status, objective=p.objective, gap=p.gap, planner_s=time.perf_counter() - t0,
               solve_s=p.details["highs_s"], columns=p.details["model"]["columns"], rows=p.details["model"]["rows"],
               binaries=p.details["model"]["binaries"],
               stages={k: (v.get("status"), v.get("run_s"), v.get("nodes")) for k, v in stages.items()},
               proved=p.status == "optimal" and all(v.get("status") == "optimal" for v in stages.values()))
    return row


def run(quick: bool = False) -> dict[str, Any]:
    """Measure the combined planner; ``quick`` uses fewer repeats, shorter limits and horizons."""
    repeats = 5 if quick else 21
    thesis = _thesis_rows(repeats)
    seeds = _seed_rows(range(5) if quick else range(10))
    steps = (3, 6, 30) if quick else (3, 6, 12, 30)
    uav_counts = (2, 4) if quick else (2, 4, 6)
    scaling = _scaling_rows(steps, uav_counts, time_limit_s=5.0 if quick else 10.0,
                            repeats_2uav_30=1 if quick else 3)
    swarm = _swarm_row()
    median = statistics.median(r["solve_s"] for r in thesis)
    worst = max(thesis, key=lambda r: r["solve_s"])
    build_ratio = statistics.median(r["build_s"] for r in thesis) / statistics.median(r["solve_s"] for r in thesis)
    solved = [r for r in scaling if r.get("status") in ("optimal", "feasible", "time_limit")]
    scale_ratio = (sum(r["build_s"] for r in solved) / sum(r["solve_s"] for r in solved)) if solved else math.inf
    imp30 = next((r for r in scaling if r["formulation"] == "improved" and r["uavs"] == 2 and r["time_steps"] == 30),
                 None)
    imp30_s = imp30["solve_s"] if imp30 and imp30.get("status") == "optimal" else math.inf
    targets = [
        {"what": "thesis case s1-s5: median HiGHS solve, s", "value": median,
         "limit": THESIS_SOLVE_LIMIT_S, "ok": median < THESIS_SOLVE_LIMIT_S},
        {"what": "thesis case: median build / median solve", "value": build_ratio,
         "limit": BUILD_FRACTION_LIMIT, "ok": build_ratio < BUILD_FRACTION_LIMIT},
        {"what": "scaling table: total build / total solve", "value": scale_ratio,
         "limit": BUILD_FRACTION_LIMIT, "ok": scale_ratio < BUILD_FRACTION_LIMIT},
        {"what": "improved, 30 steps, 2 UAVs (s4): HiGHS solve to optimality, s", "value": imp30_s,
         "limit": IMPROVED_30_LIMIT_S, "ok": imp30_s < IMPROVED_30_LIMIT_S},
        {"what": "swarm, improved, 6 UAVs x 4 targets x 12 steps: every stage proved optimal, s",
         "value": swarm["planner_s"] if swarm.get("proved") else math.inf,
         "limit": SWARM_LIMIT_S, "ok": bool(swarm.get("proved")) and swarm["planner_s"] < SWARM_LIMIT_S},
    ]
    slowest = {"case": "thesis, slowest scenario", "scenario": worst["case"], "solve_s": worst["solve_s"]}
    return {"name": "combined planner", "rows": thesis + [slowest] + seeds + scaling + [swarm], "targets": targets}
