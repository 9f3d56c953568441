"""The follower's gains of one aircraft: ``<aircraft>/guidance.yaml``.

Designed by :mod:`cosim.flight.guidance_design` (``cosim design <aircraft>``) from the
aircraft's autopilot design, read by
the co-simulation for every UAV.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from cosim.flight.gains_file import dump_block, load_block
from cosim.scenario.aircraft_path import GUIDANCE_FILE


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
        Centre of the curvature preview window for a turn's entry, seconds of ground travel
        ahead: the delay of the aircraft's roll-in behind the command
        (:func:`cosim.flight.guidance_design.turn_response`).
    preview_exit_s : float
        The same for a turn's exit (the roll-out's delay; shorter: :mod:`cosim.flight.preview`).
    preview_window_s : float
        Width of that window, s: the roll-in time to the bank of the plans' turns
        (``design_spec.yaml``'s ``plan_turn_radius_m``) at the autopilot's bank-rate limit,
        so that their fed-forward bank ramps in as fast as the autopilot can roll, centred
        on the turn's start.
    preview_hold_gain : float
        The course rate the aircraft flies through a held turn over the commanded
        coordinated-turn rate ``g tan(bank) / V`` (:func:`cosim.flight.guidance_design.
        turn_response`): the preview divides the turn it feeds forward into a held turn by it.
    """

    period_s: float
    damping: float
    preview_ahead_s: float
    preview_exit_s: float
    preview_window_s: float
    preview_hold_gain: float

    def __post_init__(self) -> None:
        if not (self.period_s > 0 and self.damping > 0 and self.preview_window_s > 0
                and self.preview_ahead_s >= 0 and self.preview_exit_s >= 0
                and self.preview_hold_gain > 0):
            raise ValueError(f"L1 gains must be positive: {self}")


def load_l1_gains(aircraft_dir: Path) -> L1Gains:
    """Read the L1 gains of an aircraft folder.

    Raises
    ------
    FlightError
        If ``guidance.yaml`` is missing or its ``l1`` block does not hold exactly the fields
        of :class:`L1Gains`.
    """
    return load_block(Path(aircraft_dir) / GUIDANCE_FILE, "l1", L1Gains)


def dump_l1_gains(aircraft_dir: Path, gains: L1Gains, report: dict) -> Path:
    """Write ``guidance.yaml``: the gains plus the design report."""
    return dump_block(Path(aircraft_dir) / GUIDANCE_FILE, "l1", gains, report,
                      "generated from the autopilot design; do not edit by hand")
