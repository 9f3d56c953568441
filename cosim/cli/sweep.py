"""``cosim sweep``: Monte Carlo runs over seeds"""

from __future__ import annotations

import argparse

from cosim.errors import NotBuiltError


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("sweep", help="Monte Carlo sweep of a scenario over seeds", description="Monte Carlo sweep of a scenario over seeds")
    p.add_argument("scenario", metavar="SCENARIO")
    p.add_argument("--runs", type=int, required=True)
    p.add_argument("--workers", type=int)
    p.add_argument("--scheduler", metavar="ADDRESS")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--json", action="store_true")
    return p


def run(args: argparse.Namespace) -> int:
    raise NotBuiltError("'cosim sweep' is not built yet (issue 8)")
