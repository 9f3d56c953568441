"""Where aircraft model folders, the example scenarios and the layout are found.

JSBSim loads ``ROOT/aircraft/<name>/<name>.xml``; cosim looks for ``aircraft/<name>/`` in,
in order:

1. beside the scenario: its folder and that folder's parent (a scenario in ``scenarios/``
   next to an ``aircraft/`` folder);
2. each folder of ``COSIM_AIRCRAFT_PATH`` (``os.pathsep``-separated roots that hold an
   ``aircraft/`` folder);
3. the aircraft installed with cosim (:data:`DATA_DIR`).

The installed data lives in ``cosim/data/``. In a source checkout (and an editable install)
its ``aircraft``, ``scenarios`` and ``foxglove`` entries are symlinks to the repository's
folders, so there is one copy in git; a wheel carries the files themselves.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml

from cosim.errors import FlightError, InputError
from cosim.scenario import strict_yaml

#: The files of an aircraft folder that cosim writes and reads (the flight layer owns them;
#: the planners read a few values from them as data): the autopilot's gains
#: (``cosim design``), the follower's design and its measured turn delays (``cosim design``),
#: and the measured flight envelope (``cosim envelope``).
GAINS_FILE = "autopilot.yaml"
GUIDANCE_FILE = "guidance.yaml"
ENVELOPE_FILE = "envelope.yaml"

#: The repository root of this checkout (holds ``aircraft/``, ``scenarios/``). Only
#: meaningful in a source checkout; installed code uses :data:`DATA_DIR`.
REPO_ROOT = Path(__file__).resolve().parents[2]

#: The data installed with cosim: ``aircraft/``, ``scenarios/`` (the examples) and
#: ``foxglove/cosim-layout.json``.
DATA_DIR = Path(__file__).resolve().parents[1] / "data"

#: The environment variable naming extra aircraft roots.
AIRCRAFT_PATH_ENV = "COSIM_AIRCRAFT_PATH"


def data_root() -> Path:
    """:data:`DATA_DIR`, or the checkout itself where its symlinks were not made (a Windows
    clone without ``core.symlinks`` leaves them as small text files)."""
    return DATA_DIR if (DATA_DIR / "aircraft").is_dir() else REPO_ROOT


def examples_dir() -> Path:
    """The folder of the bundled example scenarios (the thesis's s1-s5 and m1)."""
    return data_root() / "scenarios"


def static_layout_path() -> Path:
    """The installed Foxglove layout for the thesis scenarios (``cosim-layout.json``)."""
    return data_root() / "foxglove" / "cosim-layout.json"


def aircraft_roots(scenario_dir: Path | None = None) -> list[Path]:
    """Folders that may hold an ``aircraft/`` folder, in the order they are searched."""
    roots: list[Path] = []
    if scenario_dir is not None:
        roots += [scenario_dir, scenario_dir.parent]
    for entry in os.environ.get(AIRCRAFT_PATH_ENV, "").split(os.pathsep):
        if entry:
            roots.append(Path(entry))
    roots.append(data_root())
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


def missing_aircraft_message(name: str, scenario_dir: Path | None = None) -> str:
    """Why ``name`` was not found: every folder looked in, and how to add one."""
    folders = [root / "aircraft" / name for root in aircraft_roots(scenario_dir)]
    looked = ", ".join(str(f) for f in folders)
    # A folder that is there but lacks the model (a copied airframe, renamed) is named apart:
    # "no aircraft folder" alone points the user away from the folder they made.
    unnamed = [f for f in folders if f.is_dir()]
    without = (f"; {unnamed[0]} exists but holds no {name}.xml (JSBSim loads aircraft/<name>/<name>.xml: "
               "rename the model file after its folder)") if unnamed else ""
    return (f"no aircraft folder '{name}' (looked in {looked}){without}; put it beside the scenario "
            f"or name its root in {AIRCRAFT_PATH_ENV}")


def installed_aircraft() -> tuple[str, ...]:
    """Names of the aircraft installed with cosim."""
    root = data_root() / "aircraft"
    if not root.is_dir():
        return ()
    return tuple(sorted(p.name for p in root.iterdir() if (p / f"{p.name}.xml").is_file()))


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
        raise InputError(arg, "aircraft", missing_aircraft_message(arg))
    return folder


def read_aircraft_file(path: Path, remedy: str = "") -> Any:  # noqa: ANN401 - whatever the YAML holds
    """The YAML document of one of an aircraft folder's files, read strictly: the one reader
    of them for the flight layer (which owns them) and the planners (which read a few values
    as data, below it).

    Parameters
    ----------
    path : Path
    remedy : str
        What to do about a file that cannot be used (the command that writes it), appended
        to the error.

    Raises
    ------
    FlightError
        One line naming the file: missing or unreadable, or not valid YAML (where and what).
    """
    tail = f"; {remedy}" if remedy else ""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise FlightError(f"{path}: cannot be read ({exc.__class__.__name__}: {exc}){tail}") from None
    try:
        return strict_yaml.load(text)
    except yaml.YAMLError as exc:
        raise FlightError(f"{path}: {strict_yaml.problem(exc)}{tail}") from None
