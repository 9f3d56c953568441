"""Zero-order-hold discretisation of the point-mass model (thesis Eq. 12-13).

The continuous model is a double integrator per axis: state (x, y, vx, vy), input the
force (fx, fy), ``d(v)/dt = f / m``. The thesis discretised it with MATLAB's ``c2d``; the
exact zero-order hold is ``expm`` of the augmented matrix [[A, B], [0, 0]] * dt (what
``control.c2d(ss, dt, 'zoh')`` computes; the tests check the two agree). scipy is used here
instead of python-control because importing python-control costs about 3 s per process.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.linalg import expm


@dataclass(frozen=True)
class PointMass:
    """The discrete point mass ``s[t+1] = A s[t] + B f[t]``.

    Attributes
    ----------
    a : ndarray, shape (4, 4)
        State matrix for state (x m, y m, vx m/s, vy m/s).
    b : ndarray, shape (4, 2)
        Input matrix for force (fx N, fy N).
    dt_s : float
        Step, seconds.
    mass_kg : float
        Mass, kilograms.
    """

    a: np.ndarray
    b: np.ndarray
    dt_s: float
    mass_kg: float

    @property
    def pos_per_vel_s(self) -> float:
        """Position gain of the velocity over one step (dt, seconds)."""
        return float(self.a[0, 2])

    @property
    def pos_per_force_m_per_n(self) -> float:
        """Position gain of the force over one step, dt^2 / (2 m) (5.8824 in Appendix C)."""
        return float(self.b[0, 0])

    @property
    def vel_per_force_mps_per_n(self) -> float:
        """Velocity gain of the force over one step, dt / m (11.765 in Appendix C)."""
        return float(self.b[2, 0])


def continuous(mass_kg: float) -> tuple[np.ndarray, np.ndarray]:
    """The continuous matrices A, B of Eq. 13 for a point mass of ``mass_kg``."""
    a = np.zeros((4, 4))
    a[0, 2] = a[1, 3] = 1.0
    b = np.zeros((4, 2))
    b[2, 0] = b[3, 1] = 1.0 / mass_kg
    return a, b


@lru_cache(maxsize=64)
def point_mass(dt_s: float, mass_kg: float) -> PointMass:
    """Exact zero-order-hold discretisation of Eq. 13 for step ``dt_s`` (s), mass ``mass_kg`` (kg)."""
    a, b = continuous(mass_kg)
    aug = np.zeros((6, 6))
    aug[:4, :4] = a
    aug[:4, 4:] = b
    e = expm(aug * dt_s)
    ad, bd = e[:4, :4].copy(), e[:4, 4:].copy()
    # Exact zeros where the structure says so, so the sparse model has no 1e-17 entries.
    ad[np.abs(ad) < 1e-14] = 0.0
    bd[np.abs(bd) < 1e-14] = 0.0
    ad.setflags(write=False)
    bd.setflags(write=False)
    return PointMass(ad, bd, float(dt_s), float(mass_kg))
