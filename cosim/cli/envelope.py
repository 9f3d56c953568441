"""``cosim envelope``: measure an aircraft's flight envelope"""

from __future__ import annotations

import argparse

from cosim.errors import NotBuiltError


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("envelope", help="measure an aircraft's envelope in JSBSim and write envelope.yaml", description="measure an aircraft's envelope in JSBSim and write envelope.yaml")
    p.add_argument("aircraft", metavar="AIRCRAFT")
    return p


def run(args: argparse.Namespace) -> int:
    raise NotBuiltError("'cosim envelope' is not built yet (the flight layer, issue 5)")
