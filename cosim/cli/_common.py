"""Helpers shared by the subcommands: output and argument types."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

PLANNER_CHOICES = ("decoupled", "combined")


def print_json(obj: Any) -> None:
    """Contract JSON on stdout: no NaN (it is not JSON)."""
    sys.stdout.write(json.dumps(obj, allow_nan=False, indent=None) + "\n")


def warn(msg: str) -> None:
    print(f"warning: {msg}", file=sys.stderr)


def progress(msg: str) -> None:
    print(msg, file=sys.stderr)


class ProgressLine:
    """A progress line on stderr, rewritten in place; only where stderr is a terminal.

    Call it with the line's text; :meth:`close` ends the line (if one was shown) so what
    follows starts on a line of its own.
    """

    def __init__(self) -> None:
        self._shown = False

    @staticmethod
    def wanted() -> bool:
        return sys.stderr.isatty()

    def __call__(self, msg: str) -> None:
        sys.stderr.write("\r" + msg + "\x1b[K")  # back to the line's start, then clear its end
        sys.stderr.flush()
        self._shown = True

    def close(self) -> None:
        if self._shown:
            sys.stderr.write("\n")
            self._shown = False


def _whole_number(text: str, least: int) -> int:
    """A whole number of at least ``least``, or argparse's one-line error."""
    import argparse

    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text!r}") from None
    if v < least:
        raise argparse.ArgumentTypeError(f"must be at least {least}, got {v}")
    return v


def positive_int(text: str) -> int:
    """argparse type: a whole number of at least 1."""
    return _whole_number(text, 1)


def seed_int(text: str) -> int:
    """argparse type: a seed, a whole number of at least 0 (numpy's generators take no other)."""
    return _whole_number(text, 0)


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


#: File types ``--plot`` writes (matplotlib's Agg backend draws each of them).
PLOT_SUFFIXES = (".png", ".pdf", ".svg")


def require_plotting(flag: str = "--plot") -> None:
    """Refuse ``flag`` before any work where matplotlib (the ``plot`` extra) is missing: the
    figure is drawn last, and a whole flight or comparison was run, then failed for it.

    Raises
    ------
    InputError
        Naming ``flag``, with the install command.
    """
    import importlib.util

    from cosim.errors import InputError

    if importlib.util.find_spec("matplotlib") is None:
        raise InputError(flag, "", "needs matplotlib: pip install 'cosim[plot]'")


def new_output_file(text: str, flag: str, *, force: bool, suffixes: tuple[str, ...]) -> Path:
    """The file a flag names, checked and created empty before any work is done.

    The folder must exist and the suffix be one of ``suffixes``. Without ``force`` an
    existing file is refused, and the file is created empty and exclusively (``O_EXCL``), so
    of two runs writing the same name only one gets it; the caller writes into it (and
    removes it if that fails). With ``force`` nothing is created.

    Raises
    ------
    InputError
        Naming ``flag``: a bad name or suffix, a missing folder, an existing file without
        ``force``, or a file that cannot be created.
    """
    import os

    from cosim.errors import InputError

    if "\0" in text or not text.strip():
        raise InputError(flag, "", f"not a file name: {ascii(text)[:80]}")
    path = Path(text)
    if path.suffix.lower() not in suffixes:
        raise InputError(flag, "", f"{ascii(str(path))[1:-1]}: the file type must be one of "
                                   f"{', '.join(suffixes)}, got {path.suffix or 'no suffix'!r}")
    folder = path.parent
    if not folder.is_dir():
        raise InputError(flag, "", f"{folder}: no such folder")
    if force:
        if path.is_dir():
            raise InputError(flag, "", f"{path}: is a folder")
        return path  # written over only once the new content is ready
    try:
        os.close(os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
    except FileExistsError:
        raise InputError(flag, "", f"{path}: exists; give --force to overwrite it") from None
    except OSError as exc:
        raise InputError(flag, "", f"{path}: cannot be written ({exc.strerror or exc})") from None
    return path


@contextmanager
def claimed_output(text: str | None, flag: str, *, force: bool, suffixes: tuple[str, ...]) -> Iterator[Path | None]:
    """The output file a flag names (:func:`new_output_file`), or ``None`` without the flag;
    the empty file claimed for it is removed again if the block fails (never a forced one)."""
    path = new_output_file(text, flag, force=force, suffixes=suffixes) if text else None
    try:
        yield path
    except BaseException:
        if path is not None and not force:
            path.unlink(missing_ok=True)
        raise


def writable_folder(text: str, flag: str) -> Path:
    """The folder a flag names, created if missing and checked for writing.

    Raises
    ------
    InputError
        Naming ``flag``: the folder cannot be created or written in.
    """
    import tempfile

    from cosim.errors import InputError

    if "\0" in text or not text.strip():
        raise InputError(flag, "", f"not a folder name: {ascii(text)[:80]}")
    out = Path(text)
    try:
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=out):
            pass
    except OSError as exc:
        raise InputError(flag, "", f"cannot write in {out}: {exc.strerror or exc}") from None
    return out


def add_set_option(p: argparse.ArgumentParser) -> None:
    """``--set KEY=VALUE`` (repeatable): dotted scenario overrides, parsed as the flag is read
    (a malformed one is a one-line error, exit 2) and applied by ``load_scenario``."""
    from cosim.scenario.overrides import parse_override

    p.add_argument("--set", dest="overrides", metavar="KEY=VALUE", action="append", default=[],
                   type=parse_override,
                   help="override a scenario key before validation (repeatable), value as YAML: "
                        "planner.decoupled.turn_in=true, altitude_m=60, uavs[0].position=[1,2]")
