"""``cosim bench``: speed and memory targets, measured side by side on this machine."""

from __future__ import annotations

import argparse

from cosim.errors import EXIT_OK


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("bench", help="run the benchmarks and check their targets",
                       description="Run the benchmarks (planners, flight loop, recorder, sweep) "
                                   "and report each target as met or not.")
    p.add_argument("--json", action="store_true", help="print the results as JSON")
    p.add_argument("--quick", action="store_true", help="fewer repeats (noisier)")
    p.add_argument("--only", action="append", metavar="NAME",
                   help="run only this benchmark (repeatable)")
    return p


def run(args: argparse.Namespace) -> int:
    from cosim.bench import format_results, run_benchmarks
    from cosim.cli._common import print_json

    results = run_benchmarks(quick=args.quick, only=args.only)
    if args.json:
        print_json({"benchmarks": results})
    else:
        print(format_results(results))
    return EXIT_OK
