"""An aircraft folder's files as one run needs them, parsed once per run."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from cosim.flight.autopilot import Gains, load_gains
from cosim.flight.envelope import Envelope, load_envelope
from cosim.flight.guidance_gains import L1Gains, load_l1_gains
from cosim.sim.options import FlyOptions


@dataclass(frozen=True)
class AircraftFiles:
    """The aircraft folder's files, parsed once per run (not once per vehicle).

    ``design`` is ``autopilot.yaml`` (the autopilot as designed, which the follower models);
    ``gains`` what the vehicles fly (``FlyOptions.gains``, else the design); ``l1`` is
    ``guidance.yaml``, which both followers are designed from.
    """

    folder: Path
    envelope: Envelope
    design: Gains
    gains: Gains
    l1: L1Gains

    @classmethod
    def load(cls, folder: Path, opt: FlyOptions) -> AircraftFiles:
        design = load_gains(folder)
        return cls(folder, load_envelope(folder), design, opt.gains if opt.gains is not None else design,
                   load_l1_gains(folder))
