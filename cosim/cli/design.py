"""``cosim design AIRCRAFT``: design the autopilot gains with python-control and write autopilot.yaml."""

from __future__ import annotations

import argparse

from cosim.cli._common import run_aircraft_tool


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("design", help="design the autopilot gains with python-control and write autopilot.yaml",
                       description="design the autopilot gains with python-control and write autopilot.yaml (regenerated from the model, never typed in).")
    p.add_argument("aircraft", metavar="AIRCRAFT", help="aircraft name (a folder under aircraft/) or a folder path")
    return p


def run(args: argparse.Namespace) -> int:
    from cosim.flight.design import main

    return run_aircraft_tool(args.aircraft, main)
