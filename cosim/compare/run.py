"""Run both planners (and optionally the flights) on each scenario, row by row: with the
thesis's settings beside its Tables 3 and 4, or under named variants head to head."""

from __future__ import annotations

import statistics
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

from cosim.compare.figures import Value, figures, statuses
from cosim.compare.thesis import REPRODUCED_TOLERANCE_M, thesis_cost_m, thesis_time_s
from cosim.compare.variants import THESIS, variant_overrides
from cosim.errors import NoPlanError
from cosim.planners import make_plan
from cosim.planners.plan import Plan
from cosim.scenario import load_scenario
from cosim.scenario.model import Scenario
from cosim.scenario.overrides import Override, effective_text

PLANNERS = ("decoupled", "combined")


@dataclass(frozen=True)
class FlownSummary:
    """What flying one plan measured, over all its UAVs."""

    statuses: dict[str, str]
    flown_m: float
    xtrack_max_m: float
    xtrack_mean_m: float
    nfz_incursions: int
    nfz_depth_max_m: float
    threat_time_s: float
    p_kill_max: float
    complete_s: float | None
    target_miss_max_m: float

    def to_json(self) -> dict[str, Any]:
        return {k: (round(v, 3) if isinstance(v, float) else v) for k, v in self.__dict__.items()}


@dataclass(frozen=True)
class ComparisonRow:
    scenario: str
    planner: str
    status: str
    cost_m: float | None
    solve_s: float | None
    objective: float | None
    thesis_cost_m: float | None
    thesis_time_s: float | None
    reason: str = ""
    cost_range_m: tuple[float, float] | None = None
    flown: FlownSummary | None = None
    plan: Plan | None = None
    #: The flight itself (tracks included) and the scenario, for the figures; not in the JSON.
    flight: Any = None
    scenario_record: Scenario | None = None
    #: The variant (``--variants``), or "" beside the thesis's tables.
    variant: str = ""
    #: The head-to-head figures (:data:`cosim.compare.figures.FIGURES`) of a variant's row.
    figures: dict[str, Value] | None = None
    #: ``done``, the UAVs' other end states, or ``not flown``.
    flight_status: str = ""

    @property
    def label(self) -> str:
        """``planner`` or ``planner (variant)``."""
        return f"{self.planner} ({self.variant})" if self.variant else self.planner

    @property
    def reproduced(self) -> bool | None:
        if self.thesis_cost_m is None or self.cost_m is None:
            return None
        lo, hi = self.cost_range_m or (self.cost_m, self.cost_m)
        # A cost among equal optima reproduces the thesis when the range reaches its value.
        return lo - REPRODUCED_TOLERANCE_M <= self.thesis_cost_m <= hi + REPRODUCED_TOLERANCE_M

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "scenario": self.scenario, "planner": self.planner, "status": self.status,
            "cost_m": None if self.cost_m is None else round(self.cost_m, 3),
            "solve_s": None if self.solve_s is None else round(self.solve_s, 6),
            "objective": None if self.objective is None else round(self.objective, 6),
            "thesis_cost_m": self.thesis_cost_m, "thesis_time_s": self.thesis_time_s,
            "cost_diff_m": None if self.cost_m is None or self.thesis_cost_m is None
            else round(self.cost_m - self.thesis_cost_m, 3),
            "reproduced": self.reproduced,
        }
        if self.variant:
            out["variant"] = self.variant
            out["figures"] = self.figures
            out["flight_status"] = self.flight_status
        if self.reason:
            out["reason"] = self.reason
        if self.cost_range_m is not None:
            out["cost_range_m"] = [round(self.cost_range_m[0], 3), round(self.cost_range_m[1], 3)]
        if self.flown is not None:
            out["flown"] = self.flown.to_json()
        return out


def _timed_plan(scenario: Scenario, planner: str, repeats: int) -> Plan:
    """The plan, with ``solve_s`` replaced by the median over ``repeats`` solves."""
    from dataclasses import replace

    plans = [make_plan(scenario, planner) for _ in range(max(1, repeats))]
    return replace(plans[0], solve_s=statistics.median(p.solve_s for p in plans))


def _fly(scenario: Scenario, planner: str, plan: Plan, nfz_policy: str,
         out_dir: Path | None, overrides: Sequence[Override]) -> tuple[FlownSummary, Any]:
    from cosim.sim.options import FlyOptions
    from cosim.sim.run import fly

    text = (effective_text(scenario.source.read_text(encoding="utf-8"), str(scenario.source), overrides)
            if scenario.source else "")
    result = fly(scenario, planner, options=FlyOptions(nfz_policy=nfz_policy), log_dir=out_dir,
                 scenario_text=text, plan=plan)
    u = list(result.uavs.values())
    times = [tp.time_s for r in u for tp in r.metrics.targets.values()]
    misses = [tp.miss_m for r in u for tp in r.metrics.targets.values()]
    return FlownSummary(
        statuses={r.uav_id: r.status for r in u},
        flown_m=sum(r.metrics.flown_m for r in u),
        xtrack_max_m=max(r.metrics.xtrack_max_m for r in u),
        xtrack_mean_m=statistics.fmean(r.metrics.xtrack_mean_m for r in u),
        nfz_incursions=sum(r.metrics.nfz_incursions for r in u),
        nfz_depth_max_m=max(r.metrics.nfz_depth_max_m for r in u),
        threat_time_s=sum(r.metrics.threat_time_s for r in u),
        p_kill_max=max(r.metrics.p_kill for r in u),
        complete_s=max(times) if times else None,
        target_miss_max_m=max(misses) if misses else float("nan"),
    ), result


def _row(sc: Scenario, planner: str, variant: str, overrides: Sequence[Override], *, fly: bool, repeats: int,
         nfz_policy: str, out_dir: Path | None) -> ComparisonRow:
    from cosim.compare.optima import equal_optima_cost_range

    thesis = ((None, None) if variant else (thesis_cost_m(sc.name, planner), thesis_time_s(sc.name, planner)))
    try:
        plan = _timed_plan(sc, planner, repeats)
    except NoPlanError as exc:
        return ComparisonRow(sc.name, planner, "no plan", None, None, None, *thesis, reason=str(exc),
                             scenario_record=sc, variant=variant,
                             figures=figures({}, None) if variant else None, flight_status="no plan")
    # The span of equal optima belongs to Table 3 (the thesis's combined costs are one pick among them).
    cost_range = equal_optima_cost_range(sc) if planner == "combined" and not variant else None
    flown, flight = _fly(sc, planner, plan, nfz_policy, out_dir, overrides) if fly else (None, None)
    flight_json = flight.to_json()["flight"] if flight is not None else None
    return ComparisonRow(sc.name, planner, plan.status, plan.cost_m, plan.solve_s, plan.objective, *thesis,
                         cost_range_m=cost_range, flown=flown, plan=plan, flight=flight, scenario_record=sc,
                         variant=variant, figures=figures(plan.to_json(), flight_json) if variant else None,
                         flight_status=statuses(flight_json))


def _load(path: str | Path, variant: str, overrides: tuple[Override, ...]
          ) -> tuple[Scenario, str, tuple[Override, ...]]:
    """The scenario under ``variant`` ("": the thesis's settings) and the user's ``overrides``,
    with the overrides applied; the variant's envelope values are those of its aircraft."""
    name = variant or THESIS
    sc = load_scenario(path, overrides=variant_overrides(name) + overrides)
    full = variant_overrides(name, sc.aircraft_dir) + overrides
    if len(full) > len(overrides) + len(variant_overrides(name)):
        sc = load_scenario(path, overrides=full)
    return sc, variant, full


def compare_scenarios(paths: Sequence[str | Path], *, fly: bool = False, repeats: int = 5,
                      nfz_policy: str = "fly-through", out_dir: Path | None = None,
                      on_progress: Callable[[str], None] | None = None, variants: Sequence[str] = (),
                      overrides: Sequence[Override] = ()) -> list[ComparisonRow]:
    """Plan each scenario with both planners (and fly the plans with ``fly``).

    Parameters
    ----------
    paths : scenario files
    fly : bool
        Also fly each plan in JSBSim and measure it.
    repeats : int
        Planning repeats; the reported time is their median.
    nfz_policy : str
        Flights fly through no-fly zones by default so that incursions are measured whole.
    out_dir : Path, optional
        Record each flight's MCAP log here.
    variants : names in :data:`cosim.compare.variants.VARIANTS`
        Without: the thesis's settings, rows beside Tables 3 and 4. With: each planner under
        each variant, rows with the head-to-head figures.
    overrides : ``--set`` overrides, applied to every scenario after the variant's.
    """
    # All input errors before any work.
    loaded = [_load(p, v, tuple(overrides)) for p in paths for v in (variants or ("",))]
    rows: list[ComparisonRow] = []
    for sc, variant, ov in loaded:
        for planner in PLANNERS:
            if on_progress:
                on_progress(f"{sc.name}: {planner}" + (f" ({variant})" if variant else ""))
            rows.append(_row(sc, planner, variant, ov, fly=fly, repeats=repeats, nfz_policy=nfz_policy,
                             out_dir=out_dir))
    return rows
