"""The designed-gains files of an aircraft folder (``autopilot.yaml``, ``guidance.yaml``).

Each holds one block of gains, exactly the fields of a frozen record, plus the design report
that produced them; ``cosim design NAME`` writes both, and the loop reads each once per run.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Any, TypeVar

import yaml

from cosim.errors import FlightError
from cosim.scenario.aircraft_path import read_aircraft_file

R = TypeVar("R")


def load_block(path: Path, key: str, record: type[R]) -> R:
    """The record in block ``key`` of the gains file ``path``.

    Raises
    ------
    FlightError
        If the file is missing, or the block does not hold exactly the record's fields as
        numbers.
    """
    if not path.is_file():
        raise FlightError(f"{path}: missing; run cosim design {path.parent.name}")
    doc = read_aircraft_file(path)
    block = doc.get(key) if isinstance(doc, dict) else None
    names = {f.name for f in dataclasses.fields(record)}  # type: ignore[arg-type]
    if not isinstance(block, dict) or set(block) != names:
        raise FlightError(f"{path}: {key}: must have exactly the keys {sorted(names)}")
    try:
        return record(**{k: float(v) for k, v in block.items()})
    except (TypeError, ValueError) as exc:
        raise FlightError(f"{path}: {key}: {exc}") from None


def dump_block(path: Path, key: str, gains: Any, report: dict, note: str) -> Path:  # noqa: ANN401 - a gains record
    """Write the gains file ``path``: block ``key`` of ``gains`` plus the design ``report``."""
    doc = {"generated_by": f"cosim design {path.parent.name}",
           "note": note,
           # 10 significant digits: regenerating gives the same file despite round-off.
           key: {k: float(f"{v:.10g}") for k, v in dataclasses.asdict(gains).items()},
           "design": report}
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path
