"""Row families shared by both formulations (dynamics, polygons, big-M rows).

Every function adds one vectorised family to a :class:`~cosim.planners.combined.model.Rows`.
Big-M values are per row: the smallest M that still switches the row off over the implied
bounds of its variables, capped by the formulation's ``R``. This is coefficient tightening
(what a presolver does); the integer-feasible set and the optimum stay those of the model
with one large R, only the LP relaxation gets tighter.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from cosim.planners.combined.discretise import PointMass
from cosim.planners.combined.model import INF, Rows


@lru_cache(maxsize=32)
def polygon_coefficients(sides: int) -> np.ndarray:
    """Rows (sin(2 pi m / M), cos(2 pi m / M)) for m = 1..M (Eq. 14-15, Appendix C's order).

    Read-only (cached).
    """
    m = np.arange(1, sides + 1)
    c = np.column_stack((np.sin(2 * np.pi * m / sides), np.cos(2 * np.pi * m / sides)))
    c[np.abs(c) < 1e-15] = 0.0
    c.setflags(write=False)
    return c


def dynamics(rows: Rows, s: np.ndarray, f: np.ndarray, pm: PointMass) -> None:
    """``s[p, t+1] = A s[p, t] + B f[p, t]`` for t = 0..Nt-1 (Eq. 12).

    ``s`` has shape (Nv, Nt + 1, 4) (x, y, vx, vy) and ``f`` (Nv, >= Nt, 2) column indices.
    """
    nt = s.shape[1] - 1
    dt, kp, kv = pm.dt_s, pm.pos_per_force_m_per_n, pm.vel_per_force_mps_per_n
    for axis in (0, 1):
        nxt, cur = s[:, 1:, axis], s[:, :-1, axis]
        vel, force = s[:, :-1, 2 + axis], f[:, :nt, axis]
        cols = np.stack((nxt, cur, vel, force), axis=-1).reshape(-1, 4)
        rows.add("state_vector", cols, np.array([1.0, -1.0, -dt, -kp]), 0.0, 0.0)
    for axis in (0, 1):
        nxt, cur, force = s[:, 1:, 2 + axis], s[:, :-1, 2 + axis], f[:, :nt, axis]
        cols = np.stack((nxt, cur, force), axis=-1).reshape(-1, 3)
        rows.add("state_vector", cols, np.array([1.0, -1.0, -kv]), 0.0, 0.0)


def polygon_limit(rows: Rows, name: str, xy: np.ndarray, sides: int, limit: float) -> None:
    """``u_m . (a, b) <= limit`` for every m (Eq. 14/15) and every (a, b) pair in ``xy``.

    ``xy`` is an index array of shape (..., 2); one family of ``sides`` rows per pair.
    """
    coef = polygon_coefficients(sides)                                   # (M, 2)
    pairs = xy.reshape(-1, 2)
    cols = np.repeat(pairs[:, None, :], sides, axis=1).reshape(-1, 2)
    vals = np.tile(coef, (pairs.shape[0], 1))
    rows.add(name, cols, vals, -INF, limit)


def box_min(normals: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """min of ``n . p`` over the box ``lo <= p <= hi`` for each normal (broadcast over leading axes)."""
    return np.minimum(normals[..., 0] * lo[..., 0], normals[..., 0] * hi[..., 0]) + \
        np.minimum(normals[..., 1] * lo[..., 1], normals[..., 1] * hi[..., 1])


def outside_face(rows: Rows, name: str, pos: np.ndarray, relax: np.ndarray, normals: np.ndarray,
                 offsets: np.ndarray, lo: np.ndarray, hi: np.ndarray, big_r: float) -> None:
    """``n . p - c >= -M d``: the point is beyond the face unless ``d`` relaxes it (Eq. 16).

    Parameters
    ----------
    pos : ndarray of int, shape (N, 2)
        Position columns (x, y) of each row.
    relax : ndarray of int, shape (N,)
        The binary that relaxes each row.
    normals : ndarray, shape (N, 2); offsets : ndarray, shape (N,)
        The face of each row.
    lo, hi : ndarray, shape (N, 2)
        Implied bounds of each row's position.
    big_r : float
        Cap on M (the thesis's R).
    """
    m = np.clip(offsets - box_min(normals, lo, hi), 0.0, big_r)
    cols = np.column_stack((pos, relax))
    vals = np.column_stack((normals, m))
    rows.add(name, cols, vals, offsets, INF)


def at_point(rows: Rows, name: str, coord: np.ndarray, flag: np.ndarray, value: np.ndarray,
             lo: np.ndarray, hi: np.ndarray, big_r: float) -> None:
    """``|q - w| <= M (1 - b)`` as two rows per coordinate column (Eq. 17).

    ``coord``, ``flag``, ``value``, ``lo``, ``hi`` are flat arrays of equal length: the
    coordinate column, the binary, the target coordinate and the coordinate's bounds.
    """
    m_up = np.clip(hi - value, 0.0, big_r)      # q - w <= M (1 - b)
    m_dn = np.clip(value - lo, 0.0, big_r)      # q - w >= -M (1 - b)
    cols = np.column_stack((coord, flag))
    rows.add(name, cols, np.column_stack((np.ones_like(m_up), m_up)), -INF, value + m_up)
    rows.add(name, cols, np.column_stack((np.ones_like(m_dn), -m_dn)), value - m_dn, INF)
