"""Golden files of the flyability suite: what a flight measured, compared with tolerances.

A golden file holds the quantities of one (scenario, planner) flight, flattened to names
like ``uav1.xtrack_max_m`` or ``uav1.targets.targ1.miss_m``. A comparison lists every
quantity that moved beyond its tolerance, in the style of JSBSim's check cases.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

#: Tolerance per quantity, by the last part of its name: (absolute, relative).
#: A value passes when |now - golden| <= abs + rel * |golden|.
TOLERANCES: dict[str, tuple[float, float]] = {
    "status": (0.0, 0.0),
    "targets": (0.0, 0.0),
    "planned_m": (0.05, 0.002),
    "flown_m": (0.5, 0.01),
    "xtrack_max_m": (0.25, 0.05),
    "xtrack_mean_m": (0.1, 0.05),
    "nfz_incursions": (0.0, 0.0),
    "nfz_depth_max_m": (0.1, 0.05),
    "threat_time_s": (0.1, 0.05),
    "p_kill": (1e-6, 0.0),
    "miss_m": (0.25, 0.05),
    "time_s": (0.2, 0.02),
    "complete_s": (0.2, 0.02),
    "cost_m": (0.05, 0.002),
}

#: Quantities of a flight result kept in a golden file, per UAV.
UAV_KEYS = ("status", "targets", "planned_m", "flown_m", "xtrack_max_m", "xtrack_mean_m", "nfz_incursions",
            "nfz_depth_max_m", "threat_time_s", "p_kill")


def golden_values(result_json: Mapping[str, Any]) -> dict[str, Any]:
    """The flat quantities of a ``cosim fly --json`` object kept in a golden file."""
    out: dict[str, Any] = {"cost_m": result_json["plan"]["cost_m"]}
    times = []
    for uid, u in result_json["flight"]["uavs"].items():
        for k in UAV_KEYS:
            if k == "targets":
                out[f"{uid}.targets"] = ",".join(result_json["plan"]["uavs"].get(uid, {}).get("targets", []))
            else:
                out[f"{uid}.{k}"] = u.get(k)
        for tid, tp in u.get("targets", {}).items():
            out[f"{uid}.targets.{tid}.miss_m"] = tp["miss_m"]
            out[f"{uid}.targets.{tid}.time_s"] = tp["time_s"]
            if tp["time_s"] is not None:
                times.append(tp["time_s"])
    out["complete_s"] = max(times) if times else None
    return out


@dataclass(frozen=True)
class Moved:
    name: str
    golden: Any
    now: Any
    tolerance: str
    ok: bool


def tolerance_for(name: str) -> tuple[float, float]:
    return TOLERANCES.get(name.rsplit(".", 1)[-1], (0.0, 0.0))


def compare(golden: Mapping[str, Any], now: Mapping[str, Any]) -> list[Moved]:
    """Every quantity of either side, with whether it stayed within tolerance."""
    rows = []
    for name in list(golden) + [k for k in now if k not in golden]:
        g, n = golden.get(name, "<missing>"), now.get(name, "<missing>")
        a, r = tolerance_for(name)
        if isinstance(g, (int, float)) and isinstance(n, (int, float)) and not isinstance(g, bool):
            ok = math.isclose(n, g, abs_tol=a + r * abs(g) + 1e-12, rel_tol=0.0)
            tol = f"±{a + r * abs(g):.3g}"
        else:
            ok = g == n
            tol = "equal"
        rows.append(Moved(name, g, n, tol, ok))
    return rows


def format_table(title: str, rows: list[Moved], only_failures: bool = False) -> str:
    bad = [r for r in rows if not r.ok]
    shown = bad if only_failures else rows
    lines = [f"{title}: {len(bad)} of {len(rows)} quantities moved beyond tolerance"]
    w = max([len(r.name) for r in shown] + [8])
    lines.append(f"  {'quantity':<{w}}  {'golden':>12}  {'now':>12}  {'diff':>10}  {'tolerance':>10}  result")
    for r in shown:
        diff = ""
        if isinstance(r.golden, (int, float)) and isinstance(r.now, (int, float)) and not isinstance(r.golden, bool):
            diff = f"{r.now - r.golden:+.3g}"
        lines.append(f"  {r.name:<{w}}  {_s(r.golden):>12}  {_s(r.now):>12}  {diff:>10}  {r.tolerance:>10}  "
                     f"{'ok' if r.ok else 'FAIL'}")
    return "\n".join(lines)


def _s(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def read_golden(path: Path) -> dict[str, Any]:
    return json.loads(path.read_text(encoding="utf-8"))["values"]


def write_golden(path: Path, values: Mapping[str, Any], *, scenario: str, planner: str) -> None:
    """One quantity per line, sorted, so that a regenerated file diffs small."""
    path.parent.mkdir(parents=True, exist_ok=True)
    doc = {"scenario": scenario, "planner": planner,
           "regenerate": "python -m pytest tests/flyability --update-golden",
           "values": dict(sorted(values.items()))}
    path.write_text(json.dumps(doc, indent=1, sort_keys=False, allow_nan=False) + "\n", encoding="utf-8")
