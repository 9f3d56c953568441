"""``cosim envelope AIRCRAFT``: measure an aircraft's envelope in JSBSim and write envelope.yaml."""

from __future__ import annotations

import argparse
from pathlib import Path


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("envelope", help="measure an aircraft's envelope in JSBSim and write envelope.yaml", description="measure an aircraft's envelope in JSBSim and write envelope.yaml (regenerated from the model, never typed in).")
    p.add_argument("aircraft", metavar="AIRCRAFT", help="aircraft name (a folder under aircraft/) or a folder path")
    return p


def run(args: argparse.Namespace) -> int:
    from cosim.errors import InputError
    from cosim.scenario.aircraft_path import find_aircraft
    from cosim.flight.envelope import main

    folder = Path(args.aircraft)
    if not (folder / f"{folder.name}.xml").is_file():
        found = find_aircraft(args.aircraft)
        if found is None:
            raise InputError(args.aircraft, "aircraft", f"no aircraft folder '{args.aircraft}' under aircraft/")
        folder = found
    return main([str(folder)])
