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
step tests the same corner of every path in one vectorised shapely call.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from cosim.planners.decoupled.distances import polylines_within, within
from cosim.planners.decoupled.obstacles import DIRECT_PAIRS, Obstacles
from cosim.planners.decoupled.tangent_step import near_rows, tangent_step

#: Fractions tried for each move, from the neighbour (or the chord) back to the corner.
PULL = np.linspace(0.0, 1.0, 7)
#: Points of the finer grid between the best coarse fraction and its blocked neighbour.
FINE = len(PULL)


#: Most (corner-circle pair x tried leg) tests done directly (one dwithin call, no tree).
NEAR_WORK = 4 * DIRECT_PAIRS
#: Up to this many corner-circle pairs per step, the near-circle filter runs in Python
#: (:func:`.tangent_step.near_rows`).
PYTHON_NEAR = 256
#: Steps of the fine grid, as ``np.linspace(0, FINE - 1, FINE)`` would make them.
_FINE_STEPS = np.arange(FINE, dtype=float)


def fine_grid(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """``np.linspace(lo, hi, FINE, axis=1)`` without its per-call overhead.

    The same arithmetic as numpy's (``start + arange * step``, the last point set to
    ``stop``), so the fractions, and with them the tightened paths, are bit-identical.

    Parameters
    ----------
    lo, hi : ndarray, shape (m,)
        First and last fraction of each row.

    Returns
    -------
    ndarray, shape (m, FINE)
    """
    step = (hi - lo) / (FINE - 1)
    out = _FINE_STEPS[None, :] * step[:, None] + lo[:, None]
    out[:, -1] = hi
    return out


def near_circles(obst: Obstacles, radii: np.ndarray, a: np.ndarray, v: np.ndarray,
                 b: np.ndarray) -> np.ndarray:
    """Which line-of-sight circles may block a move of each corner (conservatively).

    Every leg a move tries lies in the triangle ``a``-``v``-``b``, so a circle farther from
    the triangle's bounding box than its radius cannot block any of them. The test is
    slightly generous (a relative and absolute slack), so it never drops a circle that the
    exact test would count.

    Parameters
    ----------
    radii : ndarray, shape (m, C)
    a, v, b : ndarray, shape (m, 2)

    Returns
    -------
    ndarray of bool, shape (m, C)
    """
    lo = np.minimum(np.minimum(a, v), b)
    hi = np.maximum(np.maximum(a, v), b)
    c = obst.los.centres_m
    gx = np.maximum(np.maximum(lo[:, 0:1] - c[:, 0], c[:, 0] - hi[:, 0:1]), 0.0)
    gy = np.maximum(np.maximum(lo[:, 1:2] - c[:, 1], c[:, 1] - hi[:, 1:2]), 0.0)
    return gx * gx + gy * gy <= (radii * (1.0 + 1e-9) + 1e-9) ** 2


def _moves(obst: Obstacles, radii: np.ndarray, a: np.ndarray, v: np.ndarray, b: np.ndarray,
           f: np.ndarray, near: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Every tried move of each corner: its new length of the two legs and its point.

    Parameters
    ----------
    radii : ndarray, shape (m, C)
        Line-of-sight circle radii per corner's path.
    a, v, b : ndarray, shape (m, 2)
        Previous point, corner, next point.
    f : ndarray, shape (m, n)
        Fractions to try per corner.
    near : ndarray of bool, shape (m, C), optional
        The only circles that can block each corner (see :func:`near_circles`); only given
        when the line-of-sight set has no polygons, only used when the problem is small.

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
    # minimum/maximum rather than np.clip: the same values, a fraction of its call overhead.
    t = np.minimum(np.maximum(np.einsum("ij,ij->i", v - a, ab) / np.where(L2 > 0, L2, 1.0), 0.0), 1.0)
    w = a + t[:, None] * ab
    fc = f[:, :, None]
    A, B = a[:, None, :], b[:, None, :]
    slide_a = A + fc * (v - a)[:, None, :]
    slide_b = B + fc * (v - b)[:, None, :]
    pull = w[:, None, :] + fc * (v - w)[:, None, :]
    # Filled in place: broadcasting a and b into the buffers is cheaper than broadcast_to and
    # concatenate on these small arrays.
    starts3 = np.empty((m, 4 * n, 2))
    ends3 = np.empty((m, 4 * n, 2))
    starts3[:, :n] = slide_a
    starts3[:, n:3 * n] = A
    starts3[:, 3 * n:] = pull
    ends3[:, :n] = B
    ends3[:, n:2 * n] = slide_b
    ends3[:, 2 * n:3 * n] = pull
    ends3[:, 3 * n:] = B
    starts, ends = starts3.reshape(-1, 2), ends3.reshape(-1, 2)
    if near is not None and int(near.sum()) * 4 * n <= NEAR_WORK:
        # Each corner's legs only against the circles near it: the others cannot block them.
        hit = np.zeros((m, 4 * n), dtype=bool)
        ci, cj = np.nonzero(near)
        if len(ci):
            c = obst.los.centres_m[cj]
            h = within(starts3[ci, :, 0], starts3[ci, :, 1], ends3[ci, :, 0], ends3[ci, :, 1],
                       c[:, 0, None], c[:, 1, None], radii[ci, cj][:, None])
            # ci is sorted: OR the pairs of each corner together.
            starts_row = np.empty(len(ci), dtype=bool)
            starts_row[0] = True
            np.not_equal(ci[1:], ci[:-1], out=starts_row[1:])
            first = np.flatnonzero(starts_row)
            hit[ci[first]] = np.logical_or.reduceat(h, first, axis=0)
    elif len(starts) * len(obst.los.radii_m) <= DIRECT_PAIRS:
        hit = obst.los.blocked(starts, ends, np.repeat(radii, 4 * n, axis=0)).reshape(m, 4 * n)
    else:
        # Every tried leg lies in the triangle a-v-b: only obstacles touching it can block.
        hull = shapely.polygons(np.stack([a, v, b, a], axis=1))
        hit = obst.los.blocked_grouped(starts, ends, np.repeat(np.arange(m), 4 * n), hull,
                                       radii).reshape(m, 4 * n)
    blocked = hit[:, :3 * n].copy()
    blocked[:, 2 * n:] |= hit[:, 3 * n:]
    cand = np.concatenate([slide_a, slide_b, pull], axis=1)
    # The same sums of squares as np.linalg.norm, without its overhead.
    da, db = cand - A, B - cand
    length = np.sqrt(da[..., 0] * da[..., 0] + da[..., 1] * da[..., 1]) + \
        np.sqrt(db[..., 0] * db[..., 0] + db[..., 1] * db[..., 1])
    length[blocked] = np.inf
    return length, cand


def _best(obst: Obstacles, radii: np.ndarray, a: np.ndarray, v: np.ndarray, b: np.ndarray,
          f: np.ndarray, near: np.ndarray | None = None
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The shortest clear move of each corner (parameters as :func:`_moves`).

    Returns
    -------
    length, kind, index, point
        Per corner: new length of the two legs (``inf``: no clear move), the move (0 slide
        along a-v, 1 slide along v-b, 2 pull to the chord), the fraction's index and the point.
    """
    n = f.shape[1]
    length, cand = _moves(obst, radii, a, v, b, f, near)
    k = np.argmin(length, axis=1)
    rows = np.arange(len(a))
    return length[rows, k], k // n, k % n, cand[rows, k]


def tighten_many(polylines: list[np.ndarray], obst: Obstacles, los_radii: list[np.ndarray],
                 sweeps: int = 3, tol_m: float = 1e-2, tangents: bool = True) -> list[np.ndarray]:
    """Tighten every polyline (each with its own line-of-sight radii, see
    :meth:`Obstacles.los_radii`); returns new arrays.

    A path stops after ``sweeps`` passes or when a pass gains less than ``tol_m`` or 1e-5 of
    its length. The bookkeeping is per corner in Python floats (a snapshot has few paths).
    Where the line-of-sight set is circles only, each corner is placed at the apex of the
    tangents around the circles in its triangle (:func:`.tangent_step.tangent_step`) and the tightened paths are checked
    against every circle with shapely at the end; a path that fails that check, and any corner
    the construction cannot place, is searched on the grid of moves instead (:func:`_step`).
    ``tangents=False`` uses the grid search alone.
    """
    ps = [np.asarray(p, dtype=float).reshape(-1, 2).tolist() for p in polylines]
    radii_all = np.array(los_radii, dtype=float).reshape(len(ps), -1)
    radii_rows = radii_all.tolist()
    centres = obst.los.centres_m.tolist()
    # The near-circle filter and the tangents need circles only (see near_circles).
    use_near = not len(obst.los.polygons) and len(centres) > 0
    use_tangents = tangents and use_near
    active = [len(p) > 2 for p in ps]
    for _ in range(sweeps):
        if not any(active):
            break
        gained = [0.0] * len(ps)
        j = 1
        while True:
            idx = [c for c in range(len(ps)) if active[c] and j < len(ps[c]) - 1]
            if not idx:
                break
            a = [ps[c][j - 1] for c in idx]
            v = [ps[c][j] for c in idx]
            b = [ps[c][j + 1] for c in idx]
            radii = [radii_rows[c] for c in idx]
            length, point = _corner_moves(obst, centres, radii, radii_all[idx], a, v, b, use_near,
                                          use_tangents)
            for r, c in enumerate(idx):
                (ax, ay), (vx, vy), (bx, by) = a[r], v[r], b[r]
                old = _norm(vx - ax, vy - ay) + _norm(bx - vx, by - vy)
                new = length[r]
                if not (math.isfinite(new) and new < old - 1e-9):
                    continue
                gained[c] += old - new
                px, py = point[r]
                ux, uy, wx, wy = px - ax, py - ay, bx - px, by - py
                cross = ux * wy - uy * wx
                nu, nw = _norm(ux, uy), _norm(wx, wy)
                # A corner that reaches a neighbour or the chord disappears.
                if (nu < 1e-9 or nw < 1e-9 or
                        (abs(cross) <= 1e-9 * max(nu * nw, 1e-12) and ux * wx + uy * wy >= 0)):
                    del ps[c][j]
                else:
                    ps[c][j] = [px, py]
            j += 1
        # Only the active paths' lengths matter (an inactive path stays inactive).
        for c in range(len(ps)):
            if active[c]:
                active[c] = gained[c] >= max(tol_m, 1e-5 * _polyline_length(ps[c]))
    out = [np.array(p, dtype=float).reshape(-1, 2) for p in ps]
    if use_tangents:
        # The tangents are built, not searched: one shapely test of every tightened path
        # against every circle confirms them, and a path that fails is searched instead.
        bad = np.flatnonzero(polylines_within(out, obst.los.centres_m, radii_all).any(axis=1)).tolist()
        if bad:
            redo = tighten_many([polylines[k] for k in bad], obst, [los_radii[k] for k in bad], sweeps, tol_m,
                                tangents=False)
            for k, p in zip(bad, redo):
                out[k] = p
    return out


def _corner_moves(obst: Obstacles, centres: list[list[float]], radii: list[list[float]], radii_m: np.ndarray,
                  a: list, v: list, b: list, use_near: bool, use_tangents: bool
                  ) -> tuple[list[float], list[tuple[float, float]]]:
    """The best move of one corner of each path (see :func:`tighten_many`): its new length
    of the two legs (``inf``: none) and its point."""
    near_m, near = None, None
    if use_near and len(a) * len(centres) <= PYTHON_NEAR:
        near = near_rows(centres, radii, a, v, b)
    elif use_near:
        # Many corner-circle pairs: the vectorised filter (the same test).
        near_m = near_circles(obst, radii_m, np.array(a), np.array(v), np.array(b))
    if use_tangents:
        if near is None:
            near = [np.flatnonzero(r).tolist() for r in near_m]  # type: ignore[union-attr]
        length, point, placed = tangent_step(centres, obst.los.points, radii, near, a, v, b)
        rest = [r for r, ok in enumerate(placed) if not ok]
        if rest:
            l2, p2 = _corner_moves(obst, centres, [radii[r] for r in rest], radii_m[rest], [a[r] for r in rest],
                                   [v[r] for r in rest], [b[r] for r in rest], use_near, False)
            for r, q, pq in zip(rest, l2, p2):
                length[r], point[r] = q, pq
        return length, point
    return _step(obst, radii_m, np.array(a), np.array(v), np.array(b), near, near_m)


def _norm(x: float, y: float) -> float:
    """``np.linalg.norm`` of one 2-vector: the same sum of squares and square root."""
    return math.sqrt(x * x + y * y)


def _polyline_length(p: list[list[float]]) -> float:
    """Length of a polyline as ``np.sqrt((d * d).sum(axis=1)).sum()`` of its differences.

    numpy adds fewer than eight terms one after the other (as here) and more by pairwise
    summation, which is left to numpy.
    """
    legs = [_norm(q[0] - o[0], q[1] - o[1]) for o, q in zip(p, p[1:])]
    if len(legs) >= 8:
        return float(np.array(legs).sum())
    total = 0.0
    for x in legs:
        total += x
    return total


def _step(obst: Obstacles, radii: np.ndarray, a: np.ndarray, v: np.ndarray, b: np.ndarray,
          near: list[list[int]] | None, near_m: np.ndarray | None = None
          ) -> tuple[list[float], list[tuple[float, float]]]:
    """The grid search of one corner of every path: the coarse fractions through
    :func:`_best`, then the fine grid of the best interval. ``near_m`` may give ``near`` as
    the boolean matrix of :func:`near_circles`."""
    if near is not None and near_m is None:
        near_m = np.zeros(radii.shape, dtype=bool)
        for r, cs in enumerate(near):
            near_m[r, cs] = True
    length, kind, k, point = _best(obst, radii, a, v, b, np.broadcast_to(PULL, (len(a), len(PULL))), near_m)
    fine = np.flatnonzero((k > 0) & np.isfinite(length))
    if len(fine):
        grid = fine_grid(PULL[k[fine] - 1], PULL[k[fine]])
        l2, _, _, p2 = _best(obst, radii[fine], a[fine], v[fine], b[fine], grid,
                             None if near_m is None else near_m[fine])
        better = l2 < length[fine]
        length[fine[better]] = l2[better]
        point[fine[better]] = p2[better]
    return length.tolist(), [tuple(q) for q in point.tolist()]
