"""``cosim fly SCENARIO --planner P``: plan, fly in JSBSim, measure, record, print."""

from __future__ import annotations

import argparse
from pathlib import Path

from cosim.cli._common import PLANNER_CHOICES, print_json, progress
from cosim.errors import InputError


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("fly", help="plan, fly in JSBSim, measure and record a scenario",
                       description="Plan a scenario, fly every UAV in JSBSim through the guidance "
                                   "and autopilot, measure plan against flight and record an MCAP log.")
    p.add_argument("scenario", metavar="SCENARIO", help="scenario YAML file")
    p.add_argument("--planner", required=True, choices=PLANNER_CHOICES)
    p.add_argument("--json", action="store_true", help="print only the contract's JSON on stdout")
    p.add_argument("--out", metavar="DIR", default="logs", help="folder of the MCAP log (default: logs/)")
    p.add_argument("--seed", type=int, default=0, help="seed of every random draw (default 0)")
    p.add_argument("--no-record", action="store_true", help="do not write an MCAP log")
    p.add_argument("--wind", metavar="E,N", help="steady wind, m/s east and north (e.g. 2,-1)")
    p.add_argument("--turbulence", choices=("light", "moderate", "severe"), help="add turbulence")
    p.add_argument("--nfz-policy", choices=("crash", "fly-through"), default="crash",
                   help="a UAV entering a true no-fly zone crashes (default) or flies on, measured")
    p.add_argument("--after", choices=("stop", "loiter", "return"),
                   help="after the last target: stop, loiter, or return to base "
                        "(default: the scenario's mission.after, else stop)")
    p.add_argument("--rate-hz", type=float, help="JSBSim step rate (default: the aircraft's)")
    p.add_argument("--pose-rate-hz", type=float, default=20.0, help="recorded pose rate (default 20)")
    p.add_argument("--time-limit", type=float, metavar="S", help="simulated-time limit, s")
    return p


def _wind(args: argparse.Namespace):  # noqa: ANN202
    from cosim.flight.wind import Wind

    if args.wind is None and args.turbulence is None:
        return None
    east = north = 0.0
    if args.wind is not None:
        try:
            east, north = (float(v) for v in args.wind.split(","))
        except ValueError:
            raise InputError("--wind", "", f"must be E,N in m/s, got {args.wind!r}") from None
    return Wind(east_mps=east, north_mps=north, turbulence=args.turbulence)


def run(args: argparse.Namespace) -> int:
    from cosim.scenario import load_scenario
    from cosim.sim.options import FlyOptions
    from cosim.sim.run import fly, log_path

    scenario = load_scenario(args.scenario)
    for name in ("rate_hz", "pose_rate_hz", "time_limit"):
        v = getattr(args, name)
        if v is not None and not v > 0:
            raise InputError(f"--{name.replace('_', '-')}", "", f"must be positive, got {v}")
    options = FlyOptions(rate_hz=args.rate_hz, pose_rate_hz=args.pose_rate_hz, time_limit_s=args.time_limit,
                         nfz_policy=args.nfz_policy, after=args.after, wind=_wind(args), seed=args.seed)
    mcap = None
    if not args.no_record:
        out = Path(args.out)
        try:
            out.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError("--out", "", f"cannot create {out}: {exc.strerror}") from None
        mcap = log_path(out, scenario.name, args.planner)
    result = fly(scenario, args.planner, options=options, mcap_path=mcap,
                 scenario_text=Path(args.scenario).read_text(encoding="utf-8"),
                 on_progress=None if args.json else progress)
    if args.json:
        print_json(result.to_json())
    else:
        from cosim.sim.summary import format_result

        print(format_result(result))
    return 0 if result.status == "complete" else 1
