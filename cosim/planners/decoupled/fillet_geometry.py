"""Lines and fillet arcs through a polyline's corners (``fillet_path.m``'s construction).

At a corner turning by ``theta`` (0..pi) the circle of radius ``R`` touches both legs at the
tangent length ``d = R tan(theta/2)`` from the vertex; its centre lies ``R`` from the first
tangent point, to the inside of the turn. A leg shared by two corners whose tangent lengths
together exceed it is split between them in proportion to those lengths, and the radius of
those corners is reduced to ``d / tan(theta/2)``: the arcs then meet without a line between
them, and the path stays tangent-continuous. A polyline is first cleaned of repeated points
and of vertices where it does not turn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cosim.planners.decoupled.pieces import Pieces
from cosim.planners.path import Arc, Line, Path, Segment

#: Turns below this angle (radians) are treated as straight.
STRAIGHT_RAD = 1e-7


def corners(p: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Turn angle (rad, 0..pi), side (+1 left, -1 right), tangent length (m) and radius used
    (m) at each interior vertex of the polyline ``p`` (shape (n, 2), no repeated points), for
    the wanted ``radii`` (shape (n - 2,), metres)."""
    theta, side, d, r, _, _ = _corners_many(*_stacked([np.asarray(p, dtype=float)], [np.asarray(radii, dtype=float)]))
    return theta, side, d, r


def _stacked(polys: list[np.ndarray], radii: list[np.ndarray]
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Polylines of three points or more end to end: their points, each corner's vertex
    (index into the points), whether it is its polyline's first and last corner, and the
    wanted radii."""
    pts = np.concatenate(polys)
    counts = np.array([len(q) for q in polys])
    start = np.cumsum(counts) - counts
    n_corners = counts - 2
    first = np.cumsum(n_corners) - n_corners
    vertex = np.arange(int(n_corners.sum())) - np.repeat(first, n_corners) + np.repeat(start + 1, n_corners)
    is_first = np.zeros(len(vertex), dtype=bool)
    is_first[first] = True
    is_last = np.zeros(len(vertex), dtype=bool)
    is_last[first + n_corners - 1] = True
    return pts, vertex, np.stack([is_first, is_last]), np.concatenate(radii)


def _corners_many(pts: np.ndarray, vertex: np.ndarray, ends: np.ndarray, radii: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`corners` of every corner of :func:`_stacked` polylines at once (each corner's
    arithmetic is the same, element by element), and the unit legs before and after each."""
    back = pts[vertex] - pts[vertex - 1]
    ahead = pts[vertex + 1] - pts[vertex]
    norm_back = np.linalg.norm(back, axis=1)
    norm_ahead = np.linalg.norm(ahead, axis=1)
    u0 = back / norm_back[:, None]
    u1 = ahead / norm_ahead[:, None]
    cross = u0[:, 0] * u1[:, 1] - u0[:, 1] * u1[:, 0]
    dot = u0[:, 0] * u1[:, 0] + u0[:, 1] * u1[:, 1]
    theta = np.arctan2(np.abs(cross), dot)
    half_tan = np.tan(np.minimum(theta, math.pi - 1e-9) / 2.0)
    side = np.where(cross >= 0, 1.0, -1.0)
    want = radii * half_tan
    # Room on the leg before and after each corner: all of an end leg, a proportional share
    # of a leg between two corners when both tangent lengths do not fit on it.
    is_first, is_last = ends
    mid = np.flatnonzero(~is_last)
    inner = norm_ahead[mid]
    tot = want[mid] + want[mid + 1]
    share_next = np.full(len(vertex), np.inf)
    share_prev = np.full(len(vertex), np.inf)
    with np.errstate(invalid="ignore", divide="ignore"):
        share_next[mid] = np.where(tot > inner, inner * want[mid] / tot, np.inf)
        share_prev[mid + 1] = np.where(tot > inner, inner * want[mid + 1] / tot, np.inf)
        before = np.where(is_first, norm_back, share_prev)
        after = np.where(is_last, norm_ahead, share_next)
        d = np.minimum(want, np.minimum(before, after))
        r = np.where(half_tan > 0, d / half_tan, 0.0)
    return theta, side, d, r, u0, u1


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


def build_paths(polylines_m: list[np.ndarray], radii: list[np.ndarray]
                ) -> list[tuple[Path, list[Arc | None], np.ndarray]]:
    """:func:`build_path` of each polyline, the corners of all of them computed together."""
    fl = fillet_batch(polylines_m, radii)
    return [fl.built(k) for k in range(len(fl.polys))]


@dataclass(frozen=True)
class Fillets:
    """The lines and fillet arcs through a batch of polylines (:func:`fillet_batch`), as
    arrays; a polyline's :class:`Path` is made from them on demand (:meth:`path`).

    Each polyline of ``n`` corners has ``2 n + 1`` slots in order: a line before each
    corner, the corner's arc, the last line. A line is there if it is longer than 1e-12 m
    (the last one also when nothing else is), an arc where the corner is not flown sharp.

    Attributes
    ----------
    polys : tuple of ndarray
        The polylines, metres.
    corner_at, slot_at : ndarray of int
        Each polyline's first corner and first slot (one more entry: the totals).
    line_a_m, line_b_m : ndarray, shape (L, 2)
        Each slot line's ends (one per corner and polyline, present or not), metres.
    line_on : ndarray of bool
        Whether each line is there.
    arc_on : ndarray of bool
        Per corner: whether it has an arc.
    centre_m, radius_m, start_rad, sweep_rad : ndarray
        Per corner: its arc (meaningful where ``arc_on``).
    slot_length_m : ndarray
        Length of each slot's segment, 0 where there is none.
    """

    polys: tuple[np.ndarray, ...]
    corner_at: np.ndarray
    slot_at: np.ndarray
    line_a_m: np.ndarray
    line_b_m: np.ndarray
    line_on: np.ndarray
    arc_on: np.ndarray
    centre_m: np.ndarray
    radius_m: np.ndarray
    start_rad: np.ndarray
    sweep_rad: np.ndarray
    slot_length_m: np.ndarray

    def arc(self, c: int) -> Arc | None:
        """Corner ``c``'s arc (``None``: sharp)."""
        if not self.arc_on[c]:
            return None
        return Arc((float(self.centre_m[c, 0]), float(self.centre_m[c, 1])), float(self.radius_m[c]),
                   float(self.start_rad[c]), float(self.sweep_rad[c]))

    def path(self, k: int) -> Path:
        """Polyline ``k``'s path."""
        c0 = int(self.corner_at[k])
        segs: list[Segment] = []
        for j in range(int(self.corner_at[k + 1]) - c0 + 1):
            line = c0 + k + j
            if self.line_on[line]:
                a, b = self.line_a_m[line], self.line_b_m[line]
                segs.append(Line((float(a[0]), float(a[1])), (float(b[0]), float(b[1]))))
            arc = self.arc(c0 + j) if c0 + j < self.corner_at[k + 1] else None
            if arc is not None:
                segs.append(arc)
        return Path(tuple(segs))

    def pieces(self, owner_of: np.ndarray, n: int) -> Pieces:
        """The lines and arcs of each polyline ``k`` with ``owner_of[k] >= 0``, as geometry
        ``owner_of[k]`` of ``n``."""
        per = np.diff(self.corner_at)
        line_owner = np.repeat(owner_of, per + 1)
        corner_owner = np.repeat(owner_of, per)
        lk = self.line_on & (line_owner >= 0)
        ak = self.arc_on & (corner_owner >= 0)
        return Pieces(n, self.line_a_m[lk], self.line_b_m[lk], line_owner[lk], self.centre_m[ak],
                      self.radius_m[ak], self.start_rad[ak], self.sweep_rad[ak], corner_owner[ak])

    def built(self, k: int) -> tuple[Path, list[Arc | None], np.ndarray]:
        """Polyline ``k``'s path, the arc at each corner and the radii used."""
        c0, c1 = int(self.corner_at[k]), int(self.corner_at[k + 1])
        return self.path(k), [self.arc(c) for c in range(c0, c1)], self.radius_m[c0:c1].copy()


def fillet_batch(polylines_m: list[np.ndarray], radii: list[np.ndarray]) -> Fillets:
    """Lines and fillet arcs through ``polylines_m`` (each as for :func:`build_path`, at least
    one point) with the requested radius at each corner, all corners computed together."""
    polys = tuple(np.asarray(q, dtype=float).reshape(-1, 2) for q in polylines_m)
    if any(len(q) == 0 for q in polys):
        raise ValueError("a polyline to fillet has no point")
    n_corner = np.array([max(len(q) - 2, 0) for q in polys], dtype=int)
    corner_at = np.concatenate([[0], np.cumsum(n_corner)])
    m = int(corner_at[-1])
    turning = [k for k, q in enumerate(polys) if len(q) >= 3]
    v = np.zeros((m, 2))
    t1, t2, centre = v.copy(), v.copy(), v.copy()
    used, sweep, sharp = np.zeros(m), np.zeros(m), np.ones(m, dtype=bool)
    if turning:
        pts, vertex, ends, want = _stacked([polys[k] for k in turning], [np.asarray(radii[k], dtype=float)
                                                                         for k in turning])
        theta, side, d, used, u0, u1 = _corners_many(pts, vertex, ends, want)
        v = pts[vertex]
        t1 = v - d[:, None] * u0
        t2 = v + d[:, None] * u1
        centre = t1 + (used * side)[:, None] * np.stack([-u0[:, 1], u0[:, 0]], axis=1)
        sweep = side * theta
        sharp = (theta < STRAIGHT_RAD) | (used < 1e-9)
    head = np.where(sharp[:, None], v, t1)
    tail = np.where(sharp[:, None], v, t2)
    # Polyline k's lines: from its first point and each corner's end, to each corner's start
    # and its last point.
    first_line = corner_at[:-1] + np.arange(len(polys))
    last_line = first_line + n_corner
    n_line = m + len(polys)
    a = np.empty((n_line, 2))
    b = np.empty((n_line, 2))
    is_first = np.zeros(n_line, dtype=bool)
    is_first[first_line] = True
    is_last = np.zeros(n_line, dtype=bool)
    is_last[last_line] = True
    a[first_line] = np.array([q[0] for q in polys]).reshape(-1, 2)
    a[~is_first] = tail
    b[last_line] = np.array([q[-1] for q in polys]).reshape(-1, 2)
    b[~is_last] = head
    # Python's hypot, as Line.length_m takes it (math.dist of the ends is the same number).
    dx, dy = (b - a).T.tolist()
    length = np.array([math.hypot(x, y) for x, y in zip(dx, dy, strict=True)])
    line_on = length > 1e-12
    arc_on = ~sharp
    ox, oy = (t1 - centre).T.tolist()
    start = np.array([math.atan2(y, x) for x, y in zip(ox, oy, strict=True)])
    # A polyline with no other segment keeps its last line, however short.
    line_owner = np.repeat(np.arange(len(polys)), n_corner + 1)
    corner_owner = np.repeat(np.arange(len(polys)), n_corner)
    others = (np.bincount(line_owner[line_on & ~is_last], minlength=len(polys))
              + np.bincount(corner_owner[arc_on], minlength=len(polys)))
    line_on[last_line[others == 0]] = True
    # Line j of polyline k is its slot 2 j; the arc of its corner j slot 2 j + 1.
    slot_at = 2 * corner_at + np.arange(len(polys) + 1)
    line_slot = 2 * np.arange(n_line) - line_owner
    slot = np.zeros(int(slot_at[-1]))
    slot[line_slot] = np.where(line_on, length, 0.0)
    slot[line_slot[~is_last] + 1] = np.where(arc_on, np.abs(sweep) * used, 0.0)
    return Fillets(polys, corner_at, slot_at, a, b, line_on, arc_on, centre, used, start, sweep, slot)


def bisector_moves(p: np.ndarray, j: int, deltas_m: list[float]
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """Vertex ``j + 1``'s neighbours and the points ``deltas_m`` metres from it outward along
    its bisector (away from the turn), shape (len(deltas_m), 2); ``None`` for a straight
    corner."""
    a, v, c = p[j], p[j + 1], p[j + 2]
    out = (v - a) / np.linalg.norm(v - a) - (c - v) / np.linalg.norm(c - v)
    n = float(np.linalg.norm(out))
    if n < 1e-12:
        return None
    return a, c, v + np.asarray(deltas_m, dtype=float)[:, None] * (out / n)


def clean_polyline(points_m: np.ndarray) -> np.ndarray:
    """Drop repeated points (closer than 1 nm) and vertices where the path does not turn
    (collinear within 1e-9 and going on forward)."""
    return clean_polylines([points_m])[0]


def clean_polylines(polylines_m: list[np.ndarray]) -> list[np.ndarray]:
    """:func:`clean_polyline` of each polyline; those it keeps whole found in one numpy pass
    (:func:`_keep_all`)."""
    polys = [np.asarray(q, dtype=float).reshape(-1, 2) for q in polylines_m]
    if not polys:
        return []
    whole = _keep_all(polys).tolist()
    return [p.copy() if ok else _cleaned(p) for p, ok in zip(polys, whole, strict=True)]


def _cleaned(p: np.ndarray) -> np.ndarray:
    """The definition of :func:`clean_polyline`: each point against the last one kept, each
    vertex against the last vertex kept."""
    if len(p) == 0:
        return p
    keep = [0]
    for i in range(1, len(p)):
        if math.dist(p[i], p[keep[-1]]) > 1e-9:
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


def _keep_all(polys: list[np.ndarray]) -> np.ndarray:
    """Per polyline, whether :func:`_cleaned` keeps every point, decided in numpy where it is
    clear: every step longer than twice the repeat distance, and every vertex turning by
    more than twice the collinear tolerance. Then each point is kept against the point
    before it, which was kept, and each vertex against the kept vertex before it, which is
    the one before it: exactly the loop's tests, passed with room for rounding. ``False``
    (the loop decides) otherwise."""
    counts = np.array([len(q) for q in polys])
    pts = np.concatenate(polys)
    owner = np.repeat(np.arange(len(polys)), counts)
    # Leg i joins points i and i + 1 of one polyline; a vertex joins legs i and i + 1.
    leg = np.flatnonzero(owner[1:] == owner[:-1])
    u = pts[leg + 1] - pts[leg]
    norm = np.hypot(u[:, 0], u[:, 1])
    # Two legs of one polyline meet where their indices follow on (both ends of each in it).
    turn = np.flatnonzero(leg[1:] == leg[:-1] + 1)
    a, b = u[turn], u[turn + 1]
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    fails = np.concatenate([owner[leg[~(norm > 2e-9)]],
                            owner[leg[turn[~(np.abs(cross) > 2e-9 * norm[turn] * norm[turn + 1])]]]])
    ok = np.ones(len(polys), dtype=bool)
    ok[fails] = False
    return ok


def short_leg_notes(p: np.ndarray, radii: np.ndarray | list[float], used: np.ndarray,
                    radius_m: float) -> list[str]:
    """Notes for the corners flown below their radius because their legs are too short."""
    notes: list[str] = []
    for j, (r, want) in enumerate(zip(np.asarray(used).tolist(), radii, strict=True)):
        if r < want - 1e-6 and theta_ok(p, j):
            v = p[j + 1]
            notes.append(f"turn at ({v[0]:.1f}, {v[1]:.1f}) m flown at {r:.2f} m radius: the legs "
                         f"are too short for {radius_m:g} m")
    return notes


def theta_ok(p: np.ndarray, j: int) -> bool:
    """Whether interior vertex ``j`` (0-based among the interior ones) really turns."""
    a, b, c = p[j], p[j + 1], p[j + 2]
    u1, u2 = b - a, c - b
    return bool(abs(u1[0] * u2[1] - u1[1] * u2[0]) > 1e-9 * np.linalg.norm(u1) * np.linalg.norm(u2))
