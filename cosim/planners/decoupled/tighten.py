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
    hit = obst.los.blocked(starts, ends, radii, np.repeat(np.arange(m), 4 * n)).reshape(m, 4 * n)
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
    pts = [np.asarray(p, dtype=float).reshape(-1, 2) for p in polylines]
    radii_all = np.array(los_radii, dtype=float).reshape(len(pts), -1)
    use_tangents = tangents and not len(obst.los.polygons) and len(obst.los.radii_m) > 0
    # The polylines padded into one array (n, longest, 2), with their point counts.
    n_pts = np.array([len(p) for p in pts], dtype=int)
    ps = np.zeros((len(pts), max(n_pts, default=0), 2))
    for c, p in enumerate(pts):
        ps[c, :len(p)] = p
    active = n_pts > 2
    # Paths that share their first corners (one source's paths to many goals) ask for the
    # same move: each distinct corner (its three points and its path's radii) is moved once.
    rid = _distinct(radii_all)[1]
    for _ in range(sweeps):
        if not active.any():
            break
        gained = _sweep(obst, ps, n_pts, active, radii_all, rid.astype(float), use_tangents)
        # (The length only where the gain passes the absolute tolerance.)
        active &= gained >= tol_m
        active[active] = gained[active] >= 1e-5 * _lengths(ps[active], n_pts[active])
    out = [ps[c, :k].copy() for c, k in enumerate(n_pts.tolist())]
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


def _sweep(obst: Obstacles, ps: np.ndarray, n_pts: np.ndarray, active: np.ndarray, radii_all: np.ndarray,
           rid: np.ndarray, use_tangents: bool) -> np.ndarray:
    """One pass over the corners of the active paths (``ps`` and ``n_pts`` changed in place),
    corner ``j`` of every path at once; returns each path's gain in length, metres.

    ``rid`` numbers the distinct rows of ``radii_all``: a corner is moved once for all paths
    with the same three points and radii."""
    gained = np.zeros(len(ps))
    j = 1
    while True:
        idx = np.flatnonzero(active & (n_pts - 1 > j))
        if not len(idx):
            return gained
        a, v, b = ps[idx, j - 1], ps[idx, j], ps[idx, j + 1]
        first, slot = _distinct(np.column_stack([a, v, b, rid[idx]]))
        ul, up = _corner_moves(obst, radii_all[idx[first]], a[first], v[first], b[first], use_tangents)
        length, point = ul[slot], up[slot]
        old = _dist(a, v) + _dist(v, b)
        move = np.flatnonzero(np.isfinite(length) & (length < old - 1e-9))
        gained[idx[move]] += old[move] - length[move]
        _move_corners(ps, n_pts, idx[move], j, a[move], point[move], b[move])
        j += 1


def _distinct(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The first of each distinct row of ``rows`` (equal bytes), in order, and the index of
    each row's among them (a hash of each row's bytes: cheaper than sorting them)."""
    if not len(rows):
        return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
    r = np.ascontiguousarray(rows, dtype=float).reshape(len(rows), -1)
    if not r.shape[1]:  # (no circles: every row the same, empty one)
        return np.zeros(1, dtype=int), np.zeros(len(r), dtype=int)
    seen: dict[bytes, int] = {}
    at = [seen.setdefault(x, q) for q, x in enumerate(r.view(np.dtype((np.void, r.itemsize * r.shape[1])))
                                                       .reshape(-1).tolist())]
    first = np.fromiter(seen.values(), dtype=int, count=len(seen))
    order = np.zeros(len(r), dtype=int)
    order[first] = np.arange(len(first))
    return first, order[np.asarray(at, dtype=int)]


def _dist(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Distance between the rows of ``p`` and ``q``, metres."""
    return np.hypot(q[:, 0] - p[:, 0], q[:, 1] - p[:, 1])


def _lengths(ps: np.ndarray, n_pts: np.ndarray) -> np.ndarray:
    """Length of each padded polyline (its first ``n_pts`` points), metres."""
    if not len(ps):
        return np.zeros(0)
    legs = np.hypot(*np.moveaxis(np.diff(ps, axis=1), 2, 0))
    return np.where(np.arange(ps.shape[1] - 1)[None, :] < n_pts[:, None] - 1, legs, 0.0).sum(axis=1)


def _move_corners(ps: np.ndarray, n_pts: np.ndarray, rows: np.ndarray, j: int, a: np.ndarray,
                  point: np.ndarray, b: np.ndarray) -> None:
    """Put corner ``j`` of each path ``rows[q]`` at ``point[q]``; a corner that reaches a
    neighbour or the chord ``a``-``b`` disappears (the points after it move up)."""
    u, w = point - a, b - point
    cross = u[:, 0] * w[:, 1] - u[:, 1] * w[:, 0]
    nu, nw = np.hypot(u[:, 0], u[:, 1]), np.hypot(w[:, 0], w[:, 1])
    gone = ((nu < 1e-9) | (nw < 1e-9)
            | ((np.abs(cross) <= 1e-9 * np.maximum(nu * nw, 1e-12)) & (np.einsum("ij,ij->i", u, w) >= 0)))
    ps[rows[~gone], j] = point[~gone]
    drop = rows[gone]
    if len(drop):
        ps[drop, j:-1] = ps[drop, j + 1:]
        n_pts[drop] -= 1


def _corner_moves(obst: Obstacles, radii: np.ndarray, a: np.ndarray, v: np.ndarray, b: np.ndarray,
                  use_tangents: bool) -> tuple[np.ndarray, np.ndarray]:
    """The best move of one corner of each path (see :func:`tighten_many`): its new length
    of the two legs (``inf``: none) and its point."""
    if not use_tangents:
        return _step(obst, radii, a, v, b)
    length, point, placed = tangent_step(obst, radii, a, v, b)
    rest = np.flatnonzero(~placed)
    if len(rest):
        length[rest], point[rest] = _step(obst, radii[rest], a[rest], v[rest], b[rest])
    return length, point


def _step(obst: Obstacles, radii: np.ndarray, a: np.ndarray, v: np.ndarray, b: np.ndarray
          ) -> tuple[np.ndarray, np.ndarray]:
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
    return length, point
