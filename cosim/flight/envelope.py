"""The flight envelope each aircraft publishes: its record and its loader.

``aircraft/<name>/envelope.yaml`` holds the steady level speed range, the turn radius against
bank at cruise, the bank limit the autopilot uses (the steepest measured turn that holds
altitude and speed), and the climb rate. It is measured by flying the model in JSBSim
(:mod:`cosim.flight.measure`, ``cosim envelope <aircraft>``). Planners should use these
measured radii, not V^2/(g tan(bank)): a turn at zero sideslip with a side-force rudder is a
few percent wider than the formula.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from cosim.errors import FlightError
from cosim.scenario.aircraft_path import ENVELOPE_FILE, read_aircraft_file


@dataclass(frozen=True)
class Envelope:
    """Measured envelope of an aircraft (SI units).

    Attributes
    ----------
    cruise_mps : float
        Cruise (design) airspeed.
    min_speed_mps, max_speed_mps : float
        Slowest and fastest steady level flight held by the autopilot (searched in 0.5 m/s
        steps between 0.4 and 2 times cruise).
    bank_limit_rad : float
        Bank limit of the autopilot: the steepest steady turn at cruise that held altitude
        within 1 m and airspeed within 1 m/s.
    min_turn_radius_m : float
        Measured radius at the bank limit, at cruise.
    turn_table : dict of float to float
        Bank (degrees) -> measured steady turn radius (m) at cruise, turns that held only.
    climb_mps : float
        Climb rate at cruise under the autopilot's altitude loop and pitch limit.
    rate_hz : float
        Recommended JSBSim step rate.
    """

    cruise_mps: float
    min_speed_mps: float
    max_speed_mps: float
    bank_limit_rad: float
    min_turn_radius_m: float
    turn_table: dict = field(default_factory=dict)
    climb_mps: float = 0.0
    rate_hz: float = 120.0

    def radius_at(self, bank_rad: float) -> float:
        """Turn radius at cruise for a bank, interpolated in the measured table (m)."""
        banks = sorted(self.turn_table)
        return float(np.interp(math.degrees(bank_rad), banks,
                               [self.turn_table[b] for b in banks]))


def load_envelope(aircraft_dir: Path) -> Envelope:
    """Read ``envelope.yaml`` of an aircraft folder.

    Raises
    ------
    FlightError
        If the file is missing or incomplete.
    """
    path = Path(aircraft_dir) / ENVELOPE_FILE
    if not path.is_file():
        raise FlightError(f"{path}: missing; run cosim envelope {Path(aircraft_dir).name}")
    doc = read_aircraft_file(path)
    try:
        table = {float(r["bank_deg"]): float(r["radius_m"]) for r in doc["turn_table"]
                 if r["held"]}
        return Envelope(cruise_mps=float(doc["cruise_mps"]),
                        min_speed_mps=float(doc["min_speed_mps"]),
                        max_speed_mps=float(doc["max_speed_mps"]),
                        bank_limit_rad=math.radians(float(doc["bank_limit_deg"])),
                        min_turn_radius_m=float(doc["min_turn_radius_m"]),
                        turn_table=table, climb_mps=float(doc["climb_mps"]),
                        rate_hz=float(doc["rate_hz"]))
    except (KeyError, TypeError, ValueError) as exc:
        raise FlightError(f"{path}: incomplete envelope ({exc})") from exc
