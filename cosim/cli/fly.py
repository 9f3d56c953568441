"""``cosim fly``: plan, fly in JSBSim, measure and record a scenario"""

from __future__ import annotations

import argparse

from cosim.errors import NotBuiltError


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("fly", help="plan, fly in JSBSim, measure and record a scenario", description="plan, fly in JSBSim, measure and record a scenario")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--planner", required=True, choices=("decoupled", "combined"))
    p.add_argument("--json", action="store_true")
    p.add_argument("--out", metavar="DIR", default="logs")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--no-record", action="store_true")
    return p


def run(args: argparse.Namespace) -> int:
    raise NotBuiltError("'cosim fly' is not built yet (the co-simulation loop, issue 6)")
