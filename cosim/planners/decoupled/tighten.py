"""Pulling line-of-sight paths taut (beyond the thesis).

Greedy line of sight (``shorten_paths.m``) can only jump between the roadmap path's nodes,
which lie where the Voronoi diagram put them, often far from the zone the path goes around.
Each corner ``v`` between ``a`` and ``b`` is replaced by the shortest clear choice among points
slid along its legs (``a``-``v`` or ``v``-``b``, keeping one leg on the old path) and points
moved towards the chord ``a``-``b``. By the triangle inequality every move shortens the path,
and the path keeps its side of every obstacle, so the roadmap still decides the route.

All paths of a snapshot are tightened together: each step tests the same corner of every
path in one vectorised shapely call.
"""

from __future__ import annotations

import numpy as np
import shapely

from cosim.planners.decoupled.obstacles import DIRECT_PAIRS, Obstacles

#: Fractions tried for each move, from the neighbour (or the chord) back to the corner.
PULL = np.linspace(0.0, 1.0, 7)
#: Points of the finer grid between the best coarse fraction and its blocked neighbour.
FINE = len(PULL)


def _best(obst: Obstacles, radii: np.ndarray, a: np.ndarray, v: np.ndarray, b: np.ndarray,
          f: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The shortest clear move of each corner.

    Parameters
    ----------
    radii : ndarray, shape (m, C)
        Line-of-sight circle radii per corner's path.
    a, v, b : ndarray, shape (m, 2)
        Previous point, corner, next point.
    f : ndarray, shape (m, n)
        Fractions to try per corner.

    Returns
    -------
    length, kind, index, point
        Per corner: new length of the two legs (``inf``: no clear move), the move (0 slide
        along a-v, 1 slide along v-b, 2 pull to the chord), the fraction's index and the point.
    """
    m, n = f.shape
    ab = b - a
    L2 = np.einsum("ij,ij->i", ab, ab)
    t = np.clip(np.einsum("ij,ij->i", v - a, ab) / np.where(L2 > 0, L2, 1.0), 0.0, 1.0)
    w = a + t[:, None] * ab
    fc = f[:, :, None]
    A, B = a[:, None, :], b[:, None, :]
    slide_a = A + fc * (v - a)[:, None, :]
    slide_b = B + fc * (v - b)[:, None, :]
    pull = w[:, None, :] + fc * (v - w)[:, None, :]
    An, Bn = np.broadcast_to(A, (m, n, 2)), np.broadcast_to(B, (m, n, 2))
    starts = np.concatenate([slide_a, An, An, pull], axis=1).reshape(-1, 2)
    ends = np.concatenate([Bn, slide_b, pull, Bn], axis=1).reshape(-1, 2)
    if len(starts) * len(obst.los.radii_m) <= DIRECT_PAIRS:
        hit = obst.los.blocked(starts, ends, np.repeat(radii, 4 * n, axis=0)).reshape(m, 4 * n)
    else:
        # Every tried leg lies in the triangle a-v-b: only obstacles touching it can block.
        hull = shapely.polygons(np.stack([a, v, b, a], axis=1))
        hit = obst.los.blocked_grouped(starts, ends, np.repeat(np.arange(m), 4 * n), hull,
                                       radii).reshape(m, 4 * n)
    ok = np.concatenate([~hit[:, :n], ~hit[:, n:2 * n], ~(hit[:, 2 * n:3 * n] | hit[:, 3 * n:])], axis=1)
    cand = np.concatenate([slide_a, slide_b, pull], axis=1)
    length = np.linalg.norm(cand - A, axis=2) + np.linalg.norm(B - cand, axis=2)
    length[~ok] = np.inf
    k = np.argmin(length, axis=1)
    rows = np.arange(m)
    return length[rows, k], k // n, k % n, cand[rows, k]


def tighten_many(polylines: list[np.ndarray], obst: Obstacles, los_radii: list[np.ndarray],
                 sweeps: int = 3, tol_m: float = 1e-2) -> list[np.ndarray]:
    """Tighten every polyline (each with its own line-of-sight radii, see
    :meth:`Obstacles.los_radii`); returns new arrays.

    A path stops after ``sweeps`` passes or when a pass gains less than ``tol_m`` or 1e-5 of
    its length.
    """
    ps = [np.asarray(p, dtype=float).copy() for p in polylines]
    radii_all = np.array(los_radii, dtype=float).reshape(len(ps), -1)
    active = np.array([len(p) > 2 for p in ps], dtype=bool)
    for _ in range(sweeps):
        if not active.any():
            break
        gained = np.zeros(len(ps))
        j = 1
        while True:
            idx = np.array([c for c in np.flatnonzero(active) if j < len(ps[c]) - 1], dtype=int)
            if len(idx) == 0:
                break
            a = np.array([ps[c][j - 1] for c in idx])
            v = np.array([ps[c][j] for c in idx])
            b = np.array([ps[c][j + 1] for c in idx])
            old = np.linalg.norm(v - a, axis=1) + np.linalg.norm(b - v, axis=1)
            radii = radii_all[idx]
            length, kind, k, point = _best(obst, radii, a, v, b, np.broadcast_to(PULL, (len(idx), len(PULL))))
            fine = np.flatnonzero((k > 0) & np.isfinite(length))
            if len(fine):
                grid = np.linspace(PULL[k[fine] - 1], PULL[k[fine]], FINE, axis=1)
                l2, _, _, p2 = _best(obst, radii[fine], a[fine], v[fine], b[fine], grid)
                better = l2 < length[fine]
                length[fine[better]] = l2[better]
                point[fine[better]] = p2[better]
            better = np.isfinite(length) & (length < old - 1e-9)
            np.add.at(gained, idx[better], (old - length)[better])
            u, w = point - a, b - point
            cross = u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0]
            nu, nw = np.linalg.norm(u, axis=1), np.linalg.norm(w, axis=1)
            # A corner that reaches a neighbour or the chord disappears.
            gone = better & ((nu < 1e-9) | (nw < 1e-9) |
                             ((np.abs(cross) <= 1e-9 * np.maximum(nu * nw, 1e-12))
                              & (np.einsum("ij,ij->i", u, w) >= 0)))
            for r in np.flatnonzero(better & ~gone):
                ps[idx[r]][j] = point[r]
            for r in np.flatnonzero(gone):
                ps[idx[r]] = np.delete(ps[idx[r]], j, axis=0)
            j += 1
        length = np.array([np.linalg.norm(np.diff(p, axis=0), axis=1).sum() for p in ps])
        active &= gained >= np.maximum(tol_m, 1e-5 * length)
    return ps
