"""``cosim sweep SCENARIO --runs N``: Monte Carlo over seeds, locally or on a Dask cluster."""

from __future__ import annotations

import argparse
import datetime as _dt
import sys
from pathlib import Path

from cosim.cli._common import (
    PLANNER_CHOICES,
    ProgressLine,
    add_set_option,
    nonneg_float,
    positive_int,
    print_json,
    seed_int,
)


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("sweep", help="Monte Carlo sweep of a scenario over seeds",
                       description="Fly many seeded runs of a scenario (random mission events, optional "
                                   "perturbations) on a local process pool or an existing Dask cluster.")
    p.add_argument("scenario", metavar="SCENARIO", help="scenario YAML file")
    p.add_argument("--runs", type=positive_int, required=True, help="number of runs")
    p.add_argument("--planner", choices=PLANNER_CHOICES + ("both",), default="decoupled",
                   help="planner, or both (default decoupled)")
    p.add_argument("--workers", type=positive_int, help="local worker processes (default: CPU count)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="Dask scheduler address (tcp://host:8786)")
    p.add_argument("--seed", type=seed_int, default=0, help="base seed (default 0)")
    p.add_argument("--perturb-position", type=nonneg_float, default=0.0, metavar="M",
                   help="std. dev. of start positions, m")
    p.add_argument("--perturb-heading", type=nonneg_float, default=0.0, metavar="DEG",
                   help="std. dev. of initial courses, deg")
    p.add_argument("--wind", type=nonneg_float, default=0.0, metavar="MPS",
                   help="random steady wind up to this speed, m/s")
    p.add_argument("--out", metavar="FILE.jsonl",
                   help="per-run rows (default logs/<scenario>-<planner>-sweep-<UTC>.jsonl)")
    p.add_argument("--csv", metavar="FILE.csv", help="also write the per-run rows as CSV")
    p.add_argument("--resume", action="store_true", help="continue the sweep in --out")
    p.add_argument("--json", action="store_true", help="print the aggregate as JSON")
    add_set_option(p)
    return p


def _bar(done: int, total: int) -> None:
    """The progress bar, rewritten in place: only at a terminal, as fly's progress line (in a
    file or pipe each run left a carriage-returned copy of it)."""
    width = 30
    filled = int(width * done / max(total, 1))
    sys.stderr.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {done}/{total} runs")
    if done >= total:
        sys.stderr.write("\n")
    sys.stderr.flush()


def _out_path(args: argparse.Namespace, planner: str, n_planners: int, name: str, stamp: str) -> Path:
    if args.out:
        return Path(args.out) if n_planners == 1 else Path(args.out).with_suffix(f".{planner}.jsonl")
    return Path("logs") / f"{name}-{planner}-sweep-{stamp}.jsonl"


def _csv_path(args: argparse.Namespace, planner: str, n_planners: int) -> Path:
    """The ``--csv`` file of ``planner``, checked before any run: it holds every row of the
    sweep, so it is rewritten only with ``--resume`` (as ``--out`` is continued only then)."""
    from cosim.errors import InputError

    csv = Path(args.csv) if n_planners == 1 else Path(args.csv).with_suffix(f".{planner}.csv")
    if csv.is_dir():
        raise InputError("--csv", "", f"{csv}: is a folder")
    if csv.exists() and not args.resume:
        raise InputError("--csv", "", f"{csv}: exists; pass --resume to rewrite it with the resumed sweep, "
                                      "or another --csv")
    return csv


def run(args: argparse.Namespace) -> int:
    from cosim.errors import EXIT_OK, InputError
    from cosim.scenario.load import load_scenario_and_text
    from cosim.sweep import Perturbation, run_sweep
    from cosim.sweep.report import format_sweep, write_csv

    # Bad input fails here, before any worker starts; the text read is every run's (read once).
    scenario, text = load_scenario_and_text(args.scenario, overrides=args.overrides)
    if args.resume and not args.out:
        raise InputError("--resume", "", "needs --out FILE.jsonl naming the sweep to continue")
    planners = PLANNER_CHOICES if args.planner == "both" else (args.planner,)
    pert = Perturbation(position_m=args.perturb_position, heading_deg=args.perturb_heading, wind_mps=args.wind)
    stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    outs = {p: _out_path(args, p, len(planners), scenario.name, stamp) for p in planners}
    csvs = {p: _csv_path(args, p, len(planners)) for p in planners} if args.csv else {}
    results = {}
    for planner in planners:
        res = run_sweep(args.scenario, planner=planner, runs=args.runs, seed=args.seed, perturbation=pert,
                        workers=args.workers, scheduler=args.scheduler, out_path=outs[planner], resume=args.resume,
                        overrides=tuple(args.overrides), loaded=(scenario, text),
                        on_row=_bar if not args.json and ProgressLine.wanted() else None)
        if planner in csvs:
            write_csv(res.rows, csvs[planner])
        results[planner] = res
    if args.json:
        print_json({"scenario": scenario.name, "sweeps": {k: v.to_json() for k, v in results.items()}})
    else:
        for planner, res in results.items():
            print(format_sweep(scenario.name, planner, res))
    return EXIT_OK
