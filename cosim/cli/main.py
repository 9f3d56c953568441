"""Entry point of the ``cosim`` command: parse, dispatch, map errors to exit codes."""

from __future__ import annotations

import argparse
import signal
import sys
import traceback
from typing import NoReturn, Sequence

from cosim._version import __version__
from cosim.errors import CosimError

#: Subcommand modules, in the order ``cosim --help`` lists them.
SUBCOMMANDS = ("plan", "fly", "compare", "sweep", "inspect", "bench", "envelope", "design", "examples")

EXIT_OK, EXIT_INTERNAL, EXIT_INPUT, EXIT_NO_PLAN = 0, 1, 2, 3


class UsageError(Exception):
    """A bad command line (exit 2)."""


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one ``error:`` line and exit 2, as the contract says."""

    def error(self, message: str) -> NoReturn:
        raise UsageError(f"{self.prog}: {message}")


def build_parser() -> argparse.ArgumentParser:
    import importlib

    parser = _Parser(prog="cosim", description="Plan, fly and compare cooperative UAV missions.")
    parser.add_argument("--version", action="version", version=f"cosim {__version__}")
    parser.add_argument("--debug", action="store_true", help="show tracebacks of failures")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in SUBCOMMANDS:
        module = importlib.import_module(f"cosim.cli.{name}")
        p = module.add_parser(sub)
        p.add_argument("--debug", action="store_true", default=argparse.SUPPRESS,
                       help="show tracebacks of failures")
        p.set_defaults(_run=module.run)
    return parser


def _raise_keyboard_interrupt(signum: int, frame: object) -> None:
    # SIGTERM unwinds like Ctrl-C so that open logs are finished, not truncated.
    raise KeyboardInterrupt(f"signal {signum}")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``cosim`` command; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    debug = "--debug" in argv
    try:
        signal.signal(signal.SIGTERM, _raise_keyboard_interrupt)
    except ValueError:  # not the main thread (e.g. called from a test runner thread)
        pass
    try:
        args = build_parser().parse_args(argv)
        return int(args._run(args) or EXIT_OK)
    except UsageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except CosimError as exc:
        if debug:
            traceback.print_exc()
        print(f"error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        if debug:
            traceback.print_exc()
        print("error: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return EXIT_INTERNAL
    except Exception as exc:  # noqa: BLE001 - the last line of defence: no traceback for users
        if debug:
            traceback.print_exc()
        print(f"error: internal failure: {exc.__class__.__name__}: {exc} (run with --debug for details)",
              file=sys.stderr)
        return EXIT_INTERNAL


def entry() -> None:
    sys.exit(main())


if __name__ == "__main__":
    entry()
