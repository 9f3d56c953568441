"""One tightening step built from tangents, for circles (see :mod:`.tighten`).

A corner ``v`` between ``a`` and ``b`` goes around the circles that reach into the triangle
``a``-``v``-``b`` (the old legs are clear, so these are the circles that block the chord or
lie inside). Of all single corners ``p`` that keep those circles between the path and the
chord, the shortest is the apex of the two tangents: the ray from ``a`` that just clears
every such circle on ``v``'s side, met by the same ray from ``b``. (The set of such
corners is the wedge behind that apex, and the length ``|ap| + |pb|`` does not decrease
along either of its edges, so the apex is the minimum.) This finds in one construction what
the grid search of :func:`.tighten.tighten_many` approaches by trying 42 moves.

Geometry tests stay with shapely: which circles reach into each triangle is one query of
the circles' tree, and the tightened paths are checked against every circle once at the end
(:func:`.tighten.tighten_many`). The construction itself is trigonometry on the
chord's frame. A corner it cannot place (an end inside a blocking circle, a tangent past the
old leg, which means the circle is not between the old path and the chord) is reported, and
the caller falls back to the grid search for it.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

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


def tangent_step(obst: Obstacles, radii: np.ndarray, a: list, v: list, b: list
                 ) -> tuple[list[float], list[tuple[float, float]], list[bool]]:
    """The shortest single corner of each ``a``-``v``-``b`` around the circles in its triangle.

    Parameters
    ----------
    obst : Obstacles
        Its line-of-sight set (circles only) is what the corners go around.
    radii : ndarray, shape (m, C)
        Per corner, its path's radius of every line-of-sight circle, metres.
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
    los = obst.los
    centres = los.centres_m.tolist()
    rows = radii.tolist()
    tri = np.array([[a[r], v[r], b[r], a[r]] for r in range(m)], dtype=float).reshape(m, 4, 2)
    # Which circles reach into each triangle, and which of them block its chord.
    inside: list[list[int]] = [[] for _ in range(m)]
    across: list[set[int]] = [set() for _ in range(m)]
    for r, c in zip(*los.circle_pairs(shapely.polygons(tri), radii), strict=True):
        inside[int(r)].append(int(c))
    for r, c in zip(*los.segment_circle_pairs(tri[:, 0], tri[:, 2], radii), strict=True):
        across[int(r)].add(int(c))
    length: list[float] = []
    point: list[tuple[float, float]] = []
    placed: list[bool] = []
    # Corners with circles inside the triangle but clear of the chord may also pass them on
    # the outside: those apexes are candidates too, kept only if shapely finds their legs clear.
    trial: list[tuple[int, float, tuple[float, float]]] = []
    for r in range(m):
        inside[r].sort()
        got = _apex(centres, rows[r], inside[r], a[r], v[r], b[r])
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
        for mask in range((1 << len(free)) - 1):  # all of them kept inside: the apex found
            kept = sorted(across[r]) + [c for q, c in enumerate(free) if mask >> q & 1]
            alt = _apex(centres, rows[r], kept, a[r], v[r], b[r])
            if alt is not None and alt[0] < got[0]:
                trial.append((r, alt[0], alt[1]))
    if trial:
        _keep_clear(los, radii, a, b, trial, length, point)
    return length, point, placed


def _keep_clear(los: ZoneSet, radii: np.ndarray, a: list, b: list, trial: list[tuple[int, float, tuple[float, float]]],
                length: list[float], point: list[tuple[float, float]]) -> None:
    """Take each trial corner (row, length, point) whose two legs shapely finds clear and
    which is shorter than the row's corner so far (``length`` and ``point`` updated)."""
    starts = np.array([x for r, _, pt in trial for x in (a[r], pt)], dtype=float)
    ends = np.array([x for r, _, pt in trial for x in (pt, b[r])], dtype=float)
    owner = np.repeat([r for r, _, _ in trial], 2)
    hit = np.asarray(los.blocked(starts, ends, radii[owner])).reshape(-1, 2)
    for q, (r, new_len, new_pt) in enumerate(trial):
        blocked = bool(hit[q, 0] or hit[q, 1])
        if not blocked and new_len < length[r]:
            length[r], point[r] = new_len, new_pt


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
