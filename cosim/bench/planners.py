"""The two planners side by side on the thesis scenarios s1-s5.

The thesis found its decoupled planner 7.8 times slower than the combined MILP. The ratio of
the two medians is reported as information only: the former target (under a quarter of the
combined planner's time, issue #3) was retired with issue #18, since speed on these 2-3 ms
plans had been bought with hand-unrolled twins of every stage. Both times are the whole
planner as a user calls it (``cosim plan``'s ``solve_s`` for the decoupled planner; model
building, HiGHS and path extraction for the combined one), measured in alternating calls on
the same scenario so that the machine's load falls on both alike. The combined planner's
HiGHS time alone is reported beside it.
"""

from __future__ import annotations

import statistics
import time
from typing import Any, Callable

from cosim.planners.combined import plan_combined
from cosim.planners.decoupled import plan_decoupled
from cosim.scenario import load_scenario
from cosim.scenario.aircraft_path import examples_dir
from cosim.scenario.model import Scenario

#: Scenarios of the comparison.
THESIS_SCENARIOS = ("s1", "s2", "s3", "s4", "s5")

def _timed(fn: Callable[[Scenario], Any], sc: Scenario) -> tuple[float, Any]:
    t0 = time.perf_counter()
    out = fn(sc)
    return time.perf_counter() - t0, out


def side_by_side(sc: Scenario, repeats: int) -> dict[str, Any]:
    """Median wall times of both planners on one scenario, in alternating order.

    Returns
    -------
    dict
        ``{"case", "decoupled_s", "combined_s", "combined_highs_s", "ratio", "repeats"}``.
    """
    plan_decoupled(sc)  # warm-up: imports and caches
    plan_combined(sc)
    dec, comb, highs = [], [], []
    for k in range(repeats):
        # Alternate which goes first, so neither always runs on a cache the other warmed.
        order = (("d", plan_decoupled), ("c", plan_combined))
        for name, fn in (order if k % 2 == 0 else order[::-1]):
            t, plan = _timed(fn, sc)
            if name == "d":
                dec.append(t)
            else:
                comb.append(t)
                highs.append(plan.details["highs_s"])
    d, c = statistics.median(dec), statistics.median(comb)
    return {"case": sc.name, "decoupled_s": d, "combined_s": c,
            "combined_highs_s": statistics.median(highs), "ratio": d / c, "repeats": repeats}


def summarise(rows: list[dict[str, Any]]) -> dict[str, Any]:
    """The summary row from per-scenario rows: median over s1-s5 of each planner, and their
    ratio (information, no target)."""
    d = statistics.median(r["decoupled_s"] for r in rows)
    c = statistics.median(r["combined_s"] for r in rows)
    ratio = d / c
    total = {"case": "median s1-s5", "decoupled_s": d, "combined_s": c,
             "combined_highs_s": statistics.median(r["combined_highs_s"] for r in rows), "ratio": ratio}
    return {"name": "decoupled vs combined planner on s1-s5 (side by side, information)",
            "rows": rows + [total], "targets": []}


def run(quick: bool = False) -> dict[str, Any]:
    """Both planners on s1-s5, alternating calls.

    Parameters
    ----------
    quick : bool
        Fewer repeats (a smoke run).
    """
    repeats = 5 if quick else 40
    rows = [side_by_side(load_scenario(examples_dir() / f"{n}.yaml"), repeats)
            for n in THESIS_SCENARIOS]
    return summarise(rows)
