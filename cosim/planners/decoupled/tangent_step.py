"""One tightening step built from tangents, for circles (see :mod:`.tighten`).

A corner ``v`` between ``a`` and ``b`` goes around the circles that reach into the triangle
``a``-``v``-``b`` (the old legs are clear, so these are the circles that block the chord or
lie inside). Of all single corners ``p`` that keep those circles between the path and the
chord, the shortest is the apex of the two tangents: the ray from ``a`` that just clears
every such circle on ``v``'s side, met by the same ray from ``b``. (The set of such
corners is the wedge behind that apex, and the length ``|ap| + |pb|`` does not decrease
along either of its edges, so the apex is the minimum.) This finds in one construction what
the grid search of :func:`.tighten.tighten_many` approaches by trying 42 moves.

Geometry tests stay with shapely: which circles reach into each triangle is one vectorised
``shapely.dwithin`` call, and the tightened paths are checked against every circle once at
the end (:func:`.tighten.tighten_many`). The construction itself is trigonometry on the
chord's frame. A corner it cannot place (an end inside a blocking circle, a tangent past the
old leg, which means the circle is not between the old path and the chord) is reported, and
the caller falls back to the grid search for it.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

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


def near_rows(centres: list[list[float]], radii: list[list[float]], a: list, v: list, b: list
              ) -> list[list[int]]:
    """:func:`.tighten.near_circles` as lists: the circles that may reach into each corner's
    triangle (the prefilter of :func:`tangent_step`, conservative).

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


def tangent_step(centres: list[list[float]], points: np.ndarray, radii: list[list[float]],
                 near: list[list[int]], a: list, v: list, b: list
                 ) -> tuple[list[float], list[tuple[float, float]], list[bool]]:
    """The shortest single corner of each ``a``-``v``-``b`` around the circles in its triangle.

    Parameters
    ----------
    centres : list of [x, y]
        Line-of-sight circle centres, metres.
    points : ndarray of shapely Point
        The same centres as shapely points.
    radii : list of list of float
        Per corner, its path's radius of every circle, metres.
    near : list of list of int
        Per corner, the circles that may reach into its triangle (a conservative prefilter
        such as :func:`near_rows`).
    a, v, b : list of (x, y)
        Previous point, corner and next point of each corner, metres.

    Returns
    -------
    length : list of float
        New length of the corner's two legs, metres (the chord's when no circle reaches into
        the triangle: the corner can go).
    point : list of (float, float)
        The new corner (on the chord, at ``v``'s foot point, when it can go).
    placed : list of bool
        False where the construction does not apply; the caller must search that corner
        another way (its ``length`` is ``inf``).
    """
    m = len(a)
    ci = [r for r in range(m) for _ in near[r]]
    cj = [c for r in range(m) for c in near[r]]
    inside: list[list[int]] = [[] for _ in range(m)]
    across: list[list[int]] = [[] for _ in range(m)]
    if ci:
        # One call for both questions: which circles reach into each triangle, and which of
        # them block its chord. The geometries are made once per corner and per circle.
        k = len(ci)
        tri = np.array([[a[r], v[r], b[r], a[r]] for r in range(m)], dtype=float)
        corner_geoms = np.concatenate([shapely.polygons(tri), shapely.linestrings(tri[:, ::2])])
        rows = np.array(ci + [m + r for r in ci])
        cols = np.array(cj + cj)
        rad = [radii[r][c] for r, c in zip(ci, cj)]
        hit = shapely.dwithin(corner_geoms[rows], points[cols], rad + rad).tolist()
        for q, (r, c) in enumerate(zip(ci, cj)):
            if hit[q]:
                inside[r].append(c)
            if hit[k + q]:
                across[r].append(c)
    length: list[float] = []
    point: list[tuple[float, float]] = []
    placed: list[bool] = []
    # Corners with circles inside the triangle but clear of the chord may also pass them on
    # the outside: those apexes are candidates too, kept only if shapely finds their legs clear.
    trial: list[tuple[int, float, tuple[float, float]]] = []
    for r in range(m):
        got = _apex(centres, radii[r], inside[r], a[r], v[r], b[r])
        if got is None:
            length.append(math.inf)
            point.append((v[r][0], v[r][1]))
            placed.append(False)
            continue
        length.append(got[0])
        point.append(got[1])
        placed.append(True)
        free = [c for c in inside[r] if c not in across[r]]
        if not across[r] or not free or len(free) > MAX_FREE:
            continue
        for mask in range(1 << len(free)):
            if mask == (1 << len(free)) - 1:
                continue  # all of them kept inside: the apex already found
            kept = across[r] + [c for q, c in enumerate(free) if mask >> q & 1]
            alt = _apex(centres, radii[r], kept, a[r], v[r], b[r])
            if alt is not None and alt[0] < got[0]:
                trial.append((r, alt[0], alt[1]))
    if trial:
        legs = np.array([[[a[r], pt], [pt, b[r]]] for r, _, pt in trial], dtype=float).reshape(-1, 2, 2)
        lines = shapely.linestrings(legs)
        pairs = [(q, c) for q, (r, _, _) in enumerate(trial) for c in inside[r]]
        rows = np.array([2 * q + e for q, _ in pairs for e in (0, 1)])
        cols = np.array([c for _, c in pairs for _ in (0, 1)])
        rad = [radii[trial[q][0]][c] for q, c in pairs for _ in (0, 1)]
        hit = shapely.dwithin(lines[rows], points[cols], rad).tolist()
        bad = {pairs[h // 2][0] for h, x in enumerate(hit) if x}
        for q, (r, new_len, new_pt) in enumerate(trial):
            if q not in bad and new_len < length[r]:
                length[r], point[r] = new_len, new_pt
    return length, point, placed


def _apex(centres: list[list[float]], radii: list[float], blocking: list[int], a, v, b
          ) -> tuple[float, tuple[float, float]] | None:
    """Length and point of the tangents' apex for one corner, or None where it does not apply."""
    ax, ay, bx, by = a[0], a[1], b[0], b[1]
    ux, uy = bx - ax, by - ay
    chord = math.hypot(ux, uy)
    if chord <= 0.0:
        return None
    ux, uy = ux / chord, uy / chord
    # The normal towards v's side of the chord.
    side = ux * (v[1] - ay) - uy * (v[0] - ax)
    if side == 0.0:
        return None
    nx, ny = (-uy, ux) if side > 0 else (uy, -ux)
    if not blocking:
        # No circle reaches into the triangle: the corner goes (its point is v's foot on the chord).
        t = min(max((v[0] - ax) * ux + (v[1] - ay) * uy, 0.0), chord)
        return chord, (ax + t * ux, ay + t * uy)
    # Angles are measured from the chord, positive towards v: from a along a->b, from b along b->a.
    va = math.atan2((v[0] - ax) * nx + (v[1] - ay) * ny, (v[0] - ax) * ux + (v[1] - ay) * uy)
    vb = math.atan2((v[0] - bx) * nx + (v[1] - by) * ny, -((v[0] - bx) * ux + (v[1] - by) * uy))
    ta = tb = -math.inf
    for c in blocking:
        cx, cy = centres[c]
        rr = radii[c] * (1.0 + GROW) + GROW_M
        xa, ya = (cx - ax) * ux + (cy - ay) * uy, (cx - ax) * nx + (cy - ay) * ny
        xb, yb = -((cx - bx) * ux + (cy - by) * uy), (cx - bx) * nx + (cy - by) * ny
        da, db = math.hypot(xa, ya), math.hypot(xb, yb)
        if da <= rr or db <= rr:
            return None
        ta = max(ta, math.atan2(ya, xa) + math.asin(rr / da))
        tb = max(tb, math.atan2(yb, xb) + math.asin(rr / db))
    # The apex must lie inside the old triangle a-v-b: between the chord and each old leg.
    # (A circle the old leg already touches gives a tangent equal to the leg's angle up to
    # rounding, hence the slack.)
    if not (0.0 < ta <= va + ANGLE_SLACK and 0.0 < tb <= vb + ANGLE_SLACK and ta + tb < math.pi):
        return None
    s = math.sin(ta + tb)
    leg_a = chord * math.sin(tb) / s
    leg_b = chord * math.sin(ta) / s
    px = leg_a * math.cos(ta)
    py = leg_a * math.sin(ta)
    return leg_a + leg_b, (ax + px * ux + py * nx, ay + px * uy + py * ny)
