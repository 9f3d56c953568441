"""``cosim design AIRCRAFT``: design the autopilot gains with python-control and write autopilot.yaml."""

from __future__ import annotations

import argparse
import math


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("design", help="design the autopilot gains with python-control and write autopilot.yaml",
                       description="design the autopilot gains with python-control and write autopilot.yaml "
                                   "(regenerated from the model, never typed in).")
    p.add_argument("aircraft", metavar="AIRCRAFT", help="aircraft name (a folder under aircraft/) or a folder path")
    return p


def run(args: argparse.Namespace) -> int:
    """Regenerate ``autopilot.yaml`` and print each loop's margins."""
    from cosim.flight.autopilot import dump_gains
    from cosim.flight.design import design
    from cosim.scenario.aircraft_path import aircraft_folder

    folder = aircraft_folder(args.aircraft)
    d = design(folder)
    path = dump_gains(folder, d.gains, d.report())
    print(f"{folder.name}: trim at {d.trim.airspeed_mps:.2f} m/s: alpha "
          f"{math.degrees(d.trim.alpha_rad):.2f} deg, elevator "
          f"{math.degrees(d.trim.elevator_rad):.2f} deg, throttle {d.trim.throttle:.3f}")
    print(f"{'loop':10s} {'GM dB':>8s} {'PM deg':>8s} {'wc rad/s':>9s} {'BW rad/s':>9s} "
          f"{'rise s':>7s} {'over %':>7s}")
    for r in d.loops.values():
        print(f"{r.name:10s} {r.gm_db:8.1f} {r.pm_deg:8.1f} {r.wc_rps:9.2f} "
              f"{r.bandwidth_rps:9.2f} {r.rise_s:7.3f} {r.overshoot_pct:7.1f} "
              f"{'stable' if r.stable else 'UNSTABLE'}")
    print(f"bank limit {math.degrees(d.gains.bank_limit_rad):.1f} deg; wrote {path}")
    return 0
