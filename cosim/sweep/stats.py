"""Aggregate statistics of a sweep: means with confidence intervals, rates."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy import stats as _st

#: Numeric row fields summarised with a mean and its 95 % confidence interval.
MEAN_FIELDS = ("cost_m", "solve_s", "mission_s", "targets_reached", "targets_destroyed", "uavs_lost",
               "xtrack_max_m", "xtrack_mean_m", "flown_m", "nfz_incursions", "threat_time_s", "p_kill_max",
               "replans")


def mean_ci(values: list[float], confidence: float = 0.95) -> dict[str, float | int | None]:
    """Mean and the Student-t confidence interval of the mean."""
    a = np.asarray([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    n = len(a)
    if n == 0:
        return {"n": 0, "mean": None, "ci_low": None, "ci_high": None, "std": None}
    mean = float(a.mean())
    if n == 1:
        return {"n": 1, "mean": mean, "ci_low": None, "ci_high": None, "std": None}
    sd = float(a.std(ddof=1))
    half = float(_st.t.ppf(0.5 + confidence / 2, n - 1)) * sd / math.sqrt(n)
    return {"n": n, "mean": mean, "ci_low": mean - half, "ci_high": mean + half, "std": sd}


def aggregate(rows: list[dict[str, Any]]) -> dict[str, Any]:
    flown = [r for r in rows if r.get("outcome") == "flown"]
    out: dict[str, Any] = {
        "runs": len(rows),
        "flown": len(flown),
        "no_plan": sum(1 for r in rows if r.get("outcome") == "no-plan"),
        "failed": sum(1 for r in rows if r.get("outcome") == "failed"),
    }
    uavs = sum(r["uavs"] for r in flown)
    out["survival_rate"] = (sum(r["uavs_survived"] for r in flown) / uavs) if uavs else None
    for f in MEAN_FIELDS:
        vals = [r.get(f) for r in flown]
        if any(v is not None for v in vals):
            out[f] = mean_ci([float(v) for v in vals if v is not None])
    return out
