"""Bounds implied by the dynamics: where each UAV can be at each step.

These boxes are valid consequences of the model's own constraints (box limits on speed and
force, the point-mass update), so using them as column bounds and to size every big-M row
leaves the MILP's integer-feasible set, and hence its optimum, unchanged; it only tightens
the LP relaxation (the thesis's R = 1e5 makes it very weak). They also give the quick
reachability check that names an unreachable target before any solve.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cosim.planners.combined.discretise import PointMass


@dataclass(frozen=True)
class StepBoxes:
    """Per-UAV, per-step bounds, shape (Nv, Nt + 1, 2) each (axis 2: x, y).

    Attributes
    ----------
    pos_lo_m, pos_hi_m : ndarray
        Position bounds, metres (already clipped to the field bounds of the model).
    vel_lo_mps, vel_hi_mps : ndarray
        Velocity bounds, m/s.
    """

    pos_lo_m: np.ndarray
    pos_hi_m: np.ndarray
    vel_lo_mps: np.ndarray
    vel_hi_mps: np.ndarray


def step_boxes(p0_m: np.ndarray, v0_mps: np.ndarray, steps: int, pm: PointMass,
               vbox_mps: float, fbox_n: float, field_lo_m: np.ndarray,
               field_hi_m: np.ndarray) -> StepBoxes:
    """Interval bounds of positions and velocities at steps 0..``steps``.

    Parameters
    ----------
    p0_m, v0_mps : ndarray, shape (Nv, 2)
        Initial positions (m) and velocities (m/s).
    steps : int
        Nt.
    pm : PointMass
        The discrete model.
    vbox_mps, fbox_n : float
        Per-axis bounds on velocity components (m/s) and force components (N) that the
        model enforces (its column bounds).
    field_lo_m, field_hi_m : ndarray, shape (2,)
        The model's position bounds, metres.
    """
    nv = p0_m.shape[0]
    k = pm.vel_per_force_mps_per_n * fbox_n          # most velocity change per step, m/s
    # Lower and upper bounds side by side on axis 0 (lo, hi): the same operations as one
    # bound at a time, in half the numpy calls (this runs before every model build).
    tk = np.arange(steps + 1)[:, None] * k
    v = np.empty((2, nv, steps + 1, 2))
    np.subtract(v0_mps[:, None, :], tk, out=v[0])
    np.add(v0_mps[:, None, :], tk, out=v[1])
    np.maximum(v[0], -vbox_mps, out=v[0])
    np.minimum(v[1], vbox_mps, out=v[1])
    v[:, :, 0] = v0_mps
    # One step moves dt * (v[t] + v[t+1]) / 2 (the exact ZOH update of a double integrator).
    half = 0.5 * pm.dt_s
    d = half * (v[:, :, :-1] + v[:, :, 1:])
    p = np.empty((2, nv, steps + 1, 2))
    p[:, :, 0] = 0.0
    np.cumsum(d, axis=2, out=p[:, :, 1:])
    p += p0_m[:, None, :]
    np.maximum(p[0], field_lo_m, out=p[0])
    np.minimum(p[1], field_hi_m, out=p[1])
    p[:, :, 0] = p0_m
    return StepBoxes(p[0], p[1], v[0], v[1])


def max_distance_m(speed0_mps: float, steps: int, dt_s: float, vmax_mps: float) -> float:
    """Farthest a UAV can get in ``steps`` steps: the first step averages the initial and
    the top speed, every later one moves at most the top speed ``vmax_mps`` times ``dt_s``."""
    if steps <= 0:
        return 0.0
    return dt_s * 0.5 * (speed0_mps + vmax_mps) + (steps - 1) * dt_s * vmax_mps


def polygon_vertex_speed(limit: float, sides: int) -> float:
    """The largest magnitude inside the ``sides``-gon whose faces are at ``limit`` (its circumradius)."""
    return limit / math.cos(math.pi / sides)
