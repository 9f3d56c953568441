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

import numpy as np

from cosim.planners.path import Arc, Line, Path, Segment

#: Turns below this angle (radians) are treated as straight.
STRAIGHT_RAD = 1e-7


def corners(p: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Turn angle (rad, 0..pi), side (+1 left, -1 right), tangent length (m) and radius used
    (m) at each interior vertex of the polyline ``p`` (shape (n, 2), no repeated points), for
    the wanted ``radii`` (shape (n - 2,), metres)."""
    legs = np.diff(p, axis=0)
    norm = np.linalg.norm(legs, axis=1)
    u = legs / norm[:, None]
    cross = u[:-1, 0] * u[1:, 1] - u[:-1, 1] * u[1:, 0]
    dot = np.einsum("ij,ij->i", u[:-1], u[1:])
    theta = np.arctan2(np.abs(cross), dot)
    half_tan = np.tan(np.minimum(theta, math.pi - 1e-9) / 2.0)
    side = np.where(cross >= 0, 1.0, -1.0)
    want = np.asarray(radii, dtype=float) * half_tan
    # Room on the leg before and after each corner: all of an end leg, a proportional share
    # of a leg between two corners when both tangent lengths do not fit on it.
    inner = norm[1:-1]
    tot = want[:-1] + want[1:]
    with np.errstate(invalid="ignore", divide="ignore"):
        share_next = np.where(tot > inner, inner * want[:-1] / tot, np.inf)
        share_prev = np.where(tot > inner, inner * want[1:] / tot, np.inf)
    before = np.concatenate([[norm[0]], share_prev])
    after = np.concatenate([share_next, [norm[-1]]])
    d = np.minimum(want, np.minimum(before, after))
    with np.errstate(invalid="ignore", divide="ignore"):
        r = np.where(half_tan > 0, d / half_tan, 0.0)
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
    p = np.asarray(points_m, dtype=float).reshape(-1, 2)
    if len(p) < 3:
        return Path.polyline(p), [], np.zeros(0)
    theta, side, d, r = corners(p, radii)
    u = np.diff(p, axis=0)
    u = u / np.linalg.norm(u, axis=1)[:, None]
    segs: list[Segment] = []
    arcs: list[Arc | None] = []
    cur = (float(p[0, 0]), float(p[0, 1]))
    for j in range(1, len(p) - 1):
        c = j - 1
        if theta[c] < STRAIGHT_RAD or r[c] < 1e-9:
            head = tail = (float(p[j, 0]), float(p[j, 1]))
            arc = None
        else:
            t1 = p[j] - d[c] * u[j - 1]
            t2 = p[j] + d[c] * u[j]
            centre = t1 + r[c] * side[c] * np.array([-u[j - 1, 1], u[j - 1, 0]])
            arc = Arc((float(centre[0]), float(centre[1])), float(r[c]),
                      math.atan2(t1[1] - centre[1], t1[0] - centre[0]), float(side[c] * theta[c]))
            head, tail = (float(t1[0]), float(t1[1])), (float(t2[0]), float(t2[1]))
        if math.dist(cur, head) > 1e-12:
            segs.append(Line(cur, head))
        if arc is not None:
            segs.append(arc)
        arcs.append(arc)
        cur = tail
    end = (float(p[-1, 0]), float(p[-1, 1]))
    if math.dist(cur, end) > 1e-12 or not segs:
        segs.append(Line(cur, end))
    return Path(tuple(segs)), arcs, r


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
    p = np.asarray(points_m, dtype=float).reshape(-1, 2)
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
