"""The follower's gains of one aircraft: ``<aircraft>/guidance.yaml``.

Designed by :mod:`cosim.flight.guidance_design` (``cosim design <aircraft>``) from the
aircraft's autopilot design, read by
the co-simulation for every UAV.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import yaml

from cosim.errors import FlightError
from cosim.scenario.strict_yaml import load as load_yaml

#: File name of the gains, in the aircraft folder.
GUIDANCE_FILE = "guidance.yaml"


@dataclass(frozen=True)
class L1Gains:
    """Gains of the L1 follower (:mod:`cosim.flight.l1`).

    Attributes
    ----------
    period_s : float
        Period of the linearised cross-track loop, s (with ``damping`` it sets the L1
        distance, ``period * damping * V / pi``).
    damping : float
        Damping ratio of that loop (Park's ``K = 2`` is 0.707).
    preview_ahead_s : float
        Centre of the curvature preview window, seconds of ground travel ahead: the roll
        loop's lag plus the guidance's sample delay.
    preview_window_s : float
        Width of that window, s: the roll-in time to the bank limit at the autopilot's
        bank-rate limit, so that the fed-forward bank of the tightest turn ramps in as fast
        as the autopilot can roll, centred on the turn's start.
    """

    period_s: float
    damping: float
    preview_ahead_s: float
    preview_window_s: float

    def __post_init__(self) -> None:
        if not (self.period_s > 0 and self.damping > 0 and self.preview_window_s > 0
                and self.preview_ahead_s >= 0):
            raise ValueError(f"L1 gains must be positive: {self}")


def load_l1_gains(aircraft_dir: Path) -> L1Gains:
    """Read the L1 gains of an aircraft folder.

    Raises
    ------
    FlightError
        If ``guidance.yaml`` is missing or its ``l1`` block does not hold exactly the fields
        of :class:`L1Gains`.
    """
    path = Path(aircraft_dir) / GUIDANCE_FILE
    if not path.is_file():
        raise FlightError(f"{path}: missing; run cosim design "
                          f"{Path(aircraft_dir).name}")
    doc = load_yaml(path.read_text())
    block = doc.get("l1") if isinstance(doc, dict) else None
    names = {f.name for f in dataclasses.fields(L1Gains)}
    if not isinstance(block, dict) or set(block) != names:
        raise FlightError(f"{path}: l1: must have exactly the keys {sorted(names)}")
    try:
        return L1Gains(**{k: float(v) for k, v in block.items()})
    except (TypeError, ValueError) as exc:
        raise FlightError(f"{path}: l1: {exc}") from None


def dump_l1_gains(aircraft_dir: Path, gains: L1Gains, report: dict) -> Path:
    """Write ``guidance.yaml``: the gains plus the design report."""
    path = Path(aircraft_dir) / GUIDANCE_FILE
    doc = {"generated_by": f"cosim design {Path(aircraft_dir).name}",
           "note": "generated from the autopilot design; do not edit by hand",
           "l1": {k: float(f"{v:.10g}") for k, v in dataclasses.asdict(gains).items()},
           "design": report}
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path
