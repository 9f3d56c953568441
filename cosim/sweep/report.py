"""Human and CSV output of a sweep."""

from __future__ import annotations

import csv
import json
from pathlib import Path
from typing import Any, Sequence

from cosim.sweep.runner import SweepResult

_LABELS = {
    "cost_m": "planned cost (m)", "mission_s": "mission time (s)", "targets_reached": "targets reached",
    "targets_destroyed": "targets destroyed", "uavs_lost": "UAVs lost", "xtrack_max_m": "cross-track max (m)",
    "xtrack_mean_m": "cross-track mean (m)", "nfz_incursions": "NFZ incursions", "threat_time_s": "threat time (s)",
    "p_kill_max": "p_kill (worst UAV)", "replans": "replans", "solve_s": "planning time (s)", "flown_m": "flown (m)",
}


def format_sweep(scenario: str, planner: str, res: SweepResult) -> str:
    s = res.stats
    lines = [f"{scenario}, {planner} planner: {s['runs']} runs ({s['flown']} flown, {s['no_plan']} without a plan, "
             f"{s['failed']} failed) on {res.backend}" + (f", {res.resumed} resumed" if res.resumed else "")]
    if s.get("survival_rate") is not None:
        lines.append(f"  UAV survival rate: {s['survival_rate']:.1%}")
    lines.append(f"  {'quantity':<24}{'mean':>10}{'95% CI':>24}")
    for key, label in _LABELS.items():
        m = s.get(key)
        if not m or m["mean"] is None:
            continue
        ci = f"[{m['ci_low']:.3g}, {m['ci_high']:.3g}]" if m["ci_low"] is not None else "-"
        lines.append(f"  {label:<24}{m['mean']:>10.3g}{ci:>24}")
    if res.out_path:
        lines.append(f"  per-run rows: {res.out_path}")
    return "\n".join(lines)


def write_csv(rows: Sequence[dict[str, Any]], path: Path) -> None:
    """Rows as CSV; nested values (statuses, perturbation) as JSON text."""
    keys: list[str] = []
    for r in rows:
        keys.extend(k for k in r if k not in keys)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: json.dumps(v) if isinstance(v, (dict, list)) else v for k, v in r.items()})
