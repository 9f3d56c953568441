"""``cosim design``: design an aircraft's autopilot gains"""

from __future__ import annotations

import argparse

from cosim.errors import NotBuiltError


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("design", help="design the autopilot gains with python-control and write autopilot.yaml", description="design the autopilot gains with python-control and write autopilot.yaml")
    p.add_argument("aircraft", metavar="AIRCRAFT")
    return p


def run(args: argparse.Namespace) -> int:
    raise NotBuiltError("'cosim design' is not built yet (the flight layer, issue 5)")
