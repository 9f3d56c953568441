"""Finite-difference linearisation of a JSBSim aircraft about a trim point.

JSBSim's own ``FGLinearization`` gave wrong angle-of-attack and sideslip columns for small
models with alpha-dot terms, and garbage in the motor row; central differences of the body
accelerations that JSBSim reports at frozen states (see :mod:`cosim.flight.trim`) avoid both.
The motor and propeller are treated as quasi-steady: their speed settles at every perturbed
state, so the throttle column is the steady thrust change (the propeller's 0.05-0.1 s lag is
far faster than the airspeed loop that uses it).

States ``x = [u, v, w, p, q, r, phi, theta, h]`` (m/s, rad/s, rad, m), inputs
``[elevator_rad, aileron_rad, rudder_rad, throttle]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cosim.flight.trim import Evaluator, TrimPoint, turn_state

STATES = ("u", "v", "w", "p", "q", "r", "phi", "theta", "h")
INPUTS = ("elevator", "aileron", "rudder", "throttle")
#: Central-difference steps per state and input (m/s, rad/s, rad, m, rad, throttle).
_DX = np.array([0.05, 0.05, 0.05, 0.02, 0.02, 0.02, 0.005, 0.005, 1.0])
_DU = np.array([0.005, 0.005, 0.005, 0.01])


@dataclass(frozen=True)
class LinearModel:
    """``xdot = A (x - x0) + B (u - u0)`` about a trim point."""

    A: np.ndarray
    B: np.ndarray
    x0: np.ndarray
    u0: np.ndarray
    trim: TrimPoint

    def lateral(self) -> tuple[np.ndarray, np.ndarray]:
        """States ``[v, p, r, phi]``, inputs ``[aileron, rudder]``."""
        i = [1, 3, 5, 6]
        return self.A[np.ix_(i, i)], self.B[np.ix_(i, [1, 2])]

    def longitudinal(self) -> tuple[np.ndarray, np.ndarray]:
        """States ``[u, w, q, theta, h]``, inputs ``[elevator, throttle]``."""
        i = [0, 2, 4, 7, 8]
        return self.A[np.ix_(i, i)], self.B[np.ix_(i, [0, 3])]


def linearise(ev: Evaluator, tp: TrimPoint) -> LinearModel:
    """Central-difference Jacobians of the full nonlinear JSBSim model at ``tp``."""
    x0 = np.append(turn_state(tp.airspeed_mps, tp.bank_rad, tp.alpha_rad, tp.turn_rate_rps,
                              tp.beta_rad), ev.h_sl_m)
    u0 = np.array([tp.elevator_rad, tp.aileron_rad, tp.rudder_rad, tp.throttle])
    h0 = ev.h_sl_m

    def f(x: np.ndarray, u: np.ndarray) -> np.ndarray:
        ev.h_sl_m = float(x[8])
        try:
            return ev.derivatives(x[:8], u)
        finally:
            ev.h_sl_m = h0

    n, m = len(x0), len(u0)
    A = np.zeros((n, n))
    B = np.zeros((n, m))
    for j in range(n):
        d = np.zeros(n)
        d[j] = _DX[j]
        A[:, j] = (f(x0 + d, u0) - f(x0 - d, u0)) / (2 * _DX[j])
    for j in range(m):
        d = np.zeros(m)
        d[j] = _DU[j]
        B[:, j] = (f(x0, u0 + d) - f(x0, u0 - d)) / (2 * _DU[j])
    return LinearModel(A=A, B=B, x0=x0, u0=u0, trim=tp)
