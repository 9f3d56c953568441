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

from cosim.planners.path import Arc, Line, Path, Segment

#: Turns below this angle (radians) are treated as straight.
STRAIGHT_RAD = 1e-7


def _leg_vectors(p: list[list[float]]) -> list[tuple[float, float]]:
    """The legs of a polyline as vectors, metres."""
    return [(q[0] - o[0], q[1] - o[1]) for o, q in zip(p, p[1:])]


#: Corners of many polylines, flat (corner after corner, polyline after polyline): turn
#: (rad, 0..pi), side (+1 left, -1 right), tangent length (m) and radius used (m).
Corners = tuple[list[float], list[float], list[float], list[float]]


def corners_many(vecs: list[list[tuple[float, float]]], radii: list[list[float]]) -> Corners:
    """Turn angle, side, tangent length and radius at each interior vertex of each polyline.

    All polylines' corners are computed in flat lists, a few Python loops and one numpy
    call per transcendental function for all of them (per-polyline loops cost more than
    the arithmetic on these few corners).

    Parameters
    ----------
    vecs : list of list of (float, float)
        The legs of each polyline as vectors (:func:`_leg_vectors`), metres (each polyline of
        at least three points, no repeated ones).
    radii : list of list of float
        Wanted turn radius at each interior vertex of each polyline, metres.

    Returns
    -------
    Corners
        The corners of all polylines, one after the other.
    """
    flat = [v for vs in vecs for v in vs]
    legs = [math.sqrt(x * x + y * y) for x, y in flat]
    # A zero-length leg gives NaN directions, as numpy's division does.
    u = [(x / n, y / n) if n > 0 else (math.nan, math.nan) for (x, y), n in zip(flat, legs)]
    # The leg each corner ends (the next leg is the one it starts).
    ins: list[int] = []
    at = 0
    for vs in vecs:
        ins.extend(range(at, at + len(vs) - 1))
        at += len(vs)
    cross = [u[i][0] * u[i + 1][1] - u[i][1] * u[i + 1][0] for i in ins]
    dot = [u[i][0] * u[i + 1][0] + u[i][1] * u[i + 1][1] for i in ins]
    # abs, min and halving are exact in Python floats: only the arctan2 and tan are numpy's.
    theta = np.arctan2([abs(c) for c in cross], dot).tolist()
    # At most tan(pi / 2 - 5e-10) ~ 2e9: no overflow to guard against. min keeps a NaN
    # turn (its first argument) as np.minimum does.
    half_tan = np.tan([min(x, math.pi - 1e-9) / 2.0 for x in theta]).tolist()
    side = [1.0 if c >= 0 else -1.0 for c in cross]
    want = [r * h for r, h in zip((r for rad in radii for r in rad), half_tan)]
    # Share each leg between the tangent lengths of the corners at its two ends; the first
    # and last legs of a polyline serve one corner each.
    d = []
    last = len(ins) - 1
    for k, i in enumerate(ins):
        w = want[k]
        lin, lout = legs[i], legs[i + 1]
        if k == 0 or ins[k - 1] != i - 1:
            from_end = lin
        else:
            tot = want[k - 1] + w
            from_end = lin * w / tot if tot > lin else math.inf
        if k == last or ins[k + 1] != i + 1:
            from_start = lout
        else:
            tot = w + want[k + 1]
            from_start = lout * w / tot if tot > lout else math.inf
        d.append(min(w, min(from_end, from_start)))
    r = [x / h if h > 0 else 0.0 for x, h in zip(d, half_tan)]
    return theta, side, d, r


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
    for (k, _, _), res in zip(todo, build_lists([t[1] for t in todo], [t[2] for t in todo])):
        out[k] = res
    return out  # type: ignore[return-value]


def _over_zero(x: float) -> float:
    """``x / 0.0`` as numpy divides (Python raises instead)."""
    return math.nan if x == 0 or x != x else math.copysign(math.inf, x)


def build_lists(ps: list[list[list[float]]], radii: list[list[float]]
                ) -> list[tuple[Path, list[Arc | None], np.ndarray]]:
    """:func:`build_paths` of polylines of at least three points, given (with their radii)
    as lists."""
    if not ps:
        return []
    vecs = [_leg_vectors(p) for p in ps]
    cs = corners_many(vecs, radii)
    # A corner's unit legs divide by np.linalg.norm of the leg vector, i.e. sqrt(v.dot(v)),
    # which np.vecdot computes with the same dot; sqrt and the division are IEEE exact in
    # Python too.
    flat = [v for vs in vecs for v in vs]
    arr = np.array(flat, dtype=float)
    norms = [math.sqrt(x) for x in np.vecdot(arr, arr).tolist()]
    unit = [(x / n, y / n) if n else (_over_zero(x), _over_zero(y)) for (x, y), n in zip(flat, norms)]
    plans, gaps = [], []
    c0 = l0 = 0
    for p in ps:
        plans.append(_plan(p, cs, c0, unit, l0, gaps))
        c0 += len(p) - 2
        l0 += len(p) - 1
    # One hypot for every "is there a line before it" test of all paths.
    gap_ok = [h > 1e-12 for h in np.hypot([g[0] for g in gaps], [g[1] for g in gaps]).tolist()]
    # The radii used, one array for all paths (each path's a slice of it).
    used_all = np.array(cs[3], dtype=float)
    out = []
    at = c0 = 0
    for p, (plan, arcs) in zip(ps, plans):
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
        out.append((Path(tuple(segs)), arcs, used_all[c0:c0 + len(plan)]))
        c0 += len(plan)
    return out


def _plan(p: list[list[float]], cs: Corners, c0: int, unit: list[tuple[float, float]], l0: int,
          gaps: list[tuple[float, float]]
          ) -> tuple[list[tuple[tuple[float, float], Arc | None, tuple[float, float]]], list[Arc | None]]:
    """Each corner's (point the line before it ends at, arc or None, point the path goes on
    from), and the arcs, for the polyline ``p`` whose corners start at ``c0`` in ``cs`` and
    whose unit legs at ``l0`` in ``unit``; appends to ``gaps`` the vector from the previous
    point to each of those line ends, then to the path's end."""
    theta, side, d, r = cs
    plan: list[tuple[tuple[float, float], Arc | None, tuple[float, float]]] = []
    arcs: list[Arc | None] = []
    cur = (p[0][0], p[0][1])
    for j in range(1, len(p) - 1):
        c = c0 + j - 1
        if theta[c] < STRAIGHT_RAD or r[c] < 1e-9:
            nxt = (p[j][0], p[j][1])
            gaps.append((nxt[0] - cur[0], nxt[1] - cur[1]))
            plan.append((nxt, None, nxt))
            arcs.append(None)
            cur = nxt
            continue
        (uix, uiy), (uox, uoy) = unit[l0 + j - 1], unit[l0 + j]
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


def _div(x: float, n: float) -> float:
    """``x / n`` as numpy divides (``x / 0.0`` is not an error)."""
    return x / n if n else _over_zero(x)


def bisector_moves(p: np.ndarray, j: int, deltas_m: list[float]
                   ) -> tuple[list[float], list[float], list[tuple[float, float]]] | None:
    """Vertex ``j + 1``'s neighbours and the points ``deltas_m`` metres from it outward along
    its bisector (away from the turn), or ``None`` for a straight corner.

    The numpy construction (unit legs, their difference normalised, the moves) in Python
    floats: the norms are ``np.linalg.norm``'s, i.e. the square root of the BLAS dot, which
    ``np.vecdot`` computes the same; the rest is IEEE exact in Python too.
    """
    a, v, c = p[j:j + 3].tolist()
    legs = np.array(((v[0] - a[0], v[1] - a[1]), (c[0] - v[0], c[1] - v[1])))
    (x1, y1), (x2, y2) = legs.tolist()
    n1, n2 = [math.sqrt(x) for x in np.vecdot(legs, legs).tolist()]
    out = np.array((_div(x1, n1) - _div(x2, n2), _div(y1, n1) - _div(y2, n2)))
    n = math.sqrt(float(np.vecdot(out, out)))
    if n < 1e-12:
        return None
    ox, oy = out.tolist()
    ox, oy = _div(ox, n), _div(oy, n)
    return a, c, [(v[0] + d * ox, v[1] + d * oy) for d in deltas_m]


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
    return [p for p, _ in cleaned_lists(polylines_m)]


def cleaned_lists(polylines_m: list[np.ndarray]) -> list[tuple[np.ndarray, list[list[float]]]]:
    """:func:`clean_polylines`, each cleaned polyline with its points as a list too (for
    :func:`build_lists`)."""
    ps = [np.array(q, dtype=float, order="C").reshape(-1, 2) for q in polylines_m]
    lists = [q.tolist() for q in ps]
    seg = [_leg_vectors(q) for q in lists]
    h_all = np.hypot([v[0] for s in seg for v in s], [v[1] for s in seg for v in s]).tolist()
    out = []
    at = 0
    for p, q, sg in zip(ps, lists, seg):
        h = h_all[at:at + len(sg)]
        at += len(sg)
        # Where the turn test holds the loop keeps the vertex without its dot-product test.
        if (len(p) >= 2 and all(x > 1e-9 for x in h)
                and all(abs(u[0] * w[1] - u[1] * w[0]) > 1e-9 * hu * hw
                        for u, w, hu, hw in zip(sg, sg[1:], h, h[1:]))):
            out.append((p, q))
        else:
            c = _clean_polyline_loop(p)
            out.append((c, c.tolist()))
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


def short_leg_notes(p: np.ndarray, radii: np.ndarray | list[float], used: np.ndarray,
                    radius_m: float) -> list[str]:
    """Notes for the corners flown below their radius because their legs are too short."""
    notes: list[str] = []
    for j, (r, want) in enumerate(zip(used.tolist(), radii)):
        if r < want - 1e-6 and theta_ok(p, j):
            v = p[j + 1]
            notes.append(f"turn at ({v[0]:.1f}, {v[1]:.1f}) m flown at {r:.2f} m radius: the legs "
                         f"are too short for {radius_m:g} m")
    return notes


def theta_ok(p: np.ndarray, j: int) -> bool:
    """Whether interior vertex ``j`` (0-based among the interior ones) really turns."""
    a, b, c = p[j], p[j + 1], p[j + 2]
    u1, u2 = b - a, c - b
    return abs(u1[0] * u2[1] - u1[1] * u2[0]) > 1e-9 * np.linalg.norm(u1) * np.linalg.norm(u2)
