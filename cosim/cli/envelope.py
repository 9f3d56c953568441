"""``cosim envelope AIRCRAFT``: measure an aircraft's envelope in JSBSim and write envelope.yaml."""

from __future__ import annotations

import argparse


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("envelope", help="measure an aircraft's envelope in JSBSim and write envelope.yaml",
                       description="measure an aircraft's envelope in JSBSim and write envelope.yaml "
                                   "(regenerated from the model, never typed in).")
    p.add_argument("aircraft", metavar="AIRCRAFT", help="aircraft name (a folder under aircraft/) or a folder path")
    return p


def run(args: argparse.Namespace) -> int:
    """Measure and write ``envelope.yaml``; print the turn table."""
    from cosim.flight.measure import write_envelope
    from cosim.scenario.aircraft_path import ENVELOPE_FILE, aircraft_folder

    folder = aircraft_folder(args.aircraft)
    doc = write_envelope(folder)
    print(f"{folder.name}: level flight {doc['min_speed_mps']:.1f}-{doc['max_speed_mps']:.1f} "
          f"m/s, climb {doc['climb_mps']:.2f} m/s at {doc['cruise_mps']:.2f} m/s")
    print(f"{'bank deg':>8s} {'radius m':>9s} {'formula m':>9s} {'alt dev m':>9s} "
          f"{'spd dev':>8s} held")
    for t in doc["turn_table"]:
        if "radius_m" in t:
            print(f"{t['bank_deg']:8.1f} {t['radius_m']:9.2f} {t['formula_radius_m']:9.2f} "
                  f"{t['altitude_dev_m']:9.2f} {t['airspeed_dev_mps']:8.2f} {t['held']}")
        else:
            print(f"{t['bank_deg']:8.1f} diverged: {t['reason']}")
    print(f"bank limit {doc['bank_limit_deg']:.1f} deg, min turn radius "
          f"{doc['min_turn_radius_m']:.2f} m; wrote {folder / ENVELOPE_FILE}")
    return 0
