"""The measurement flights behind ``envelope.yaml`` (:mod:`cosim.flight.envelope`).

:func:`measure` flies the model under its autopilot (``autopilot.yaml``): level flight at
speeds in 0.5 m/s steps from cruise down and up until the autopilot no longer holds altitude
and speed, steady turns at banks from 20 deg to the design's limit (radius fitted to the
track), and a climb. ``cosim envelope <aircraft>`` writes the result.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import yaml

from cosim.errors import FlightError
from cosim.flight.autopilot import load_gains
from cosim.flight.design import load_spec
from cosim.flight.envelope import Envelope
from cosim.flight.vehicle import Vehicle
from cosim.scenario.aircraft_path import ENVELOPE_FILE
from cosim.scenario.model import Origin

#: A turn counts as held when altitude stays within this of the command (whole flight;
#: half the 2 m the planners are promised, as margin) ...
TURN_ALT_TOL_M = 1.0
#: ... and airspeed within this of cruise once settled.
TURN_SPEED_TOL_MPS = 1.0
#: Level flight counts as held within these over its last 10 s.
LEVEL_ALT_TOL_M = 1.0
LEVEL_SPEED_TOL_MPS = 0.3


def _provisional(gains, bank_rad: float | None = None) -> Envelope:
    """An envelope wide enough to fly the measurements with (divergence still guarded)."""
    v = gains.trim_airspeed_mps
    return Envelope(cruise_mps=v, min_speed_mps=0.5 * v, max_speed_mps=2.0 * v,
                    bank_limit_rad=gains.bank_limit_rad if bank_rad is None else bank_rad,
                    min_turn_radius_m=0.0, turn_table={}, climb_mps=0.0,
                    rate_hz=gains.rate_hz)


def _vehicle(aircraft_dir: Path, gains, env: Envelope, airspeed_mps: float):
    return Vehicle(aircraft_dir, origin=Origin(0.0, 0.0, 300.0), position_m=(0.0, 0.0),
                   altitude_m=_ALT_M, course_rad=0.0, airspeed_mps=airspeed_mps,
                   gains=gains, envelope=env)


_ALT_M = 50.0
#: Guidance-like command period of the measurement flights, s.
_CMD_S = 0.05


def fly_level(aircraft_dir: Path, gains, airspeed_mps: float, seconds: float = 25.0) -> dict:
    """Straight and level flight at ``airspeed_mps`` from a start at that speed.

    Returns altitude deviation over the last 10 s (m), the final airspeed error (m/s), the
    largest angle of attack (rad) and the final throttle.
    """
    from cosim.flight.vehicle import FlightDiverged

    veh = _vehicle(aircraft_dir, gains, _provisional(gains), airspeed_mps)
    alpha = veh.adapter.node("alpha_rad").get
    k = max(1, round(_CMD_S / veh.dt_s))
    alt_dev = alpha_max = 0.0
    try:
        steps = int(seconds / (k * veh.dt_s))
        for _ in range(steps):
            veh.step(0.0, airspeed_mps, _ALT_M, k)
            s = veh.state()
            if s.t_s > seconds - 10.0:
                alt_dev = max(alt_dev, abs(s.altitude_m - _ALT_M))
            alpha_max = max(alpha_max, alpha())
        s = veh.state()
        out = {"airspeed_mps": airspeed_mps, "altitude_dev_m": alt_dev,
               "airspeed_err_mps": abs(s.airspeed_mps - airspeed_mps),
               "alpha_max_rad": alpha_max, "throttle": s.throttle, "diverged": False}
    except FlightDiverged as exc:
        out = {"airspeed_mps": airspeed_mps, "diverged": True, "reason": exc.reason}
    finally:
        veh.close()
    return out


def fit_circle(x: np.ndarray, y: np.ndarray) -> tuple[float, float, float]:
    """Least-squares circle (Kasa): centre x, centre y, radius (m)."""
    A = np.column_stack([x, y, np.ones_like(x)])
    b = x * x + y * y
    c, *_ = np.linalg.lstsq(A, b, rcond=None)
    cx, cy = c[0] / 2, c[1] / 2
    return float(cx), float(cy), float(math.sqrt(c[2] + cx * cx + cy * cy))


def fly_turn(aircraft_dir: Path, gains, bank_rad: float, settle_s: float = 6.0,
             measure_s: float = 8.0) -> dict:
    """A steady level turn at cruise with the bank limit set to ``bank_rad``.

    The course command leads the course by 90 degrees, so the bank command sits on the
    limit. Returns the fitted radius over the last ``measure_s`` (m), the largest altitude
    deviation over the whole flight (m), the airspeed deviation once settled (m/s) and the
    mean bank once settled (rad).
    """
    from cosim.flight.vehicle import FlightDiverged

    v = gains.trim_airspeed_mps
    veh = _vehicle(aircraft_dir, gains, _provisional(gains, bank_rad), v)
    k = max(1, round(_CMD_S / veh.dt_s))
    xs, ys, banks = [], [], []
    alt_dev = spd_dev = 0.0
    try:
        steps = int((settle_s + measure_s) / (k * veh.dt_s))
        for _ in range(steps):
            s = veh.state()
            veh.step(s.course_rad + math.pi / 2, v, _ALT_M, k)
            s = veh.state()
            alt_dev = max(alt_dev, abs(s.altitude_m - _ALT_M))
            if s.t_s > settle_s:
                xs.append(s.x_m)
                ys.append(s.y_m)
                banks.append(s.bank_rad)
                spd_dev = max(spd_dev, abs(s.airspeed_mps - v))
        _, _, r = fit_circle(np.array(xs), np.array(ys))
        held = alt_dev <= TURN_ALT_TOL_M and spd_dev <= TURN_SPEED_TOL_MPS
        out = {"bank_deg": round(math.degrees(bank_rad), 2), "radius_m": round(r, 3),
               "formula_radius_m": round(v * v / (9.81 * math.tan(bank_rad)), 3),
               "altitude_dev_m": round(alt_dev, 3), "airspeed_dev_mps": round(spd_dev, 3),
               "mean_bank_deg": round(math.degrees(float(np.mean(banks))), 2),
               "held": bool(held)}
    except FlightDiverged as exc:
        out = {"bank_deg": round(math.degrees(bank_rad), 2), "held": False,
               "reason": exc.reason}
    finally:
        veh.close()
    return out


def fly_climb(aircraft_dir: Path, gains, climb_m: float = 40.0, seconds: float = 40.0
              ) -> float:
    """Mean climb rate (m/s) between 25 % and 75 % of an altitude step at cruise."""
    v = gains.trim_airspeed_mps
    veh = _vehicle(aircraft_dir, gains, _provisional(gains), v)
    k = max(1, round(_CMD_S / veh.dt_s))
    t_lo = t_hi = None
    try:
        for _ in range(int(seconds / (k * veh.dt_s))):
            veh.step(0.0, v, _ALT_M + climb_m, k)
            s = veh.state()
            gained = s.altitude_m - _ALT_M
            if t_lo is None and gained >= 0.25 * climb_m:
                t_lo = s.t_s
            if t_hi is None and gained >= 0.75 * climb_m:
                t_hi = s.t_s
                break
    finally:
        veh.close()
    if t_lo is None or t_hi is None:
        raise FlightError(f"{aircraft_dir}: did not climb {climb_m} m in {seconds} s")
    return 0.5 * climb_m / (t_hi - t_lo)


def _last_held(aircraft_dir: Path, gains, speeds: np.ndarray, ok, flown: list[dict],
               start_mps: float) -> float:
    """Fly level at ``speeds`` in order until one is not held (``ok``); the last held speed,
    m/s (``start_mps`` when none is). Every flight is appended to ``flown``."""
    last = start_mps
    for speed in speeds:
        r = fly_level(aircraft_dir, gains, float(speed))
        flown.append(r)
        if not ok(r):
            break
        last = float(speed)
    return last


def measure(aircraft_dir: Path) -> dict:
    """Fly every measurement and return the ``envelope.yaml`` document."""
    aircraft_dir = Path(aircraft_dir)
    gains = load_gains(aircraft_dir)
    spec = load_spec(aircraft_dir)
    v = gains.trim_airspeed_mps
    alpha_ok = spec.alpha_margin * spec.stall_alpha_rad

    def level_ok(r: dict) -> bool:
        return (not r["diverged"] and r["altitude_dev_m"] <= LEVEL_ALT_TOL_M
                and r["airspeed_err_mps"] <= LEVEL_SPEED_TOL_MPS
                and r["alpha_max_rad"] <= alpha_ok and r["throttle"] < 0.98)

    level: list[dict] = []
    vmin = _last_held(aircraft_dir, gains, np.arange(v - 0.5, 0.4 * v, -0.5), level_ok, level, v)
    vmax = _last_held(aircraft_dir, gains, np.arange(v + 0.5, 2.0 * v, 0.5), level_ok, level, v)
    level.sort(key=lambda r: r["airspeed_mps"])

    top = math.degrees(gains.bank_limit_rad)
    # Every 10 degrees, then every 2 degrees above 60 (where the radius changes fast), and
    # the design's bank limit itself.
    banks = [float(b) for b in (20, 30, 40, 50, 60) if b < top]
    banks += [float(b) for b in np.arange(62.0, top, 2.0)]
    if not banks or top - banks[-1] > 0.5:
        banks.append(round(top, 2))
    turns = [fly_turn(aircraft_dir, gains, math.radians(b)) for b in banks]
    held = [t for t in turns if t["held"]]
    if not held:
        raise FlightError(f"{aircraft_dir}: no steady turn held altitude and speed")
    # The limit is the steepest held bank below which every measured bank also held.
    limit = None
    for t in turns:
        if not t["held"]:
            break
        limit = t
    if limit is None:
        raise FlightError(f"{aircraft_dir}: even the gentlest measured turn did not hold")
    climb = fly_climb(aircraft_dir, gains)
    return {"generated_by": f"cosim envelope {aircraft_dir.name}",
            "note": "measured in JSBSim under the autopilot; do not edit by hand",
            "cruise_mps": float(v), "min_speed_mps": float(vmin), "max_speed_mps": float(vmax),
            "bank_limit_deg": float(limit["bank_deg"]),
            "min_turn_radius_m": float(limit["radius_m"]),
            "climb_mps": round(float(climb), 3), "rate_hz": float(gains.rate_hz),
            "turn_table": turns,
            "level_flight": [{k: (round(float(x), 4) if isinstance(x, float) else x)
                              for k, x in r.items()} for r in level]}


def write_envelope(aircraft_dir: Path) -> dict:
    """Measure the envelope and write ``envelope.yaml`` into the folder; returns the document."""
    doc = measure(aircraft_dir)
    (Path(aircraft_dir) / ENVELOPE_FILE).write_text(yaml.safe_dump(doc, sort_keys=False))
    return doc
