"""Row families of the state-aware improved MILP: the turn limit and pairwise separation.

Turn limit: an aircraft that turns by banking (bank limit ``phi``) has the same lateral
acceleration ``a = g tan(phi)`` at every speed, so its turn radius at speed ``v`` is
``v^2 / a``. With the tightest radius ``R`` at ``vmax_mps`` (``turn_radius_m``; the
envelope's ``min_turn_radius_m`` is measured at cruise), ``a = vmax^2 / R``
(:attr:`Problem.turn_accel_mps2`). Over one step the velocity may then change by at most
``a dt``: ``|v[t+1] - v[t]| <= a dt``, written like the speed polygon as ``M`` rows
``u_m . (v[t+1] - v[t]) <= a dt cos(pi / M)`` (the polygon inside the circle, so the limit
holds exactly). From step 0, whose velocity is the release velocity, on.

Separation (Richards & How): at every step each pair of UAVs is at least ``d`` apart in x
or in y (four binaries, at least one row kept), so their distance is at least ``d``.
"""

from __future__ import annotations

import math

import numpy as np

from cosim.planners.combined.model import INF, Columns, Rows
from cosim.planners.combined.problem import Problem
from cosim.planners.combined.rowlib import polygon_coefficients


def turn_rows(rows: Rows, s: np.ndarray, pb: Problem) -> None:
    """``|v[t+1] - v[t]| <= turn_accel * dt`` as polygon rows, t = 0..Nt-1.

    ``s`` is the state block (Nv, Nt + 1, 4).
    """
    assert pb.turn_accel_mps2 is not None
    m = pb.options.polygon_sides
    u = polygon_coefficients(m)                                            # (M, 2)
    nxt, cur = s[:, 1:, 2:4].reshape(-1, 2), s[:, :-1, 2:4].reshape(-1, 2)
    n = nxt.shape[0]
    cols = np.concatenate((np.repeat(nxt[:, None, :], m, axis=1), np.repeat(cur[:, None, :], m, axis=1)), axis=-1)
    vals = np.concatenate((np.broadcast_to(u, (n, m, 2)), -np.broadcast_to(u, (n, m, 2))), axis=-1)
    limit = pb.turn_accel_mps2 * pb.options.dt_s * math.cos(math.pi / m)
    rows.add("turn", cols.reshape(-1, 4), vals.reshape(-1, 4), -INF, limit)


def separation_rows(cols: Columns, rows: Rows, s: np.ndarray, pb: Problem, lo: np.ndarray, hi: np.ndarray,
                    big_r: float) -> None:
    """Every pair at least ``separation_m`` apart in x or y at steps 1..Nt.

    ``lo``/``hi`` (Nv, Nt + 1, 2) are the position bounds the big-M values are computed over
    (infinite for the untightened model, whose M is then ``big_r``).
    """
    d = float(pb.options.separation_m or 0.0)
    p, q = np.triu_indices(pb.nv, k=1)
    if p.size == 0 or d <= 0.0:
        return
    nt = pb.steps
    c = cols.add("separation", (p.size, nt, 4), 0.0, 1.0, binary=True)
    pos = s[:, 1:, 0:2]
    for axis in (0, 1):
        for k, (a, b) in enumerate(((p, q), (q, p))):
            # x_a - x_b >= d - M c: M is d less the smallest x_a - x_b over the boxes.
            m = np.clip(d - (lo[a, 1:, axis] - hi[b, 1:, axis]), 0.0, big_r)
            trip = np.stack((pos[a, :, axis], pos[b, :, axis], c[:, :, 2 * axis + k]), axis=-1)
            vals = np.stack((np.ones_like(m), -np.ones_like(m), m), axis=-1)
            rows.add("separation", trip.reshape(-1, 3), vals.reshape(-1, 3), d, INF)
    rows.add("separation", c.reshape(-1, 4), 1.0, -INF, 3.0)
