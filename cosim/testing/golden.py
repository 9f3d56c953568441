"""Golden files of the flyability suite: what a flight measured, compared with tolerances.

A golden file holds the quantities of one (scenario, planner) flight, flattened to names
like ``uav1.xtrack_max_m`` or ``uav1.targets.targ1.miss_m``, one per line and sorted, so a
regenerated file diffs small. A comparison lists every quantity that moved beyond its
tolerance, in the style of JSBSim's check cases (quantity, golden, now, difference,
tolerance, result).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

#: The one command that regenerates the repository's golden files (written into each file).
REGENERATE = "python -m pytest tests/flyability --update-golden"

#: Tolerance per quantity, by the last part of its name: (absolute, relative).
#: A value passes when |now - golden| <= absolute + relative * |golden|. Flights are
#: deterministic on one machine; the slack absorbs floating-point differences between
#: platforms and JSBSim builds, and is far below what a detuned autopilot moves (a course
#: gain at 0.3 times its design doubles the cross-track error of s4).
TOLERANCES: dict[str, tuple[float, float]] = {
    # Discrete outcomes: any change is a regression (or an intended change to regenerate).
    "status": (0.0, 0.0),
    "plan_status": (0.0, 0.0),
    "targets": (0.0, 0.0),
    "nfz_incursions": (0.0, 0.0),
    "end": (0.0, 0.0),
    "replans": (0.0, 0.0),
    "state": (0.0, 0.0),
    # Pre-flight issue counts per UAV and check (see cosim.testing.checks).
    "curvature": (0.0, 0.0),
    "speed": (0.0, 0.0),
    "no_fly_zone": (0.0, 0.0),
    "target": (0.0, 0.0),
    # Planned lengths: planners are deterministic; rounding only.
    "cost_m": (0.05, 0.002),
    "planned_m": (0.05, 0.002),
    # Flown quantities, metres and seconds.
    "flown_m": (0.5, 0.01),
    "xtrack_max_m": (0.25, 0.05),
    "xtrack_mean_m": (0.1, 0.05),
    "nfz_depth_max_m": (0.1, 0.05),
    "nfz_time_s": (0.05, 0.05),
    "threat_time_s": (0.1, 0.05),
    "p_kill": (1e-6, 0.0),
    "altitude_dev_max_m": (0.2, 0.1),
    "miss_m": (0.25, 0.05),
    "time_s": (0.2, 0.02),
    "flight_s": (0.2, 0.02),
    "complete_s": (0.2, 0.02),
}

#: Flight metrics kept in a golden file, per UAV (contract names of ``cosim fly --json``).
UAV_KEYS = ("status", "planned_m", "flown_m", "xtrack_max_m", "xtrack_mean_m", "nfz_incursions",
            "nfz_time_s", "nfz_depth_max_m", "threat_time_s", "p_kill", "altitude_dev_max_m", "flight_s")

MISSING = "<missing>"


def golden_values(result_json: Mapping[str, Any]) -> dict[str, Any]:
    """The flat quantities of a ``cosim fly --json`` object kept in a golden file.

    Parameters
    ----------
    result_json : mapping
        The contract's fly JSON (``FlightResult.to_json()``).

    Returns
    -------
    dict
        ``plan_status``, ``cost_m``, ``complete_s``; per UAV ``<uav>.targets`` (the first
        plan's assignment), the metrics of :data:`UAV_KEYS` and ``<uav>.targets.<id>.miss_m``
        / ``time_s``; for a dynamic mission ``mission.end``, ``mission.replans`` and
        ``mission.<target>.state``. ``complete_s`` is when the mission was complete: the
        mission's end for a dynamic one, else when the last UAV finished.
    """
    plan = result_json["plan"]
    out: dict[str, Any] = {"plan_status": plan["status"], "cost_m": plan["cost_m"]}
    flights = []
    for uid, u in result_json["flight"]["uavs"].items():
        out[f"{uid}.targets"] = ",".join(plan["uavs"].get(uid, {}).get("targets", []))
        for k in UAV_KEYS:
            out[f"{uid}.{k}"] = u.get(k)
        for tid, tp in u.get("targets", {}).items():
            out[f"{uid}.targets.{tid}.miss_m"] = tp["miss_m"]
            out[f"{uid}.targets.{tid}.time_s"] = tp["time_s"]
        if u.get("flight_s") is not None:
            flights.append(u["flight_s"])
    mission = result_json.get("mission")
    if mission:
        out["mission.end"] = mission["end"]
        out["mission.replans"] = len(result_json.get("replans", []))
        for tid, state in mission["targets"].items():
            out[f"mission.{tid}.state"] = state
        out["complete_s"] = mission["end_s"] if mission["end_s"] is not None else result_json["flight"]["sim_s"]
    else:
        out["complete_s"] = max(flights) if flights else None
    return out


@dataclass(frozen=True)
class Moved:
    """One quantity compared: its golden and current value, the tolerance, the verdict."""

    name: str
    golden: Any
    now: Any
    tolerance: str
    ok: bool


def tolerance_for(name: str) -> tuple[float, float]:
    """(absolute, relative) tolerance of a quantity, by the last part of its name."""
    return TOLERANCES.get(name.rsplit(".", 1)[-1], (0.0, 0.0))


def _number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def compare(golden: Mapping[str, Any], now: Mapping[str, Any]) -> list[Moved]:
    """Every quantity of either side, with whether it stayed within tolerance.

    A quantity only on one side (a UAV gained a target, a key was added) is a failure.
    """
    rows = []
    for name in list(golden) + [k for k in now if k not in golden]:
        g, n = golden.get(name, MISSING), now.get(name, MISSING)
        a, r = tolerance_for(name)
        if _number(g) and _number(n):
            bound = a + r * abs(g)
            ok = abs(n - g) <= bound + 1e-12
            tol = f"±{bound:.3g}" if bound > 0 else "equal"
        else:
            ok = g == n
            tol = "equal"
        rows.append(Moved(name, g, n, tol, ok))
    return rows


def merge_for_update(golden: Mapping[str, Any] | None, now: Mapping[str, Any]) -> dict[str, Any]:
    """The golden values to write after an intended change: only what moved is rewritten.

    A quantity within tolerance keeps its golden value, so regenerating after a change
    touches only the lines that moved beyond tolerance (and added or dropped quantities),
    and regenerating twice changes nothing.
    """
    if not golden:
        return dict(now)
    keep = {r.name for r in compare(golden, now) if r.ok}
    return {k: (golden[k] if k in keep else v) for k, v in now.items()}


def format_table(title: str, rows: list[Moved], only_failures: bool = False) -> str:
    """A JSBSim-check-case-style table of the comparison."""
    bad = [r for r in rows if not r.ok]
    shown = bad if only_failures else rows
    lines = [f"{title}: {len(bad)} of {len(rows)} quantities moved beyond tolerance"]
    w = max([len(r.name) for r in shown] + [8])
    vw = max([len(_s(r.golden)) for r in shown] + [len(_s(r.now)) for r in shown] + [12])
    lines.append(f"  {'quantity':<{w}}  {'golden':>{vw}}  {'now':>{vw}}  {'diff':>10}  {'tolerance':>10}  result")
    for r in shown:
        diff = f"{r.now - r.golden:+.3g}" if _number(r.golden) and _number(r.now) else ""
        lines.append(f"  {r.name:<{w}}  {_s(r.golden):>{vw}}  {_s(r.now):>{vw}}  {diff:>10}  {r.tolerance:>10}  "
                     f"{'ok' if r.ok else 'FAIL'}")
    return "\n".join(lines)


def _s(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)


def read_golden(path: Path) -> dict[str, Any]:
    """The values of a golden file."""
    return json.loads(Path(path).read_text(encoding="utf-8"))["values"]


def golden_text(values: Mapping[str, Any], *, scenario: str, planner: str,
                regenerate: str = REGENERATE, note: str = "") -> str:
    """The text of a golden file: one quantity per line, sorted, so that it diffs small.

    Parameters
    ----------
    regenerate : str
        The command that regenerates the file, written into it for the reader.
    note : str
        Why what the suite flies differs from the scenario file (a suite override), if it does.
    """
    doc: dict[str, Any] = {"scenario": scenario, "planner": planner, "regenerate": regenerate}
    if note:
        doc["note"] = note
    doc["values"] = dict(sorted(values.items()))
    return json.dumps(doc, indent=1, allow_nan=False) + "\n"


def write_golden(path: Path, values: Mapping[str, Any], *, scenario: str, planner: str,
                 regenerate: str = REGENERATE, note: str = "") -> bool:
    """Write a golden file (see :func:`golden_text`); True when its text changed."""
    path = Path(path)
    text = golden_text(values, scenario=scenario, planner=planner, regenerate=regenerate, note=note)
    if path.is_file() and path.read_text(encoding="utf-8") == text:
        return False
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return True
