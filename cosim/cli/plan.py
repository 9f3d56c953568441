"""``cosim plan SCENARIO --planner P``: plan only, print the plan."""

from __future__ import annotations

import argparse
from pathlib import Path

from cosim.cli._common import (
    PLANNER_CHOICES,
    PLOT_SUFFIXES,
    add_set_option,
    claimed_output,
    print_json,
    require_plotting,
)
from cosim.errors import EXIT_OK, InputError


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("plan", help="plan a scenario and print the plan",
                       description="Plan a scenario with one planner and print the plan.")
    p.add_argument("scenario", metavar="SCENARIO", help="scenario YAML file")
    p.add_argument("--planner", required=True, choices=PLANNER_CHOICES)
    p.add_argument("--json", action="store_true", help="print the contract's JSON object only")
    p.add_argument("--plot", metavar="FILE.png", help="draw field, zones, roadmap and paths to a PNG "
                                                     "(or .pdf, .svg); the folder must exist")
    p.add_argument("--force", action="store_true", help="overwrite an existing --plot file")
    add_set_option(p)
    return p


def run(args: argparse.Namespace) -> int:
    from cosim import api

    scenario = api.load_scenario(Path(args.scenario), overrides=args.overrides)
    # Checked (and the file claimed) before planning: a bad --plot fails in no time.
    if args.plot:
        require_plotting()
    with claimed_output(args.plot, "--plot", force=args.force, suffixes=PLOT_SUFFIXES) as png:
        plan = api.plan(scenario, args.planner)
        if png is not None:
            _plot(scenario, plan, png)
    if args.json:
        print_json(plan.to_json())
    else:
        print(format_plan(plan))
    return EXIT_OK


def _plot(scenario, plan, png: Path) -> None:  # noqa: ANN001 - a Scenario and a Plan
    from cosim.viz.plan_plot import plot_plan

    try:
        plot_plan(scenario, plan, png)
    except OSError as exc:
        raise InputError("--plot", "", f"{png}: cannot be written ({exc.strerror or exc})") from None


def format_plan(plan) -> str:  # noqa: ANN001 - a Plan
    lines = [f"{plan.scenario}: {plan.planner} planner, {plan.status}, "
             f"solve {plan.solve_s * 1000:.1f} ms, mission cost {plan.cost_m:.1f} m"
             + (f", objective {plan.objective:.4g}" if plan.objective is not None else "")
             + (f", gap {plan.gap:.2%}" if plan.gap else "")]
    for uid, u in plan.uavs.items():
        tg = " -> ".join(u.targets) if u.targets else "(no target)"
        lines.append(f"  {uid:<8} {tg:<24} {u.length_m:8.1f} m  {len(u.waypoints_m)} waypoints")
        lines.extend(f"    note: {n}" for n in u.notes)
    lines.extend(f"  note: {n}" for n in plan.notes)
    return "\n".join(lines)
