"""The flight envelope each aircraft publishes, measured by flying it in JSBSim.

``python -m cosim.flight.envelope <aircraft>`` flies the model under its autopilot
(``autopilot.yaml``) and writes ``aircraft/<name>/envelope.yaml``: the steady level speed
range, the turn radius against bank at cruise, the bank limit the autopilot uses (the
steepest measured turn that holds altitude and speed), and the climb rate. Planners should use
these measured radii, not V^2/(g tan(bank)): a turn at zero sideslip with a side-force rudder
is a few percent wider than the formula.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from cosim.errors import FlightError

ENVELOPE_FILE = "envelope.yaml"

#: A turn counts as held when altitude stays within this of the command (whole flight;
#: half the 2 m the planners are promised, as margin) ...
TURN_ALT_TOL_M = 1.0
#: ... and airspeed within this of cruise once settled.
TURN_SPEED_TOL_MPS = 1.0
#: Level flight counts as held within these over its last 10 s.
LEVEL_ALT_TOL_M = 1.0
LEVEL_SPEED_TOL_MPS = 0.3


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
        raise FlightError(f"{path}: missing; run python -m cosim.flight.envelope "
                          f"{Path(aircraft_dir).name}")
    doc = yaml.safe_load(path.read_text())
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


# ---------------------------------------------------------------------------------------
# Measurement
# ---------------------------------------------------------------------------------------
def _provisional(gains, bank_rad: float | None = None) -> Envelope:
    """An envelope wide enough to fly the measurements with (divergence still guarded)."""
    v = gains.trim_airspeed_mps
    return Envelope(cruise_mps=v, min_speed_mps=0.5 * v, max_speed_mps=2.0 * v,
                    bank_limit_rad=gains.bank_limit_rad if bank_rad is None else bank_rad,
                    min_turn_radius_m=0.0, turn_table={}, climb_mps=0.0,
                    rate_hz=gains.rate_hz)


def _vehicle(aircraft_dir: Path, gains, env: Envelope, airspeed_mps: float):
    from cosim.flight.vehicle import Vehicle
    from cosim.scenario.model import Origin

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
        for i in range(steps):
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


def measure(aircraft_dir: Path) -> dict:
    """Fly every measurement and return the ``envelope.yaml`` document."""
    from cosim.flight.autopilot import load_gains
    from cosim.flight.design import load_spec

    aircraft_dir = Path(aircraft_dir)
    gains = load_gains(aircraft_dir)
    spec = load_spec(aircraft_dir)
    v = gains.trim_airspeed_mps
    alpha_ok = spec.alpha_margin * spec.stall_alpha_rad

    def level_ok(r: dict) -> bool:
        return (not r["diverged"] and r["altitude_dev_m"] <= LEVEL_ALT_TOL_M
                and r["airspeed_err_mps"] <= LEVEL_SPEED_TOL_MPS
                and r["alpha_max_rad"] <= alpha_ok and r["throttle"] < 0.98)

    level = []
    vmin = v
    for speed in np.arange(v - 0.5, 0.4 * v, -0.5):
        r = fly_level(aircraft_dir, gains, float(speed))
        level.append(r)
        if not level_ok(r):
            break
        vmin = float(speed)
    vmax = v
    for speed in np.arange(v + 0.5, 2.0 * v, 0.5):
        r = fly_level(aircraft_dir, gains, float(speed))
        level.append(r)
        if not level_ok(r):
            break
        vmax = float(speed)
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
    return {"generated_by": f"python -m cosim.flight.envelope {aircraft_dir.name}",
            "note": "measured in JSBSim under the autopilot; do not edit by hand",
            "cruise_mps": float(v), "min_speed_mps": float(vmin), "max_speed_mps": float(vmax),
            "bank_limit_deg": float(limit["bank_deg"]),
            "min_turn_radius_m": float(limit["radius_m"]),
            "climb_mps": round(float(climb), 3), "rate_hz": float(gains.rate_hz),
            "turn_table": turns,
            "level_flight": [{k: (round(float(x), 4) if isinstance(x, float) else x)
                              for k, x in r.items()} for r in level]}


def main(argv: list[str] | None = None) -> int:
    """Command line: measure and write ``envelope.yaml``; print the turn table."""
    from cosim.scenario.aircraft_path import aircraft_from_argv

    folder = aircraft_from_argv("python -m cosim.flight.envelope", __doc__, argv)
    doc = measure(folder)
    (folder / ENVELOPE_FILE).write_text(yaml.safe_dump(doc, sort_keys=False))
    print(f"{folder.name}: level flight {doc['min_speed_mps']:.1f}-{doc['max_speed_mps']:.1f} "
          f"m/s, climb {doc['climb_mps']:.2f} m/s at {doc['cruise_mps']:.2f} m/s")
    print(f"{'bank deg':>8s} {'radius m':>9s} {'formula m':>9s} {'alt dev m':>9s} "
          f"{'spd dev':>8s} held")
    for t in doc["turn_table"]:
        if "radius_m" in t:
            print(f"{t['bank_deg']:8.1f} {t['radius_m']:9.2f} {t['formula_radius_m']:9.2f} "
                  f"{t['altitude_dev_m']:9.2f} {t['airspeed_dev_mps']:8.2f} {t['held']}")
        else:
            print(f"{t['bank_deg']:8.1f} diverged: {t['reason']}")
    print(f"bank limit {doc['bank_limit_deg']:.1f} deg, min turn radius "
          f"{doc['min_turn_radius_m']:.2f} m; wrote {folder / ENVELOPE_FILE}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
