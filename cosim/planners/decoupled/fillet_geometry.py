"""Lines and fillet arcs through a polyline's corners (``fillet_path.m``'s construction).

At a corner turning by ``theta`` the circle of radius ``R`` touches both legs ``R tan(theta/2)``
from the vertex; legs too short for the tangent lengths of the corners at both their ends are
shared in proportion (the radius there is reduced). A fillet's path has a few corners, so the
construction is plain Python float arithmetic; the transcendental functions and the vector
norms, whose last bit differs between numpy and :mod:`math`, are numpy's, one call each for
all corners: the values are those of the numpy construction this replaces. A polyline is
first cleaned of repeated points and of vertices where it does not turn.
"""

from __future__ import annotations

import math

import numpy as np

from cosim.planners.decoupled.path_samples import Samples
from cosim.planners.path import Arc, Line, Path, Segment

#: Turns below this angle (radians) are treated as straight.
STRAIGHT_RAD = 1e-7


def _corner_terms(p: list[list[float]]) -> tuple[list[tuple[float, float]], list[float], list[float], list[float]]:
    """Legs (vectors and lengths) of a polyline and the cross and dot products of its unit legs."""
    seg = [(q[0] - o[0], q[1] - o[1]) for o, q in zip(p, p[1:])]
    legs = [math.sqrt(x * x + y * y) for x, y in seg]
    # A zero-length leg gives NaN directions, as numpy's division does.
    u = [(x / n, y / n) if n > 0 else (math.nan, math.nan) for (x, y), n in zip(seg, legs)]
    cross = [a[0] * b[1] - a[1] * b[0] for a, b in zip(u, u[1:])]
    dot = [a[0] * b[0] + a[1] * b[1] for a, b in zip(u, u[1:])]
    return seg, legs, cross, dot


def corners_many(ps: list[list[list[float]]], radii: list[list[float]]
                 ) -> list[tuple[list[float], list[float], list[float], list[float], list[float]]]:
    """Turn angle, side, tangent length and radius at each interior vertex of each polyline.

    Parameters
    ----------
    ps : list of list of [x, y]
        The polylines, metres (each of at least three points, no repeated ones).
    radii : list of list of float
        Wanted turn radius at each interior vertex of each polyline, metres.

    Returns
    -------
    list of (theta, side, d, r, legs)
        Per polyline and corner: turn (rad, 0..pi), +1 left / -1 right, tangent length
        (m), radius used (m); and the length of each leg (m), as
        ``np.linalg.norm(np.diff(p), axis=1)``.
    """
    terms = [_corner_terms(p) for p in ps]
    theta_all = np.arctan2(np.abs([c for t in terms for c in t[2]]), [d for t in terms for d in t[3]])
    # At most tan(pi / 2 - 5e-10) ~ 2e9: no overflow to guard against.
    half_all = np.tan(np.minimum(theta_all, math.pi - 1e-9) / 2.0).tolist()
    theta_all = theta_all.tolist()
    out = []
    at = 0
    inf = math.inf
    for (_, legs, cross, _), rad in zip(terms, radii):
        n = len(cross)
        theta, half_tan = theta_all[at:at + n], half_all[at:at + n]
        at += n
        side = [1.0 if c >= 0 else -1.0 for c in cross]
        want = [r * h for r, h in zip(rad, half_tan)]
        # Share each leg between the tangent lengths of the corners at its two ends: corner
        # c ends leg c and starts leg c + 1; the first and last legs serve one corner each.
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
        out.append((theta, side, d, r, legs))
    return out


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
    return build_paths([points_m], [radii])[0]


def build_paths(points_m: list[np.ndarray], radii: list[np.ndarray]
                ) -> list[tuple[Path, list[Arc | None], np.ndarray]]:
    """:func:`build_path` of every polyline, the numpy calls of all of them together."""
    out: list[tuple[Path, list[Arc | None], np.ndarray] | None] = [None] * len(points_m)
    todo = []
    for k, (pts, rad) in enumerate(zip(points_m, radii)):
        pa = np.asarray(pts, dtype=float)
        if len(pa) < 3:
            out[k] = (Path.polyline(pa), [], np.zeros(0))
        else:
            todo.append((k, pa.tolist(), np.asarray(rad, dtype=float).tolist()))
    if not todo:
        return out  # type: ignore[return-value]
    cs = corners_many([t[1] for t in todo], [t[2] for t in todo])
    # A corner's unit legs divide by np.linalg.norm of the leg vector, i.e. sqrt(v.dot(v)),
    # which np.vecdot computes with the same dot.
    seg = np.array([(q[0] - o[0], q[1] - o[1]) for _, p, _ in todo for o, q in zip(p, p[1:])], dtype=float)
    unit_all = (seg / np.sqrt(np.vecdot(seg, seg))[:, None]).tolist()
    plans, gaps = [], []
    at = 0
    for (k, p, _), (theta, side, d, r, _) in zip(todo, cs):
        unit = unit_all[at:at + len(p) - 1]
        at += len(p) - 1
        plans.append(_plan(p, theta, side, d, r, unit, gaps))
    # One hypot for every "is there a line before it" test of all paths.
    g = np.array(gaps, dtype=float)
    gap_ok = (np.hypot(g[:, 0], g[:, 1]) > 1e-12).tolist()
    at = 0
    for (k, p, _), (plan, arcs), (_, _, _, r, _) in zip(todo, plans, cs):
        ok = gap_ok[at:at + len(plan) + 1]
        at += len(plan) + 1
        segs: list[Segment] = []
        cur = (p[0][0], p[0][1])
        for (head, arc, tail), line_first in zip(plan, ok):
            if line_first:
                segs.append(Line(cur, head))
            if arc is not None:
                segs.append(arc)
            cur = tail
        if ok[-1] or not segs:
            segs.append(Line(cur, (p[-1][0], p[-1][1])))
        out[k] = (Path(tuple(segs)), arcs, np.array(r, dtype=float))
    return out  # type: ignore[return-value]


def _plan(p: list[list[float]], theta: list[float], side: list[float], d: list[float], r: list[float],
          unit: list[list[float]], gaps: list[tuple[float, float]]
          ) -> tuple[list[tuple[tuple[float, float], Arc | None, tuple[float, float]]], list[Arc | None]]:
    """Each corner's (point the line before it ends at, arc or None, point the path goes on
    from), and the arcs; appends to ``gaps`` the vector from the previous point to each of
    those line ends, then to the path's end."""
    plan: list[tuple[tuple[float, float], Arc | None, tuple[float, float]]] = []
    arcs: list[Arc | None] = []
    cur = (p[0][0], p[0][1])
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
    gaps.append((p[-1][0] - cur[0], p[-1][1] - cur[1]))
    return plan, arcs


def arc_samples(arcs: list[Arc], steps_m: list[float]) -> tuple[np.ndarray, list[int]]:
    """Every arc sampled as ``arc.sample(step)``, all in one array, to the last bit
    (:class:`.path_samples.Samples`).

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
        Points per arc (``n + 1`` for ``n`` chords).
    """
    s = Samples()
    s.add_arcs(arcs, steps_m)
    return s.points(), s.counts


def clean_polyline(points_m: np.ndarray) -> np.ndarray:
    """Drop repeated points and vertices where the path does not turn.

    Usually nothing is dropped: that is checked on all legs and corners at once (the same
    elementwise ``hypot`` and cross products as the loops of :func:`_clean_polyline_loop`,
    which compare each point with the last one kept, i.e. its predecessor while nothing
    is dropped); otherwise the loops decide.
    """
    return clean_polylines([points_m])[0]


def clean_polylines(polylines_m: list[np.ndarray]) -> list[np.ndarray]:
    """:func:`clean_polyline` of every polyline, one ``hypot`` call for all their legs."""
    ps = [np.asarray(q, dtype=float).reshape(-1, 2) for q in polylines_m]
    lists = [q.tolist() for q in ps]
    seg = [[(b[0] - a[0], b[1] - a[1]) for a, b in zip(q, q[1:])] for q in lists]
    flat = np.array([v for s in seg for v in s], dtype=float).reshape(-1, 2)
    h_all = np.hypot(flat[:, 0], flat[:, 1]).tolist()
    out, at = [], 0
    for p, sg in zip(ps, seg):
        h = h_all[at:at + len(sg)]
        at += len(sg)
        if len(p) < 2 or not all(x > 1e-9 for x in h):
            out.append(_clean_polyline_loop(p))
        elif len(p) < 3:
            out.append(p.copy())
        # Where the turn test holds the loop keeps the vertex without its dot-product test.
        elif all(abs(u[0] * w[1] - u[1] * w[0]) > 1e-9 * hu * hw
                 for u, w, hu, hw in zip(sg, sg[1:], h, h[1:])):
            out.append(p.copy())
        else:
            out.append(_clean_polyline_loop(p))
    return out


def _clean_polyline_loop(points_m: np.ndarray) -> np.ndarray:
    """:func:`clean_polyline` point by point (the reference)."""
    p = np.asarray(points_m, dtype=float).reshape(-1, 2)
    if len(p) == 0:
        return p
    keep = [0]
    for i in range(1, len(p)):
        if np.hypot(*(p[i] - p[keep[-1]])) > 1e-9:
            keep.append(i)
    p = p[keep]
    if len(p) < 3:
        return p
    out = [p[0]]
    for i in range(1, len(p) - 1):
        u1 = p[i] - out[-1]
        u2 = p[i + 1] - p[i]
        cross = u1[0] * u2[1] - u1[1] * u2[0]
        if abs(cross) > 1e-9 * np.hypot(*u1) * np.hypot(*u2) or np.dot(u1, u2) < 0:
            out.append(p[i])
    out.append(p[-1])
    return np.array(out)


def short_leg_notes(p: np.ndarray, radii: np.ndarray, used: np.ndarray, radius_m: float) -> list[str]:
    """Notes for the corners flown below their radius because their legs are too short."""
    notes: list[str] = []
    for j, r in enumerate(used):
        if r < radii[j] - 1e-6 and theta_ok(p, j):
            v = p[j + 1]
            notes.append(f"turn at ({v[0]:.1f}, {v[1]:.1f}) m flown at {r:.2f} m radius: the legs "
                         f"are too short for {radius_m:g} m")
    return notes


def theta_ok(p: np.ndarray, j: int) -> bool:
    """Whether interior vertex ``j`` (0-based among the interior ones) really turns."""
    a, b, c = p[j], p[j + 1], p[j + 2]
    u1, u2 = b - a, c - b
    return abs(u1[0] * u2[1] - u1[1] * u2[0]) > 1e-9 * np.linalg.norm(u1) * np.linalg.norm(u2)
