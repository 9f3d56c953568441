"""Flights shared by the flight-model tests (not a test module)."""

from __future__ import annotations

import math
from pathlib import Path

from cosim.flight.vehicle import AircraftState, Vehicle
from cosim.scenario.aircraft_path import REPO_ROOT
from cosim.scenario.model import Origin

AIRCRAFT_DIR = REPO_ROOT / "aircraft"
#: Every flyable aircraft: a model with its generated gains and measured envelope.
AIRCRAFT = sorted(p.name for p in AIRCRAFT_DIR.iterdir()
                  if (p / f"{p.name}.xml").is_file() and (p / "envelope.yaml").is_file())

ORIGIN = Origin(39.65, -79.95, 300.0)
ALT_M = 50.0


def settle_2pct_s(aircraft_dir: Path, loop: str) -> float:
    """The 2 % settling time of a command loop from the aircraft's autopilot design report, s
    (tests wait on the loop the design says, not on a constant of an older autopilot)."""
    import yaml

    doc = yaml.safe_load((Path(aircraft_dir) / "autopilot.yaml").read_text())
    return float(doc["design"]["loops"][loop]["step_settle_2pct_s"])


def wrap_pi(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def vehicle(aircraft_dir: Path, course_rad: float = 0.0, airspeed_mps: float | None = None,
            **kw) -> Vehicle:
    from cosim.flight.envelope import load_envelope

    v = airspeed_mps if airspeed_mps is not None else load_envelope(aircraft_dir).cruise_mps
    return Vehicle(aircraft_dir, origin=ORIGIN, position_m=(10.0, -5.0), altitude_m=ALT_M,
                   course_rad=course_rad, airspeed_mps=v, **kw)


def fly(veh: Vehicle, seconds: float, course_rad: float, airspeed_mps: float,
        altitude_m: float = ALT_M, n: int = 1) -> list[AircraftState]:
    """Hold the commands for ``seconds``; the state after every ``n`` steps."""
    out = []
    for _ in range(int(round(seconds / (n * veh.dt_s)))):
        veh.step(course_rad, airspeed_mps, altitude_m, n)
        out.append(veh.state())
    return out


def step_metrics(states: list[AircraftState], target_rad: float, step_rad: float,
                 tol_rad: float) -> tuple[float, float]:
    """(time after which the course stays within ``tol_rad`` of the target, overshoot as a
    fraction of the step)."""
    errs = [(s.t_s, wrap_pi(s.course_rad - target_rad)) for s in states]
    sign = 1.0 if step_rad > 0 else -1.0
    t_in = 0.0
    for t, e in errs:
        if abs(e) > tol_rad:
            t_in = t
    overshoot = max(0.0, max(sign * e for _, e in errs))
    return t_in, overshoot / abs(step_rad)
