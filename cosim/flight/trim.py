"""Trim by our own search, since JSBSim's trim fails for small propeller aircraft.

JSBSim's ``do_simple_trim`` waits for the engine with 0.5 s steps and a tiny propeller never
settles there. Instead the airframe's state is frozen (JSBSim's integrators switched off) and
the motor and propeller run until their speed settles; the body accelerations JSBSim then
reports are the residuals that :func:`scipy.optimize.least_squares` drives to zero.

A trim point is a steady level coordinated turn (wings level for zero bank): given airspeed
and bank, with zero sideslip and zero flight-path angle, find angle of attack, the four
controls and the turn rate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from cosim.errors import FlightError
from cosim.flight.jsbsim_adapter import JSBSimAdapter

#: Steps the motor and propeller run at a frozen state before the accelerations are read;
#: the propeller's speed settles within about 40 steps (0.3 s at 120 Hz) for the models here.
SETTLE_STEPS = 80


@dataclass(frozen=True)
class TrimPoint:
    """A steady level turn (or straight flight at zero bank).

    Attributes
    ----------
    airspeed_mps, bank_rad : float
        The conditions asked for.
    alpha_rad, theta_rad : float
        Angle of attack and pitch attitude.
    elevator_rad, aileron_rad, rudder_rad : float
        Surface deflections.
    throttle : float
        Throttle in [0, 1].
    turn_rate_rps : float
        Heading rate, rad/s (positive clockwise seen from above).
    p_rps, q_rps, r_rps : float
        Body rates.
    residual : float
        Largest scaled residual left (accelerations / g and angular accelerations / 10).
    beta_rad : float
        Sideslip: zero where a rudder coordinates the turn, else what the turn needs.
    """

    airspeed_mps: float
    bank_rad: float
    alpha_rad: float
    theta_rad: float
    elevator_rad: float
    aileron_rad: float
    rudder_rad: float
    throttle: float
    turn_rate_rps: float
    p_rps: float
    q_rps: float
    r_rps: float
    residual: float
    beta_rad: float = 0.0


class Evaluator:
    """Accelerations of a JSBSim aircraft at a frozen state and given controls.

    Parameters
    ----------
    fdm : JSBSimAdapter
        A loaded aircraft, autopilot off. Its state integrators are frozen while this object
        is used; call :meth:`close` (or use as a context manager) to restore them.
    h_sl_m : float
        Altitude above sea level of the evaluations, metres.
    """

    def __init__(self, fdm: JSBSimAdapter, h_sl_m: float) -> None:
        self.fdm = fdm
        self.h_sl_m = h_sl_m
        fdm.set_property("ap/enabled", 0.0)
        fdm.initialise(lat_deg=0.0, lon_deg=0.0, h_sl_m=h_sl_m, heading_rad=0.0,
                       airspeed_mps=10.0)
        fdm.freeze(True)
        self.g_mps2 = fdm.get("gravity_mps2")
        self.max_rad = self._max_deflections()
        self._acc = [fdm.node(n) for n in ("udot_mps2", "vdot_mps2", "wdot_mps2",
                                           "pdot_rps2", "qdot_rps2", "rdot_rps2")]
        self.has_rudder = self._rudder_effective()

    def __enter__(self) -> "Evaluator":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        self.fdm.freeze(False)

    def _max_deflections(self) -> dict[str, float]:
        out = {}
        # The servos lag and slew: let each one settle before reading its travel.
        for s in ("elevator", "aileron", "rudder"):
            self.fdm.set(f"{s}_cmd", 1.0)
            for _ in range(SETTLE_STEPS):
                self.fdm.run()
            out[s] = self.fdm.get(f"{s}_rad")
            self.fdm.set(f"{s}_cmd", 0.0)
            if not out[s] > 0.0:
                raise FlightError(f"{self.fdm.aircraft_dir}: {s} command 1 gives no deflection")
        for _ in range(SETTLE_STEPS):
            self.fdm.run()
        return out

    def _rudder_effective(self) -> bool:
        """Whether the rudder moves the aircraft at all (a flying wing has none)."""
        x = turn_state(15.0, 0.0, 0.05, 0.0)
        u0 = np.array([0.0, 0.0, 0.0, 0.5])
        d = self.derivatives(x, u0 + [0.0, 0.0, 0.1, 0.0]) - self.derivatives(x, u0)
        return bool(np.max(np.abs(d[:6])) > 1e-6)

    def set_state(self, x: np.ndarray) -> None:
        """Set ``x = [u, v, w, p, q, r, phi, theta]`` (m/s, rad/s, rad) at heading 0."""
        u, v, w, p, q, r, phi, theta = (float(e) for e in x)
        vt = math.sqrt(u * u + v * v + w * w)
        self.fdm.initialise(lat_deg=0.0, lon_deg=0.0, h_sl_m=self.h_sl_m, heading_rad=0.0,
                            airspeed_mps=vt, alpha_rad=math.atan2(w, u),
                            beta_rad=math.asin(v / vt), phi_rad=phi, theta_rad=theta,
                            pqr_rps=(p, q, r))

    def set_controls(self, de_rad: float, da_rad: float, dr_rad: float, throttle: float) -> None:
        m = self.max_rad
        self.fdm.set("elevator_cmd", de_rad / m["elevator"])
        self.fdm.set("aileron_cmd", da_rad / m["aileron"])
        self.fdm.set("rudder_cmd", dr_rad / m["rudder"])
        self.fdm.set("throttle_cmd", throttle)

    def accelerations(self, steps: int = SETTLE_STEPS) -> np.ndarray:
        """``[udot, vdot, wdot, pdot, qdot, rdot]`` after the motor settles (SI)."""
        run = self.fdm.run
        for _ in range(steps):
            run()
        return np.array([n.get() for n in self._acc])

    def derivatives(self, x: np.ndarray, u: np.ndarray, steps: int = SETTLE_STEPS) -> np.ndarray:
        """State derivative ``[udot, vdot, wdot, pdot, qdot, rdot, phidot, thetadot, hdot]``.

        ``u = [elevator_rad, aileron_rad, rudder_rad, throttle]``.
        """
        self.set_state(x)
        self.set_controls(*u)
        acc = self.accelerations(steps)
        uu, vv, ww, p, q, r, phi, theta = x
        phidot = p + (q * math.sin(phi) + r * math.cos(phi)) * math.tan(theta)
        thetadot = q * math.cos(phi) - r * math.sin(phi)
        hdot = (uu * math.sin(theta) - vv * math.sin(phi) * math.cos(theta)
                - ww * math.cos(phi) * math.cos(theta))
        return np.concatenate([acc, [phidot, thetadot, hdot]])


def turn_state(airspeed_mps: float, bank_rad: float, alpha_rad: float,
               turn_rate_rps: float, beta_rad: float = 0.0) -> np.ndarray:
    """Body state of a level turn: ``[u, v, w, p, q, r, phi, theta]``.

    Pitch makes the flight path horizontal (Beard & McLain eq. 5.16 with zero flight-path
    angle): ``tan(theta) = b/a``, ``a = cos(alpha) cos(beta)``,
    ``b = sin(phi) sin(beta) + cos(phi) sin(alpha) cos(beta)``.
    """
    a = math.cos(alpha_rad) * math.cos(beta_rad)
    b = (math.sin(bank_rad) * math.sin(beta_rad)
         + math.cos(bank_rad) * math.sin(alpha_rad) * math.cos(beta_rad))
    theta = math.atan2(b, a)
    u = airspeed_mps * a
    v = airspeed_mps * math.sin(beta_rad)
    w = airspeed_mps * math.sin(alpha_rad) * math.cos(beta_rad)
    p = -turn_rate_rps * math.sin(theta)
    q = turn_rate_rps * math.sin(bank_rad) * math.cos(theta)
    r = turn_rate_rps * math.cos(bank_rad) * math.cos(theta)
    return np.array([u, v, w, p, q, r, bank_rad, theta])


def trim(ev: Evaluator, airspeed_mps: float, bank_rad: float = 0.0,
         guess: TrimPoint | None = None) -> TrimPoint:
    """Steady level turn at ``bank_rad`` (0: straight and level), coordinated (zero
    sideslip) when the aircraft has a rudder.

    Raises
    ------
    FlightError
        If no trim is found (residual above 1e-4 g).
    """
    g = ev.g_mps2
    # Without a rudder the fourth unknown is the sideslip the turn needs, not the rudder.
    rud = ev.has_rudder
    if guess is None:
        x0 = np.array([0.05, 0.0, 0.0, 0.0, 0.4, g * math.tan(bank_rad) / airspeed_mps])
    else:
        x0 = np.array([guess.alpha_rad, guess.elevator_rad, guess.aileron_rad,
                       guess.rudder_rad if rud else guess.beta_rad, guess.throttle,
                       g * math.tan(bank_rad) / airspeed_mps])
    scale = np.array([g, g, g, 10.0, 10.0, 10.0])

    def res(z: np.ndarray) -> np.ndarray:
        a, de, da, dr_or_beta, thr, psidot = z
        beta = 0.0 if rud else dr_or_beta
        ev.set_state(turn_state(airspeed_mps, bank_rad, a, psidot, beta))
        ev.set_controls(de, da, dr_or_beta if rud else 0.0, thr)
        return ev.accelerations() / scale

    m = ev.max_rad
    r4 = m["rudder"] if rud else 0.5
    lo = [-0.2, -m["elevator"], -m["aileron"], -r4, 0.0, -5.0]
    hi = [0.4, m["elevator"], m["aileron"], r4, 1.0, 5.0]
    x0 = np.clip(x0, np.array(lo) + 1e-6, np.array(hi) - 1e-6)
    sol = least_squares(res, x0, bounds=(lo, hi), x_scale=[0.05, 0.05, 0.05, 0.05, 0.1, 0.5],
                        diff_step=1e-4, xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=400)
    worst = float(np.max(np.abs(res(sol.x))))
    if worst > 1e-4:
        raise FlightError(f"{ev.fdm.aircraft_dir}: no trim at {airspeed_mps:.2f} m/s, bank "
                          f"{math.degrees(bank_rad):.1f} deg (residual {worst:.2g})")
    a, de, da, z4, thr, psidot = (float(e) for e in sol.x)
    dr, beta = (z4, 0.0) if rud else (0.0, z4)
    x = turn_state(airspeed_mps, bank_rad, a, psidot, beta)
    return TrimPoint(airspeed_mps=airspeed_mps, bank_rad=bank_rad, alpha_rad=a,
                     theta_rad=float(x[7]), elevator_rad=de, aileron_rad=da, rudder_rad=dr,
                     throttle=thr, turn_rate_rps=psidot, p_rps=float(x[3]), q_rps=float(x[4]),
                     r_rps=float(x[5]), residual=worst, beta_rad=beta)
