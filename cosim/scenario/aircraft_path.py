"""Where aircraft model folders are found.

JSBSim loads ``ROOT/aircraft/<name>/<name>.xml``; cosim looks for ``aircraft/<name>/`` in,
in order: each folder of ``COSIM_AIRCRAFT_PATH`` (``os.pathsep``-separated roots that hold an
``aircraft/`` folder), the scenario's folder and its parent, and the cosim source tree.
"""

from __future__ import annotations

import os
from pathlib import Path

from cosim.errors import InputError

#: The repository root of this checkout (holds ``aircraft/``, ``scenarios/``).
REPO_ROOT = Path(__file__).resolve().parents[2]


def aircraft_roots(scenario_dir: Path | None = None) -> list[Path]:
    """Folders that may hold an ``aircraft/`` folder, most specific first."""
    roots: list[Path] = []
    for entry in os.environ.get("COSIM_AIRCRAFT_PATH", "").split(os.pathsep):
        if entry:
            roots.append(Path(entry))
    if scenario_dir is not None:
        roots += [scenario_dir, scenario_dir.parent]
    roots.append(REPO_ROOT)
    return roots


def find_aircraft(name: str, scenario_dir: Path | None = None) -> Path | None:
    """The folder ``aircraft/<name>`` holding ``<name>.xml``, or ``None``."""
    if "/" in name or "\\" in name or name in (".", ".."):
        return None
    for root in aircraft_roots(scenario_dir):
        folder = root / "aircraft" / name
        if (folder / f"{name}.xml").is_file():
            return folder.resolve()
    return None


def resolve_aircraft(arg: str) -> Path | None:
    """A command-line aircraft: a folder holding ``<folder name>.xml``, or a name to find."""
    folder = Path(arg)
    if (folder / f"{folder.name}.xml").is_file():
        return folder.resolve()
    return find_aircraft(arg)


def aircraft_folder(arg: str) -> Path:
    """The aircraft folder a command line names (see :func:`resolve_aircraft`).

    Raises
    ------
    InputError
        If no such aircraft folder exists.
    """
    folder = resolve_aircraft(arg)
    if folder is None:
        raise InputError(arg, "aircraft", f"no aircraft folder '{arg}' under aircraft/")
    return folder
