"""Lines and fillet arcs through a polyline's corners (``fillet_path.m``'s construction).

At a corner turning by ``theta`` the circle of radius ``R`` touches both legs ``R tan(theta/2)``
from the vertex; legs too short for the tangent lengths of the corners at both their ends are
shared in proportion (the radius there is reduced). A fillet's path has a few corners, so the
construction is plain Python float arithmetic; the transcendental functions and the vector
norms, whose last bit differs between numpy and :mod:`math`, are numpy's, one call each for
all corners: the values are those of the numpy construction this replaces.
"""

from __future__ import annotations

import math

import numpy as np

from cosim.planners.path import Arc, Line, Path, Segment

#: Turns below this angle (radians) are treated as straight.
STRAIGHT_RAD = 1e-7


def corners(p: list[list[float]], radii: list[float]
            ) -> tuple[list[float], list[float], list[float], list[float], list[float]]:
    """Turn angle, side, tangent length and radius at each interior vertex of ``p``.

    Parameters
    ----------
    p : list of [x, y]
        The polyline, metres (at least three points, no repeated ones).
    radii : list of float
        Wanted turn radius at each interior vertex, metres.

    Returns
    -------
    theta, side, d, r, legs
        Per corner: turn (rad, 0..pi), +1 left / -1 right, tangent length (m), radius used
        (m); and the length of each leg (m), as ``np.linalg.norm(np.diff(p), axis=1)``.
    """
    seg = [(q[0] - o[0], q[1] - o[1]) for o, q in zip(p, p[1:])]
    legs = [math.sqrt(x * x + y * y) for x, y in seg]
    # A zero-length leg gives NaN directions, as numpy's division does.
    u = [(x / n, y / n) if n > 0 else (math.nan, math.nan) for (x, y), n in zip(seg, legs)]
    cross = [a[0] * b[1] - a[1] * b[0] for a, b in zip(u, u[1:])]
    dot = [a[0] * b[0] + a[1] * b[1] for a, b in zip(u, u[1:])]
    theta = np.arctan2(np.abs(cross), dot)
    side = [1.0 if c >= 0 else -1.0 for c in cross]
    # At most tan(pi / 2 - 5e-10) ~ 2e9: no overflow to guard against.
    half_tan = np.tan(np.minimum(theta, math.pi - 1e-9) / 2.0).tolist()
    want = [r * h for r, h in zip(radii, half_tan)]
    # Share each leg between the tangent lengths of the corners at its two ends: corner c
    # ends leg c and starts leg c + 1; the first and last legs serve one corner each.
    n = len(want)
    inf = math.inf
    from_end = [inf] * n      # limit from the leg the corner ends (leg c)
    from_start = [inf] * n    # limit from the leg the corner starts (leg c + 1)
    from_end[0] = legs[0]
    from_start[n - 1] = legs[n]
    for c in range(1, n):
        tot = want[c - 1] + want[c]
        if tot > legs[c]:
            from_end[c] = legs[c] * want[c] / tot
            from_start[c - 1] = legs[c] * want[c - 1] / tot
    d = [min(w, min(e, s)) for w, e, s in zip(want, from_end, from_start)]
    r = [x / h if h > 0 else 0.0 for x, h in zip(d, half_tan)]
    return theta.tolist(), side, d, r, legs


def build_path(points_m: np.ndarray, radii: np.ndarray) -> tuple[Path, list[Arc | None], np.ndarray]:
    """Lines and fillet arcs through ``points_m`` with the requested radius at each corner.

    Parameters
    ----------
    points_m : ndarray, shape (n, 2)
        The polyline, metres (no repeated points).
    radii : ndarray, shape (n - 2,)
        Wanted turn radius at each interior vertex, metres (0: a sharp corner).

    Returns
    -------
    path : Path
    arcs : list of Arc or None
        The arc at each interior vertex (``None`` where it stays a corner).
    used : ndarray, shape (n - 2,)
        The radii actually used (smaller where the legs are too short), metres.
    """
    pa = np.asarray(points_m, dtype=float)
    if len(pa) < 3:
        return Path.polyline(pa), [], np.zeros(0)
    p = pa.tolist()
    theta, side, d, r, _ = corners(p, np.asarray(radii, dtype=float).tolist())
    # A corner's unit legs divide by np.linalg.norm of the leg vector, i.e. sqrt(v.dot(v)),
    # which np.vecdot computes with the same dot.
    seg = pa[1:] - pa[:-1]
    unit = (seg / np.sqrt(np.vecdot(seg, seg))[:, None]).tolist()
    # First the points and arcs, then one hypot for every "is there a line before it" test.
    plan: list[tuple[tuple[float, float], Arc | None, tuple[float, float]]] = []
    arcs: list[Arc | None] = []
    cur = (p[0][0], p[0][1])
    gaps: list[tuple[float, float]] = []
    for j in range(1, len(p) - 1):
        c = j - 1
        if theta[c] < STRAIGHT_RAD or r[c] < 1e-9:
            nxt = (p[j][0], p[j][1])
            gaps.append((nxt[0] - cur[0], nxt[1] - cur[1]))
            plan.append((nxt, None, nxt))
            arcs.append(None)
            cur = nxt
            continue
        (uix, uiy), (uox, uoy) = unit[j - 1], unit[j]
        t1 = (p[j][0] - d[c] * uix, p[j][1] - d[c] * uiy)
        t2 = (p[j][0] + d[c] * uox, p[j][1] + d[c] * uoy)
        nx, ny = side[c] * -uiy, side[c] * uix
        cx, cy = t1[0] + r[c] * nx, t1[1] + r[c] * ny
        arc = Arc((cx, cy), r[c], math.atan2(t1[1] - cy, t1[0] - cx), side[c] * theta[c])
        gaps.append((t1[0] - cur[0], t1[1] - cur[1]))
        plan.append((t1, arc, t2))
        arcs.append(arc)
        cur = t2
    end = (p[-1][0], p[-1][1])
    gaps.append((end[0] - cur[0], end[1] - cur[1]))
    g = np.array(gaps, dtype=float)
    gap_ok = (np.hypot(g[:, 0], g[:, 1]) > 1e-12).tolist()
    segs: list[Segment] = []
    cur = (p[0][0], p[0][1])
    for (head, arc, tail), ok in zip(plan, gap_ok):
        if ok:
            segs.append(Line(cur, head))
        if arc is not None:
            segs.append(arc)
        cur = tail
    if gap_ok[-1] or not segs:
        segs.append(Line(cur, end))
    return Path(tuple(segs)), arcs, np.array(r, dtype=float)


def arc_samples(arcs: list[Arc], steps_m: list[float]) -> tuple[np.ndarray, list[int]]:
    """Every arc sampled as ``arc.sample(step)``, all in one array, to the last bit.

    ``Arc.sample`` puts ``n = max(1, ceil(length / step))`` chords on the arc at the angles of
    ``start + np.linspace(0, sweep, n + 1)``. linspace's arithmetic is repeated on the
    concatenated angle indices (``k * (sweep / n)``, or ``k / n * sweep`` when that step
    underflows to zero; ``+ 0.0``; the last angle set to the sweep), then cos and sin act
    elementwise, as in ``sample``.

    Parameters
    ----------
    arcs : list of Arc
    steps_m : list of float
        Largest step along each arc, metres.

    Returns
    -------
    points : ndarray, shape (N, 2)
        The arcs' points one after the other.
    counts : list of int
        Points per arc (``n + 1``).
    """
    n = [max(1, math.ceil(a.length_m / s)) for a, s in zip(arcs, steps_m)]
    counts = [k + 1 for k in n]
    k = np.concatenate([np.arange(c, dtype=float) for c in counts]) if arcs else np.zeros(0)
    st = [a.sweep_rad / m for a, m in zip(arcs, n)]
    y = k * np.repeat(st, counts)
    zero = [i for i, s in enumerate(st) if s == 0]
    at = np.cumsum([0] + counts)
    for i in zero:
        y[at[i]:at[i + 1]] = k[at[i]:at[i + 1]] / n[i] * arcs[i].sweep_rad
    y += 0.0
    y[at[1:] - 1] = [a.sweep_rad for a in arcs]
    ang = np.repeat([a.start_angle_rad for a in arcs], counts) + y
    r = np.repeat([a.radius_m for a in arcs], counts)
    out = np.empty((len(ang), 2))
    out[:, 0] = np.repeat([a.center_m[0] for a in arcs], counts) + r * np.cos(ang)
    out[:, 1] = np.repeat([a.center_m[1] for a in arcs], counts) + r * np.sin(ang)
    return out, counts
