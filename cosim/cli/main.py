"""Entry point of the ``cosim`` command: parse, dispatch, map errors to exit codes."""

from __future__ import annotations

import argparse
import re
import signal
import sys
import threading
import traceback
from typing import Any, NoReturn, Sequence

from cosim._version import __version__
from cosim.errors import EXIT_INPUT, EXIT_INTERNAL, EXIT_INTERRUPTED, EXIT_OK, CosimError

#: Subcommand modules, in the order ``cosim --help`` lists them.
SUBCOMMANDS = ("plan", "fly", "compare", "sweep", "inspect", "bench", "envelope", "design", "examples")

class UsageError(Exception):
    """A bad command line (exit 2)."""


class _Parser(argparse.ArgumentParser):
    """argparse, but a usage error is one ``error:`` line and exit 2, as the contract says, and
    a value that starts with a minus and a digit is a value."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:  # noqa: ANN401 - argparse's own arguments
        super().__init__(*args, **kwargs)
        # argparse takes only plain numbers ("-2", "-0.5") for negative values: "--wind -2,0"
        # (wind to the west) or "--gust=..." written with a space were "expected one argument".
        # No cosim option starts with "-<digit>", so every such word is a value.
        self._negative_number_matcher = re.compile(r"^-\.?\d")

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


_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def _interrupt(signum: int, frame: object) -> None:
    """The first SIGINT or SIGTERM unwinds like Ctrl-C so that an open log is finished, not
    truncated; any later one is ignored, so that a second Ctrl-C (even within milliseconds)
    cannot cut the finishing short. The command exits 130 right after."""
    for s in _STOP_SIGNALS:
        signal.signal(s, signal.SIG_IGN)
    raise KeyboardInterrupt(f"signal {signum}")


def _install_interrupt() -> dict[signal.Signals, Any]:
    """Install :func:`_interrupt`; returns the handlers to restore (none off the main thread)."""
    if threading.current_thread() is not threading.main_thread():
        return {}  # e.g. called from a test runner thread: signals cannot be caught here
    saved = {s: signal.getsignal(s) for s in _STOP_SIGNALS}
    for s, old in saved.items():
        # A SIGINT ignored on purpose (a background job without job control) stays ignored.
        if not (s == signal.SIGINT and old == signal.SIG_IGN):
            signal.signal(s, _interrupt)
    return saved


def _restore(saved: dict[signal.Signals, Any]) -> None:
    for s, handler in saved.items():
        signal.signal(s, handler if handler is not None else signal.SIG_DFL)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``cosim`` command; returns the exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    saved = _install_interrupt()
    try:
        return _main(argv)
    finally:
        _restore(saved)


def _main(argv: list[str]) -> int:
    """Parse and dispatch; every failure becomes one ``error:`` line and its exit code."""
    debug = "--debug" in argv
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
        return EXIT_INTERRUPTED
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
