"""One flyability case: plan a scenario, check the plans, fly them, compare with the golden file.

A case is one (scenario file, planner). :func:`run_case` plans and flies it through
:class:`cosim.sim.loop.CoSimulation` with no recorder and :data:`SUITE_OPTIONS`, checks every
plan flown (the first and each replan) with :mod:`cosim.testing.checks`, and compares the
measured quantities with the case's golden file. :func:`failures` says what is wrong, as
JSBSim-check-case-style tables.

The suite flies with ``nfz_policy="fly-through"``: a UAV that enters a zone flies on, so an
incursion is measured whole (entries, time, depth) and the rest of the flight still counts,
instead of the flight ending at the first contact.

A suite override (``overrides.yaml`` in the golden folder) changes what the suite flies for
one case, in the open: its ``why`` is written into the golden file and shown on failure::

    m1-combined:
      why: "replans by the decoupled planner: ..."
      scenario: {mission: {replan_planner: decoupled}}     # merged into the scenario file
      not_reproducible: "..."   # optional: the golden comparison is expected to fail (xfail)
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Mapping

import yaml

from cosim.errors import ScenarioError
from cosim.flight.envelope import load_envelope
from cosim.planners.plan import Plan
from cosim.record.null import NullRecorder
from cosim.scenario.load import load_scenario, parse_scenario
from cosim.scenario.model import Scenario
from cosim.sim.loop import CoSimulation
from cosim.sim.options import FlyOptions
from cosim.sim.result import FlightResult
from cosim.testing.checks import PlanIssue, check_key, check_plan_envelope, format_issues, issue_counts
from cosim.testing.golden import (
    REGENERATE,
    Moved,
    compare,
    format_table,
    golden_values,
    merge_for_update,
    read_golden,
    write_golden,
)

#: The planners every scenario is flown with.
PLANNERS = ("decoupled", "combined")

#: How the suite flies: incursions measured whole (see the module docstring), seed 0 for the
#: dynamic missions' random draws.
SUITE_OPTIONS = FlyOptions(nfz_policy="fly-through", seed=0)

#: Suite overrides, in the golden folder.
OVERRIDES_FILE = "overrides.yaml"


@dataclass(frozen=True)
class Override:
    """What the suite flies differently from a scenario file for one case, and why.

    Attributes
    ----------
    why : str
        The reason, written into the golden file and shown on failure.
    scenario : mapping
        Scenario-file keys merged (recursively) into the file before it is validated.
    not_reproducible : str
        Non-empty: the case's outcome is known not to repeat from run to run (why); the
        golden comparison is then expected to fail and no golden file is written.
    """

    why: str
    scenario: Mapping[str, Any] = field(default_factory=dict)
    not_reproducible: str = ""


def load_overrides(path: Path) -> dict[str, Override]:
    """Read an overrides file (case id -> :class:`Override`); none when the file is absent.

    Raises
    ------
    ScenarioError
        If the file is not a mapping of case ids to ``why``/``scenario``/``not_reproducible``.
    """
    path = Path(path)
    if not path.is_file():
        return {}
    doc = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    if not isinstance(doc, dict):
        raise ScenarioError(str(path), "", "must map case ids (e.g. m1-combined) to overrides")
    out = {}
    for case_id, o in doc.items():
        if not isinstance(o, dict) or not isinstance(o.get("why"), str) or \
                set(o) - {"why", "scenario", "not_reproducible"}:
            raise ScenarioError(str(path), str(case_id),
                                "needs a string 'why' and only 'scenario' and 'not_reproducible' besides")
        out[str(case_id)] = Override(o["why"], o.get("scenario") or {}, o.get("not_reproducible") or "")
    return out


@dataclass(frozen=True)
class Case:
    """One (scenario file, planner) of the suite and where its golden file lives."""

    scenario_path: Path
    planner: str
    golden_dir: Path
    override: Override | None = None
    #: The command that regenerates this case's golden file (shown when it is missing or moved).
    regenerate: str = REGENERATE

    @property
    def id(self) -> str:
        return f"{self.scenario_path.stem}-{self.planner}"

    @property
    def golden_path(self) -> Path:
        return self.golden_dir / f"{self.id}.json"

    def scenario(self) -> Scenario:
        """The scenario as the suite flies it: the file, with the case's override merged in."""
        if self.override is None or not self.override.scenario:
            return load_scenario(self.scenario_path)
        data = yaml.safe_load(self.scenario_path.read_text(encoding="utf-8"))
        merged = _merge(data, self.override.scenario)
        path = self.scenario_path.resolve()
        return parse_scenario(yaml.safe_dump(merged, sort_keys=False),
                              source=f"{self.scenario_path} (+ suite override {self.id})",
                              default_name=path.stem, base_dir=path.parent, file_path=path)


def _merge(base: Any, extra: Any) -> Any:
    if isinstance(base, dict) and isinstance(extra, Mapping):
        out = dict(base)
        for k, v in extra.items():
            out[k] = _merge(base.get(k), v)
        return out
    return extra


@dataclass(frozen=True)
class CaseResult:
    """What one case measured and how it compares with its golden file.

    Attributes
    ----------
    case : Case
    values : dict
        The golden quantities measured now (flight, plan and pre-flight issue counts).
    issues : tuple of PlanIssue
        Pre-flight issues of every plan flown.
    golden : dict or None
        The golden file's values; ``None`` when there is no golden file.
    rows : tuple of Moved
        The comparison (empty without a golden file).
    flight : FlightResult
    """

    case: Case
    values: dict[str, Any]
    issues: tuple[PlanIssue, ...]
    golden: dict[str, Any] | None
    rows: tuple[Moved, ...]
    flight: FlightResult

    @property
    def moved(self) -> list[Moved]:
        return [r for r in self.rows if not r.ok]


def fly_checked(scenario: Scenario, planner: str, *, options: FlyOptions = SUITE_OPTIONS,
                plan: Plan | None = None) -> tuple[FlightResult, list[PlanIssue], dict[str, Any]]:
    """Plan (unless ``plan`` is given), fly and check every plan flown.

    Returns
    -------
    result : FlightResult
    issues : list of PlanIssue
        Of the first plan and of every replan, each against the zones known when it was made.
    values : dict
        The golden quantities of the flight plus the issue counts per UAV and check.
    """
    sim = CoSimulation(scenario, planner, options=options, recorder=NullRecorder(), plan=plan)
    result = sim.run()
    # The flight has launched, so the folder was resolved (CoSimulation refuses a scenario without one).
    assert scenario.aircraft_dir is not None
    envelope = load_envelope(scenario.aircraft_dir)
    issues: list[PlanIssue] = []
    for t_s, p in sim.plans:
        world = replace(scenario, nfz=tuple(z for z in scenario.nfz if z.appears_s <= t_s))
        issues += check_plan_envelope(p, world, envelope, plan_s=t_s)
    values = golden_values(result.to_json())
    values.update(issue_counts(issues, [u.id for u in scenario.uavs]))
    return result, issues, values


def run_case(case: Case, *, options: FlyOptions = SUITE_OPTIONS, plan: Plan | None = None) -> CaseResult:
    """Plan, check, fly and compare one case with its golden file.

    Parameters
    ----------
    case : Case
    options : FlyOptions
        How to fly (default :data:`SUITE_OPTIONS`; e.g. other autopilot gains).
    plan : Plan, optional
        Fly this plan instead of planning (a plan under test).
    """
    result, issues, values = fly_checked(case.scenario(), case.planner, options=options, plan=plan)
    golden = read_golden(case.golden_path) if case.golden_path.is_file() else None
    rows = tuple(compare(golden, values)) if golden is not None else ()
    return CaseResult(case, values, tuple(issues), golden, rows, result)


def hard_failures(r: CaseResult) -> list[str]:
    """What is wrong whatever the golden file says.

    - A decoupled plan must have no pre-flight issue: the planner fillets every corner at
      the turn radius, keeps out of the inflated zones and ends its paths on the targets.
    - No aircraft may leave its flight envelope (``diverged``).
    """
    out = []
    if r.case.planner == "decoupled" and r.issues:
        out.append(format_issues(f"{r.case.id}: decoupled plans must have no pre-flight issue", list(r.issues)))
    diverged = {k: u.reason for k, u in r.flight.uavs.items() if u.status == "diverged"}
    if diverged:
        out.append(f"{r.case.id}: the flight model left its envelope: "
                   + "; ".join(f"{k}: {why}" for k, why in diverged.items()))
    return out


def golden_failures(r: CaseResult) -> list[str]:
    """What moved beyond tolerance against the golden file, with the new pre-flight issues."""
    c = r.case
    if r.golden is None:
        return [f"{c.id}: no golden file {_shown(c.golden_path)}; write it with: {c.regenerate}"]
    if not r.moved:
        return []
    out = [format_table(f"{c.id} against {_shown(c.golden_path)}", list(r.rows), only_failures=True)]
    # A count that grew means new issues: list them, with where, for the UAVs and checks that grew.
    grew = {m.name for m in r.moved if m.name.startswith("preflight.")
            and (not isinstance(m.golden, int) or not isinstance(m.now, int) or m.now > m.golden)}
    new = [i for i in r.issues if check_key(i.uav_id, i.check) in grew]
    if new:
        out.append(format_issues(f"{c.id}: pre-flight issues of the checks whose count grew", new))
    if c.override is not None:
        out.append(f"(suite override for {c.id}: {c.override.why})")
    out.append(f"If the change is intended, regenerate the golden files: {c.regenerate}")
    return out


def update_golden(r: CaseResult) -> bool:
    """Rewrite the case's golden file with what moved; True when the file changed.

    Quantities within tolerance keep their golden value (:func:`merge_for_update`), so the
    diff shows only what moved.
    """
    c = r.case
    return write_golden(c.golden_path, merge_for_update(r.golden, r.values), scenario=c.scenario_path.stem,
                        planner=c.planner, regenerate=c.regenerate, note=c.override.why if c.override else "")


def _shown(path: Path) -> str:
    """A path as the user typed it: relative to the working folder when inside it."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)
