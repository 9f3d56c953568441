"""Pulling line-of-sight paths taut (beyond the thesis).

Greedy line of sight (``shorten_paths.m``) can only jump between the roadmap path's nodes,
which lie where the Voronoi diagram put them, often far from the zone the path goes around.
Each corner ``v`` between ``a`` and ``b`` in turn is moved, sweep after sweep:

- where the zones and threat ranges are circles, to the apex of the tangents from ``a`` and
  ``b`` to the circles in the triangle ``a``-``v``-``b`` (:mod:`.tangent_step`): the shortest
  single corner that keeps them on the path's side, built rather than searched; the finished
  paths are then checked against every circle with shapely;
- otherwise (polygons), or where that construction does not apply, to the shortest clear
  choice among points slid along its legs (``a``-``v`` or ``v``-``b``, keeping one leg on the
  old path) and points moved towards the chord ``a``-``b`` (a grid of moves, :func:`_step`).

Every move shortens the path (triangle inequality) and keeps the corner in its triangle, so
the roadmap still decides the route. All paths of a snapshot are tightened together: each
step tests the same corner of every path in one vectorised shapely query.
"""

from __future__ import annotations

import math
from itertools import pairwise

import numpy as np

from cosim.planners.decoupled.obstacles import Obstacles, lines_of
from cosim.planners.decoupled.tangent_step import tangent_step

#: Fractions tried for each move, from the neighbour (or the chord) back to the corner.
PULL = np.linspace(0.0, 1.0, 7)
#: Points of the finer grid between the best coarse fraction and its blocked neighbour.
FINE = len(PULL)


def _moves(obst: Obstacles, radii: np.ndarray, a: np.ndarray, v: np.ndarray, b: np.ndarray,
           f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every tried move of each corner: its new length of the two legs and its point.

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
    length : ndarray, shape (m, 3 n)
        New length of the two legs (``inf``: blocked) of each move: slides along a-v, slides
        along v-b, pulls to the chord, each over the fractions ``f``.
    point : ndarray, shape (m, 3 n, 2)
        The moved corner.
    """
    m, n = f.shape
    ab = b - a
    L2 = np.einsum("ij,ij->i", ab, ab)
    t = np.clip(np.einsum("ij,ij->i", v - a, ab) / np.where(L2 > 0, L2, 1.0), 0.0, 1.0)
    w = a + t[:, None] * ab
    fc = f[:, :, None]
    A, B = np.broadcast_to(a[:, None, :], (m, n, 2)), np.broadcast_to(b[:, None, :], (m, n, 2))
    slide_a = A + fc * (v - a)[:, None, :]
    slide_b = B + fc * (v - b)[:, None, :]
    pull = w[:, None, :] + fc * (v - w)[:, None, :]
    # The legs each move changes: slide_a-b, a-slide_b, and both legs of a pull.
    starts = np.concatenate([slide_a, A, pull, pull], axis=1).reshape(-1, 2)
    ends = np.concatenate([B, slide_b, A, B], axis=1).reshape(-1, 2)
    hit = obst.los.blocked(starts, ends, np.repeat(radii, 4 * n, axis=0)).reshape(m, 4 * n)
    blocked = hit[:, :3 * n].copy()
    blocked[:, 2 * n:] |= hit[:, 3 * n:]
    cand = np.concatenate([slide_a, slide_b, pull], axis=1)
    length = np.linalg.norm(cand - A[:, :1], axis=2) + np.linalg.norm(B[:, :1] - cand, axis=2)
    length[blocked] = np.inf
    return length, cand


def _best(obst: Obstacles, radii: np.ndarray, a: np.ndarray, v: np.ndarray, b: np.ndarray,
          f: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The shortest clear move of each corner (parameters as :func:`_moves`).

    Returns
    -------
    length, kind, index, point
        Per corner: new length of the two legs (``inf``: no clear move), the move (0 slide
        along a-v, 1 slide along v-b, 2 pull to the chord), the fraction's index and the point.
    """
    n = f.shape[1]
    length, cand = _moves(obst, radii, a, v, b, f)
    k = np.argmin(length, axis=1)
    rows = np.arange(len(a))
    return length[rows, k], k // n, k % n, cand[rows, k]


def tighten_many(polylines: list[np.ndarray], obst: Obstacles, los_radii: list[np.ndarray],
                 sweeps: int = 3, tol_m: float = 1e-2, tangents: bool = True) -> list[np.ndarray]:
    """Tighten every polyline (each with its own line-of-sight radii, see
    :meth:`Obstacles.los_radii`); returns new arrays.

    A path stops after ``sweeps`` passes or when a pass gains less than ``tol_m`` or 1e-5 of
    its length. Where the line-of-sight set is circles only, each corner is placed at the
    apex of the tangents around the circles in its triangle (:func:`.tangent_step.tangent_step`)
    and the tightened paths are checked against every circle with shapely at the end; a path
    that fails that check, and any corner the construction cannot place, is searched on the
    grid of moves instead (:func:`_step`). ``tangents=False`` uses the grid search alone.

    Invariants: every accepted move shortens its path (by more than 1 nm) and keeps both new
    legs clear of the line-of-sight circles and polygons, so the result is never longer than
    the input and never less clear.
    """
    ps = [np.asarray(p, dtype=float).reshape(-1, 2).tolist() for p in polylines]
    radii_all = np.array(los_radii, dtype=float).reshape(len(ps), -1)
    use_tangents = tangents and not len(obst.los.polygons) and len(obst.los.radii_m) > 0
    active = [len(p) > 2 for p in ps]
    for _ in range(sweeps):
        if not any(active):
            break
        gained = _sweep(obst, ps, active, radii_all, use_tangents)
        for c in range(len(ps)):
            if active[c]:
                # (The length only where the gain passes the absolute tolerance.)
                active[c] = gained[c] >= tol_m and gained[c] >= 1e-5 * _polyline_length(ps[c])
    out = [np.array(p, dtype=float).reshape(-1, 2) for p in ps]
    if use_tangents:
        # The tangents are built, not searched: one shapely test of every tightened path
        # against every circle confirms them, and a path that fails is searched instead.
        lines = lines_of(out)
        bad = np.flatnonzero(obst.los.touched(lines, radii_all)).tolist()
        if bad:
            redo = tighten_many([polylines[k] for k in bad], obst, [los_radii[k] for k in bad], sweeps, tol_m,
                                tangents=False)
            for k, p in zip(bad, redo, strict=True):
                out[k] = p
    return out


def _sweep(obst: Obstacles, ps: list[list[list[float]]], active: list[bool], radii_all: np.ndarray,
           use_tangents: bool) -> list[float]:
    """One pass over the corners of the active paths (``ps`` changed in place), corner ``j``
    of every path at once; returns each path's gain in length, metres."""
    gained = [0.0] * len(ps)
    # Paths that share their first corners (one source's paths to many goals) ask for the
    # same move: each distinct corner (its three points and its path's radii) is moved once.
    ids: dict[bytes, int] = {}
    rid = [ids.setdefault(row.tobytes(), len(ids)) for row in radii_all]
    j = 1
    while True:
        idx = [c for c in range(len(ps)) if active[c] and j < len(ps[c]) - 1]
        if not idx:
            return gained
        a = [ps[c][j - 1] for c in idx]
        v = [ps[c][j] for c in idx]
        b = [ps[c][j + 1] for c in idx]
        first: dict[tuple[float, ...], int] = {}
        slot = [first.setdefault((*a[r], *v[r], *b[r], rid[c]), r) for r, c in enumerate(idx)]
        rows = list(first.values())
        ul, up = _corner_moves(obst, radii_all[[idx[r] for r in rows]], [a[r] for r in rows], [v[r] for r in rows],
                               [b[r] for r in rows], use_tangents)
        at = dict(zip(rows, range(len(rows)), strict=True))
        length = [ul[at[q]] for q in slot]
        point = [up[at[q]] for q in slot]
        for r, c in enumerate(idx):
            old = math.dist(a[r], v[r]) + math.dist(v[r], b[r])
            if math.isfinite(length[r]) and length[r] < old - 1e-9:
                gained[c] += old - length[r]
                _move_corner(ps[c], j, a[r], point[r], b[r])
        j += 1


def _move_corner(p: list[list[float]], j: int, a: list[float], point: list[float],
                 b: list[float]) -> None:
    """Put corner ``j`` of ``p`` at ``point``; a corner that reaches a neighbour or the
    chord ``a``-``b`` disappears."""
    (ax, ay), (px, py), (bx, by) = a, point, b
    ux, uy, wx, wy = px - ax, py - ay, bx - px, by - py
    cross = ux * wy - uy * wx
    nu, nw = math.hypot(ux, uy), math.hypot(wx, wy)
    if nu < 1e-9 or nw < 1e-9 or (abs(cross) <= 1e-9 * max(nu * nw, 1e-12) and ux * wx + uy * wy >= 0):
        del p[j]
    else:
        p[j] = [px, py]


def _corner_moves(obst: Obstacles, radii: np.ndarray, a: list, v: list, b: list, use_tangents: bool
                  ) -> tuple[list[float], list[list[float]]]:
    """The best move of one corner of each path (see :func:`tighten_many`): its new length
    of the two legs (``inf``: none) and its point."""
    if not use_tangents:
        return _step(obst, radii, np.array(a), np.array(v), np.array(b))
    length, point, placed = tangent_step(obst, radii, a, v, b)
    rest = [r for r, ok in enumerate(placed) if not ok]
    if rest:
        l2, p2 = _step(obst, radii[rest], np.array([a[r] for r in rest]), np.array([v[r] for r in rest]),
                       np.array([b[r] for r in rest]))
        for r, q, pq in zip(rest, l2, p2, strict=True):
            length[r], point[r] = q, pq
    return length, point


def _polyline_length(p: list[list[float]]) -> float:
    """Length of a polyline given as a list of points, metres."""
    return sum(math.dist(o, q) for o, q in pairwise(p))


def _step(obst: Obstacles, radii: np.ndarray, a: np.ndarray, v: np.ndarray, b: np.ndarray
          ) -> tuple[list[float], list[list[float]]]:
    """The grid search of one corner of every path: the coarse fractions through
    :func:`_best`, then the fine grid between the best coarse fraction and its neighbour
    towards the old corner's blocked side."""
    length, _, k, point = _best(obst, radii, a, v, b, np.broadcast_to(PULL, (len(a), len(PULL))))
    fine = np.flatnonzero((k > 0) & np.isfinite(length))
    if len(fine):
        grid = np.linspace(PULL[k[fine] - 1], PULL[k[fine]], FINE, axis=1)
        l2, _, _, p2 = _best(obst, radii[fine], a[fine], v[fine], b[fine], grid)
        better = l2 < length[fine]
        length[fine[better]] = l2[better]
        point[fine[better]] = p2[better]
    return length.tolist(), point.tolist()
