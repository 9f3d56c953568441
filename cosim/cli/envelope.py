"""``cosim envelope AIRCRAFT``: measure an aircraft's envelope in JSBSim and write envelope.yaml."""

from __future__ import annotations

import argparse

from cosim.cli._common import run_aircraft_tool


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("envelope", help="measure an aircraft's envelope in JSBSim and write envelope.yaml",
                       description="measure an aircraft's envelope in JSBSim and write envelope.yaml (regenerated from the model, never typed in).")
    p.add_argument("aircraft", metavar="AIRCRAFT", help="aircraft name (a folder under aircraft/) or a folder path")
    return p


def run(args: argparse.Namespace) -> int:
    from cosim.flight.envelope import main

    return run_aircraft_tool(args.aircraft, main)
