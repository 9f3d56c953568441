"""``cosim examples [DIR]``: list the bundled example scenarios, or copy them into ``DIR``.

The examples are the thesis's scenarios s1-s5 and the dynamic mission m1, installed with
cosim (``cosim/data/scenarios``). A copied scenario flies from any folder: its aircraft is
found among the installed ones (see :mod:`cosim.scenario.aircraft_path`).
"""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

from cosim.errors import InputError


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("examples", help="list the bundled example scenarios, or copy them into DIR",
                       description="List the example scenarios installed with cosim (the thesis's "
                                   "s1-s5 and the mission m1); with DIR, copy them there.")
    p.add_argument("dir", nargs="?", metavar="DIR", help="copy the examples into this folder (created if missing)")
    return p


def example_files() -> list[Path]:
    """The bundled scenario files, by name."""
    from cosim.scenario.aircraft_path import examples_dir

    return sorted(examples_dir().glob("*.yaml"))


def _description(path: Path) -> str:
    from cosim.scenario import strict_yaml

    data = strict_yaml.load(path.read_text(encoding="utf-8"))
    return str(data.get("description", "")) if isinstance(data, dict) else ""


def copy_examples(dest: Path) -> list[Path]:
    """Copy every example into ``dest``; refuses to overwrite a file there.

    Raises
    ------
    InputError
        ``dest`` is a file, or already holds a file of an example's name.
    """
    files = example_files()
    if dest.exists() and not dest.is_dir():
        raise InputError(str(dest), "", "is not a folder")
    clash = [p.name for p in files if (dest / p.name).exists()]
    if clash:
        raise InputError(str(dest), "", f"already holds {', '.join(clash)}; never overwritten")
    dest.mkdir(parents=True, exist_ok=True)
    return [Path(shutil.copyfile(p, dest / p.name)) for p in files]


def run(args: argparse.Namespace) -> int:
    if args.dir is None:
        for p in example_files():
            print(f"{p.stem:<4} {_description(p)}")
        return 0
    for p in copy_examples(Path(args.dir)):
        print(p)
    return 0
