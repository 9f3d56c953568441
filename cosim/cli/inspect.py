"""``cosim inspect``: print a recorded run's summary"""

from __future__ import annotations

import argparse

from cosim.errors import NotBuiltError


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("inspect", help="print the summary of a recorded MCAP log", description="print the summary of a recorded MCAP log")
    p.add_argument("log", metavar="LOG.mcap")
    return p


def run(args: argparse.Namespace) -> int:
    raise NotBuiltError("'cosim inspect' is not built yet (the MCAP recorder, issue 6)")
