"""``cosim compare``: both planners on several scenarios, the thesis's tables"""

from __future__ import annotations

import argparse

from cosim.errors import NotBuiltError


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("compare", help="compare both planners on scenarios, with the thesis's tables", description="compare both planners on scenarios, with the thesis's tables")
    p.add_argument("scenarios", metavar="SCENARIO", nargs="+")
    p.add_argument("--fly", action="store_true")
    p.add_argument("--json", action="store_true")
    return p


def run(args: argparse.Namespace) -> int:
    raise NotBuiltError("'cosim compare' is not built yet (issue 8)")
