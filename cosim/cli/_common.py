"""Helpers shared by the subcommands: output and argument types."""

from __future__ import annotations

import json
import sys
from typing import Any

PLANNER_CHOICES = ("decoupled", "combined")


def print_json(obj: Any) -> None:
    """Contract JSON on stdout: no NaN (it is not JSON)."""
    sys.stdout.write(json.dumps(obj, allow_nan=False, indent=None) + "\n")


def warn(msg: str) -> None:
    print(f"warning: {msg}", file=sys.stderr)


def progress(msg: str) -> None:
    print(msg, file=sys.stderr)


def positive_int(text: str) -> int:
    """argparse type: a whole number of at least 1."""
    import argparse

    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {v}")
    return v


def nonneg_float(text: str) -> float:
    import argparse
    import math

    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(v) or v < 0:
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text}")
    return v


def run_aircraft_tool(aircraft: str, main) -> int:  # noqa: ANN001 - a module's main(argv)
    """Resolve an aircraft argument (name or folder) and run a flight tool's ``main`` on it."""
    from cosim.errors import InputError
    from cosim.scenario.aircraft_path import missing_aircraft_message, resolve_aircraft

    folder = resolve_aircraft(aircraft)
    if folder is None:
        raise InputError(aircraft, "aircraft", missing_aircraft_message(aircraft))
    return main([str(folder)])
