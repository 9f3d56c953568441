"""One tightening step built from tangents, for circles (see :mod:`.tighten`).

A corner ``v`` between ``a`` and ``b`` goes around the circles that reach into the triangle
``a``-``v``-``b`` (the old legs are clear, so these are the circles that block the chord or
lie inside). Of all single corners ``p`` that keep those circles between the path and the
chord, the shortest is the apex of the two tangents: the ray from ``a`` that just clears
every such circle on ``v``'s side, met by the same ray from ``b``. (The set of such
corners is the wedge behind that apex, and the length ``|ap| + |pb|`` does not decrease
along either of its edges, so the apex is the minimum.) This finds in one construction what
the grid search of :func:`.tighten.tighten_many` approaches by trying 42 moves.

Which circles reach into each triangle is one :meth:`.obstacles.ZoneSet.triangle_circle_pairs`
query (numpy for the clear cases, shapely for the close ones), and the tightened paths are
checked against every circle with shapely once at the end (:func:`.tighten.tighten_many`).
The construction itself is numpy trigonometry on each chord's frame. A corner it cannot
place (an end inside a blocking circle, a tangent past the old leg, which means the circle is
not between the old path and the chord) is reported, and the caller falls back to the grid
search for it.
"""

from __future__ import annotations

import numpy as np

from cosim.planners.decoupled.obstacles import Obstacles, ZoneSet

#: Tangents are built to circles grown by this much (relative, plus absolute metres), so
#: that the new legs pass the true radius by a margin rounding cannot undo and shapely's
#: check (``distance <= radius`` is a hit) passes.
GROW = 1e-9
GROW_M = 1e-9
#: Circles inside a triangle but clear of its chord, up to which every way of passing them
#: (inside or outside the new corner) is tried.
MAX_FREE = 3
#: How far (radians) a tangent may pass the old leg's direction and still count as inside.
ANGLE_SLACK = 1e-9


def tangent_step(obst: Obstacles, radii: np.ndarray, a: np.ndarray, v: np.ndarray, b: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The shortest single corner of each ``a``-``v``-``b`` around the circles in its triangle.

    Parameters
    ----------
    obst : Obstacles
        Its line-of-sight set (circles only) is what the corners go around.
    radii : ndarray, shape (m, C)
        Per corner, its path's radius of every line-of-sight circle, metres.
    a, v, b : array_like, shape (m, 2)
        Previous point, corner and next point of each corner, metres.

    Returns
    -------
    length : ndarray, shape (m,)
        New length of the corner's two legs, metres (the chord's when no circle reaches into
        the triangle: the corner can go).
    point : ndarray, shape (m, 2)
        The new corner (on the chord, at ``v``'s foot point, when it can go).
    placed : ndarray of bool, shape (m,)
        False where the construction does not apply; the caller must search that corner
        another way (its ``length`` is ``inf``).
    """
    m = len(a)
    los = obst.los
    pa, pv, pb = (np.asarray(x, dtype=float).reshape(m, 2) for x in (a, v, b))
    # Which circles reach into each triangle.
    ri, ci = los.triangle_circle_pairs(pa, pv, pb, radii)
    length, point = _apexes(los.centres_m, pa, pv, pb, ri, ci, radii[ri, ci])
    placed = np.isfinite(length)
    point[~placed] = pv[~placed]
    _outside_trials(los, radii, pa, pv, pb, ri, ci, length, point, placed)
    return length, point, placed


def _outside_trials(los: ZoneSet, radii: np.ndarray, pa: np.ndarray, pv: np.ndarray, pb: np.ndarray,
                    ri: np.ndarray, ci: np.ndarray, length: np.ndarray, point: np.ndarray, placed: np.ndarray
                    ) -> None:
    """Corners with circles inside the triangle but clear of the chord may also pass them on
    the outside: the apex of every such choice (keeping those across the chord inside) that
    is shorter than the corner's apex is a candidate, taken if shapely finds its legs clear
    (``length`` and ``point`` updated in place). ``ri``, ``ci``: the (corner, circle) pairs
    of the circles that reach into each triangle.

    A circle that comes within its radius of the chord comes within it of the triangle (the
    chord is one of its sides), so only a corner with two or more circles in its triangle
    can have one across the chord and one clear of it: the chord is tested for those alone.
    """
    m, n_c = len(pa), len(los.radii_m)
    many = np.flatnonzero(placed & (np.bincount(ri, minlength=m) >= 2))
    if not len(many):
        return
    rc, cc = los.segment_circle_pairs(pa[many], pb[many], radii[many])
    # (Each circle at most once per corner, in either test.)
    across = np.zeros((m, n_c), dtype=bool)
    across[many[rc], cc] = True
    free = np.zeros((m, n_c), dtype=bool)
    free[ri, ci] = True
    free &= ~across
    n_free = free.sum(axis=1)
    rows = np.flatnonzero(placed & across.any(axis=1) & (n_free > 0) & (n_free <= MAX_FREE))
    if not len(rows):
        return
    g, tr, tc = _trials(across[rows], free[rows])
    g = rows[g]
    alt_len, alt_pt = _apexes(los.centres_m, pa[g], pv[g], pb[g], tr, tc, radii[g[tr], tc])
    better = np.flatnonzero(alt_len < length[g])
    if len(better):
        _keep_clear(los, radii, pa, pb, g[better], alt_len[better], alt_pt[better], length, point)


def _trials(across: np.ndarray, free: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every way of passing a corner's free circles but all of them inside (the apex found
    already), by corner and then by the bit mask of the free circles kept inside (in the
    circles' order), each keeping the circles across the chord inside.

    Parameters
    ----------
    across, free : ndarray of bool, shape (r, C)
        Per corner, the circles across its chord and those in its triangle clear of it.

    Returns
    -------
    g : ndarray of int
        The corner (row) of each trial.
    tr, tc : ndarray of int
        (trial, circle) pairs: the circles each trial keeps inside.
    """
    k = free.sum(axis=1)
    n_trials = (1 << k) - 1
    first = np.concatenate([[0], np.cumsum(n_trials)[:-1]])
    g = np.repeat(np.arange(len(k)), n_trials)
    mask = np.arange(len(g)) - first[g]
    # The circles across the chord: in every trial of their corner.
    ar, ac = np.nonzero(across)
    t_across = np.repeat(first[ar], n_trials[ar]) + (np.arange(n_trials[ar].sum())
                                                     - np.repeat(np.cumsum(n_trials[ar]) - n_trials[ar], n_trials[ar]))
    # A free circle (the q-th of its corner): in the trials whose mask has bit q.
    fr, fc = np.nonzero(free)
    q = np.arange(len(fr)) - np.concatenate([[0], np.cumsum(k)[:-1]])[fr]
    ft = np.repeat(np.arange(len(fr)), n_trials[fr])
    t_free = np.repeat(first[fr], n_trials[fr]) + (np.arange(len(ft)) - np.repeat(np.cumsum(n_trials[fr])
                                                                                   - n_trials[fr], n_trials[fr]))
    keep = (mask[t_free] >> q[ft]) & 1 == 1
    return g, np.concatenate([t_across, t_free[keep]]), np.concatenate([np.repeat(ac, n_trials[ar]), fc[ft][keep]])


def _keep_clear(los: ZoneSet, radii: np.ndarray, a: np.ndarray, b: np.ndarray, rows: np.ndarray,
                new_len: np.ndarray, new_pt: np.ndarray, length: np.ndarray, point: np.ndarray) -> None:
    """Take each trial corner (of row ``rows[q]``, ``new_len[q]``, ``new_pt[q]``) whose two legs
    shapely finds clear and which is shorter than the row's corner so far (``length`` and
    ``point`` updated in place)."""
    starts = np.stack([a[rows], new_pt], axis=1).reshape(-1, 2)
    ends = np.stack([new_pt, b[rows]], axis=1).reshape(-1, 2)
    hit = np.asarray(los.blocked(starts, ends, radii, np.repeat(rows, 2))).reshape(-1, 2)
    for q in np.flatnonzero(~hit.any(axis=1)).tolist():
        r = int(rows[q])
        if new_len[q] < length[r]:
            length[r], point[r] = new_len[q], new_pt[q]


def _apexes(centres: np.ndarray, a: np.ndarray, v: np.ndarray, b: np.ndarray, pr: np.ndarray,
            pc: np.ndarray, prad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Length and point of the tangents' apex of each corner ``a[r]``-``v[r]``-``b[r]`` around
    its blocking circles (the pairs ``pr``, ``pc`` with radii ``prad``); ``inf`` (and the
    point ``v``) where the construction does not apply."""
    m = len(a)
    ab = b - a
    chord = np.hypot(ab[:, 0], ab[:, 1])
    u = ab / np.where(chord > 0, chord, 1.0)[:, None]
    av, bv = v - a, v - b
    side = u[:, 0] * av[:, 1] - u[:, 1] * av[:, 0]
    # The normal towards v's side of the chord.
    n = np.where((side > 0)[:, None], np.column_stack([-u[:, 1], u[:, 0]]), np.column_stack([u[:, 1], -u[:, 0]]))
    ok = (chord > 0) & (side != 0)
    length = np.full(m, np.inf)
    point = v.copy()
    # No circle reaches into the triangle: the corner goes (its point is v's foot on the chord).
    free = ok & (np.bincount(pr, minlength=m) == 0)
    t = np.clip(np.einsum("ij,ij->i", av, u), 0.0, chord)
    length[free] = chord[free]
    point[free] = a[free] + t[free, None] * u[free]
    # Angles are measured from the chord, positive towards v: from a along a->b, from b along b->a.
    va = np.arctan2(np.einsum("ij,ij->i", av, n), np.einsum("ij,ij->i", av, u))
    vb = np.arctan2(np.einsum("ij,ij->i", bv, n), -np.einsum("ij,ij->i", bv, u))
    rr = prad * (1.0 + GROW) + GROW_M
    ca, cb = centres[pc] - a[pr], centres[pc] - b[pr]
    xa, ya = np.einsum("ij,ij->i", ca, u[pr]), np.einsum("ij,ij->i", ca, n[pr])
    xb, yb = -np.einsum("ij,ij->i", cb, u[pr]), np.einsum("ij,ij->i", cb, n[pr])
    da, db = np.hypot(xa, ya), np.hypot(xb, yb)
    into = (da <= rr) | (db <= rr)
    ta = np.full(m, -np.inf)
    tb = np.full(m, -np.inf)
    np.maximum.at(ta, pr, np.arctan2(ya, xa) + np.arcsin(np.minimum(rr / np.maximum(da, 1e-300), 1.0)))
    np.maximum.at(tb, pr, np.arctan2(yb, xb) + np.arcsin(np.minimum(rr / np.maximum(db, 1e-300), 1.0)))
    ok &= ~free & (np.bincount(pr[into], minlength=m) == 0)
    # The apex must lie inside the old triangle a-v-b: between the chord and each old leg.
    # (A circle the old leg already touches gives a tangent equal to the leg's angle up to
    # rounding, hence the slack.)
    ok &= (ta > 0.0) & (ta <= va + ANGLE_SLACK) & (tb > 0.0) & (tb <= vb + ANGLE_SLACK) & (ta + tb < np.pi)
    k = np.flatnonzero(ok)
    s = np.sin(ta[k] + tb[k])
    leg_a = chord[k] * np.sin(tb[k]) / s
    leg_b = chord[k] * np.sin(ta[k]) / s
    px, py = leg_a * np.cos(ta[k]), leg_a * np.sin(ta[k])
    length[k] = leg_a + leg_b
    point[k] = a[k] + px[:, None] * u[k] + py[:, None] * n[k]
    return length, point
