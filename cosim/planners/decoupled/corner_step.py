"""One tightening step of a few corners, for small snapshots (see :mod:`.tighten`).

:func:`cosim.planners.decoupled.tighten._both` on a handful of corners spends most of its
time in the fixed cost of some hundred numpy calls on tiny arrays. Here everything that is
one number per corner (the chord, its foot point, the old length, the near circles, the
choice of the best move) is plain Python float arithmetic, and only the tried moves go
through numpy and shapely, in two passes as in the two-pass search: the 21 coarse moves of
every corner, then the 21 of the fine grid where a corner's best coarse move leaves an
interval to refine (the candidate points in two operations, their legs in two gathers, one
zone test, :func:`.distances.within`, and the leg lengths). Every value is
computed with the same IEEE operations in the same order as ``_both``, and minima are taken
over the same candidates in the same order (first minimum wins, as ``np.argmin``), so the
result is the same to the last bit.
"""

from __future__ import annotations

import math

import numpy as np

from cosim.planners.decoupled.distances import within

#: Coarse fractions per move type (``tighten.PULL``) and fine points per coarse interval.
N_COARSE = 7
N_FINE = 7
#: Rows of the point table (slid along a-v, slid along v-b, pulled, a, b) at the start and
#: the end of each tried leg.
_LEG_START = [0, 3, 3, 2]
_LEG_END = [4, 1, 2, 4]


def near_rows(centres: list[list[float]], radii: list[list[float]], a: list, v: list, b: list
              ) -> list[list[int]]:
    """:func:`.tighten.near_circles` as lists: the circles each corner's moves may touch.

    Parameters
    ----------
    centres : list of [x, y]
        Line-of-sight circle centres, metres.
    radii : list of list of float
        Per corner, its path's radius of every circle, metres.
    a, v, b : list of (x, y)
        Previous point, corner and next point of each corner.
    """
    out = []
    for r, (pa, pv, pb) in enumerate(zip(a, v, b)):
        lox, loy = min(min(pa[0], pv[0]), pb[0]), min(min(pa[1], pv[1]), pb[1])
        hix, hiy = max(max(pa[0], pv[0]), pb[0]), max(max(pa[1], pv[1]), pb[1])
        row = []
        for c, (cx, cy) in enumerate(centres):
            gx = max(max(lox - cx, cx - hix), 0.0)
            gy = max(max(loy - cy, cy - hiy), 0.0)
            rr = radii[r][c] * (1.0 + 1e-9) + 1e-9
            if gx * gx + gy * gy <= rr * rr:
                row.append(c)
        out.append(row)
    return out


def _argmin(values: list[float]) -> int:
    """Index of the first smallest value (``np.argmin`` without NaNs)."""
    return values.index(min(values))


def small_step(fractions: np.ndarray, centres: list[list[float]], radii: list[list[float]],
               near: list[list[int]], a: list, v: list, b: list
               ) -> tuple[list[float], list[tuple[float, float]]]:
    """The best clear move of each corner, as :func:`.tighten._both` finds it.

    Parameters
    ----------
    fractions : ndarray, shape (na,)
        ``tighten._ALL``: the coarse fractions, then the fine grid of each coarse interval.
    centres : list of [x, y]
        Line-of-sight circle centres, metres.
    radii : list of list of float
        Per corner, its path's radius of every circle, metres.
    near : list of list of int
        Per corner, the circles that may block its moves (:func:`near_rows`).
    a, v, b : list of (x, y)
        Previous point, corner and next point of each corner, metres.

    Returns
    -------
    length : list of float
        New length of the corner's two legs (``inf``: no clear move), metres.
    point : list of (float, float)
        The moved corner.
    """
    m = len(a)
    n, fine_n = N_COARSE, N_FINE
    # Per corner: the bases and directions of the slide along a-v (a + f (v - a)), the slide
    # along v-b (b + f (v - b)) and the pull to the chord (w + f (v - w)), then a and b with
    # no direction (a + f 0 is a), so that one product and one sum give every point.
    base_x, base_y, dir_x, dir_y = [], [], [], []
    for pa, pv, pb in zip(a, v, b):
        ax, ay = pa[0], pa[1]
        bx, by = pb[0], pb[1]
        abx, aby = bx - ax, by - ay
        l2 = abx * abx + aby * aby
        t = ((pv[0] - ax) * abx + (pv[1] - ay) * aby) / (l2 if l2 > 0 else 1.0)
        t = min(max(t, 0.0), 1.0)
        wx, wy = ax + t * abx, ay + t * aby
        base_x.append((ax, bx, wx, ax, bx))
        base_y.append((ay, by, wy, ay, by))
        dir_x.append((pv[0] - ax, pv[0] - bx, pv[0] - wx, 0.0, 0.0))
        dir_y.append((pv[1] - ay, pv[1] - by, pv[1] - wy, 0.0, 0.0))
    # x and y planes first and the fractions last, so that every array numpy works on is
    # contiguous (its loops then run once per operation, not once per row).
    g = np.array([[base_x, base_y], [dir_x, dir_y]], dtype=float)       # (2, 2, m, 5)
    # The coarse fractions for every corner, then the fine grid of the interval each corner's
    # best coarse move leaves open: two zone tests of 21 moves per corner, not one of 147.
    length, cand = _tried(g, np.broadcast_to(fractions[:n], (m, n)), centres, radii, near,
                          list(range(m)))
    rows = length.tolist()
    out_len: list[float] = []
    out_pt: list[tuple[float, float]] = []
    picks: list[tuple[int, int]] = []
    refine: list[int] = []
    lows: list[int] = []
    for r in range(m):
        lr = rows[r]
        coarse = lr[0] + lr[1] + lr[2]
        kc = _argmin(coarse)
        best = coarse[kc]
        kind, k = divmod(kc, n)
        out_len.append(best)
        picks.append((kind, k))
        if k > 0 and math.isfinite(best):
            refine.append(r)
            lows.append(n + (k - 1) * fine_n)
    out_pt = [tuple(cand[:, r, kind, k].tolist()) for r, (kind, k) in enumerate(picks)]
    if refine:
        fine_fr = np.array([fractions[lo:lo + fine_n] for lo in lows], dtype=float)
        f_len, f_cand = _tried(g[:, :, refine], fine_fr, centres, radii, near, refine)
        f_rows = f_len.tolist()
        for q, r in enumerate(refine):
            lr = f_rows[q]
            fine = lr[0] + lr[1] + lr[2]
            kf = _argmin(fine)
            if fine[kf] < out_len[r]:
                out_len[r] = fine[kf]
                out_pt[r] = tuple(f_cand[:, q, kf // fine_n, kf % fine_n].tolist())
    return out_len, out_pt


def _tried(g: np.ndarray, fractions: np.ndarray, centres: list[list[float]], radii: list[list[float]],
           near: list[list[int]], corners: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """Leg lengths (``inf`` where a leg is blocked) and points of the moves at ``fractions``.

    Parameters
    ----------
    g : ndarray, shape (2, 2, m, 5)
        Bases and directions of the moves of ``m`` corners (see :func:`small_step`).
    fractions : ndarray, shape (m, na)
        The fractions tried, per corner.
    corners : list of int
        The index of each of the ``m`` corners in ``radii`` and ``near``.

    Returns
    -------
    length : ndarray, shape (m, 3, na)
    cand : ndarray, shape (2, m, 3, na)
    """
    m, na = fractions.shape
    pts = g[0, :, :, :, None] + fractions[None, :, None, :] * g[1, :, :, :, None]  # (2, m, 5, na)
    cand = pts[:, :, :3]
    ci = [q for q, r in enumerate(corners) for _ in near[r]]
    cj = [c for r in corners for c in near[r]]
    hit = np.zeros((m, 4, na), dtype=bool)
    if ci:
        # The legs, in _moves's order: slid point -> b, a -> slid point, a -> pulled point,
        # pulled point -> b.
        s, e = pts[:, :, _LEG_START], pts[:, :, _LEG_END]
        if len(ci) != m:
            s, e = s[:, ci], e[:, ci]
        cxy = np.array([centres[c] for c in cj], dtype=float)
        rad = np.array([[[radii[corners[q]][c]]] for q, c in zip(ci, cj)], dtype=float)
        h = within(s[0], s[1], e[0], e[1], cxy[:, 0, None, None], cxy[:, 1, None, None], rad)
        if len(ci) == m and len(set(ci)) == m:
            hit = h
        else:
            for p, q in enumerate(ci):
                hit[q] |= h[p]
    blocked = hit[:, :3].copy()
    blocked[:, 2] |= hit[:, 3]
    da = cand - pts[:, :, 3:4]
    db = pts[:, :, 4:5] - cand
    da *= da
    db *= db
    length = np.sqrt(da[0] + da[1]) + np.sqrt(db[0] + db[1])
    length[blocked] = np.inf
    return length, cand
