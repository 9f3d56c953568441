"""The figures of a head-to-head comparison, read from the plan's and the flight's contract JSON.

Each figure names where its values live (the plan, the flight, each UAV, or each target of
each UAV) and how the per-UAV values combine into one per planner and variant. Reading the
contract JSON, not the records, means a flight metric appears as soon as the flight JSON has
it, and a figure whose key the flight does not report is ``None`` (shown "—"), never a
made-up value.
"""

from __future__ import annotations

import statistics
from dataclasses import dataclass
from typing import Any, Callable, Mapping, Sequence

#: What a figure is, in the JSON: a number, ``None`` (not reported) or ``"never"``.
Value = float | int | str | None


def _max_abs(v: Sequence[float]) -> float:
    return max(abs(x) for x in v)


@dataclass(frozen=True)
class Figure:
    """One column of the table.

    Attributes
    ----------
    key : str
        Name in the JSON ``figures`` of a row.
    label : str
        Column header.
    digits : int
        Decimals shown.
    where : str
        ``"plan"`` or ``"flight"`` (one value), ``"uav"`` (one per UAV) or ``"target"``
        (one per target of each UAV).
    field : str
        Key there.
    reduce : callable or None
        How the values combine (``None`` for a single value).
    null : str or None
        If a value is JSON null: the figure is this word (e.g. ``capture_s`` is null when a
        UAV never captured its path: the figure is then "never"); ``None`` skips nulls.
    """

    key: str
    label: str
    digits: int
    where: str
    field: str
    reduce: Callable[[Sequence[float]], float] | None = None
    null: str | None = None


#: The table's columns, in order. Cross-track by phase: capture (release until on the path)
#: and track (after); "max" and "sum" are over the UAVs of the plan.
FIGURES: tuple[Figure, ...] = (
    Figure("cost_m", "cost m", 1, "plan", "cost_m"),
    Figure("solve_s", "plan s", 4, "plan", "solve_s"),
    Figure("flown_m", "flown m", 1, "uav", "flown_m", sum),
    Figure("capture_s", "capture s", 2, "uav", "capture_s", max, null="never"),
    Figure("xtrack_capture_max_m", "xt capture max", 2, "uav", "xtrack_capture_max_m", max),
    Figure("xtrack_track_max_m", "xt track max", 2, "uav", "xtrack_track_max_m", max),
    Figure("xtrack_track_rms_m", "xt track rms", 2, "uav", "xtrack_track_rms_m", max),
    Figure("xtrack_max_m", "xt max", 2, "uav", "xtrack_max_m", max),
    Figure("nfz_incursions", "NFZ in", 0, "uav", "nfz_incursions", sum),
    Figure("nfz_depth_max_m", "NFZ depth", 2, "uav", "nfz_depth_max_m", max),
    Figure("threat_time_s", "threat s", 2, "uav", "threat_time_s", sum),
    Figure("p_kill_max", "p_kill", 3, "uav", "p_kill", max),
    Figure("miss_max_m", "miss max", 2, "target", "miss_m", max),
    Figure("time_error_max_m", "t-err max m", 2, "uav", "time_error_max_m", max),
    Figure("time_error_mean_m", "t-err mean m", 2, "uav", "time_error_mean_m", statistics.fmean),
    Figure("arrival_error_max_s", "arrival err s", 2, "target", "arrival_error_s", _max_abs),
    Figure("separation_min_m", "sep min m", 2, "flight", "separation_min_m"),
)


def _values(fig: Figure, plan: Mapping[str, Any], flight: Mapping[str, Any] | None) -> list[Any] | None:
    """The raw values of ``fig``; ``None`` when none is reported."""
    if fig.where == "plan":
        return [plan[fig.field]] if fig.field in plan else None
    if flight is None:
        return None
    if fig.where == "flight":
        return [flight[fig.field]] if fig.field in flight else None
    uavs = list(flight.get("uavs", {}).values())
    if fig.where == "uav":
        found = [u[fig.field] for u in uavs if fig.field in u]
    else:
        found = [t[fig.field] for u in uavs for t in u.get("targets", {}).values() if fig.field in t]
    return found or None


def figure(fig: Figure, plan: Mapping[str, Any], flight: Mapping[str, Any] | None) -> Value:
    """One figure from a plan's JSON (``cosim plan --json``) and its flight's JSON (the
    ``flight`` object of ``cosim fly --json``, or ``None`` when not flown)."""
    vals = _values(fig, plan, flight)
    if vals is None:
        return None
    if fig.null is not None and any(v is None for v in vals):
        return fig.null
    nums = [v for v in vals if v is not None]
    if not nums:
        return None
    if fig.reduce is None:
        return nums[0]
    out = fig.reduce(nums)
    return out if isinstance(out, int) else round(float(out), 6)


def figures(plan: Mapping[str, Any], flight: Mapping[str, Any] | None) -> dict[str, Value]:
    """Every figure of :data:`FIGURES`, by key."""
    return {f.key: figure(f, plan, flight) for f in FIGURES}


def statuses(flight: Mapping[str, Any] | None) -> str:
    """``done`` when every UAV is, else the other end states, e.g. ``lost, timeout``."""
    if flight is None:
        return "not flown"
    bad = sorted({u.get("status", "?") for u in flight.get("uavs", {}).values()} - {"done"})
    return ", ".join(bad) or "done"


def shown(fig: Figure, v: Value) -> str:
    """A figure as text: "—" when not reported."""
    if v is None:
        return "—"
    if isinstance(v, str):
        return v
    return f"{v:.{fig.digits}f}" if fig.digits else f"{v:.0f}"


__all__ = ["FIGURES", "Figure", "figure", "figures", "shown", "statuses"]
