"""The UAV's initial course, which the thesis ignores.

Without ``turn_in`` the path starts straight along its first leg and :func:`course_note` says
how far that leg is from the initial course (the guidance has to turn onto it). With
``turn_in`` the path begins with a minimum-radius arc from the initial velocity direction onto
a line tangent to it towards the first corner; the planned length then includes that arc.
"""

from __future__ import annotations

import math

import numpy as np
import shapely

from cosim.planners.decoupled.obstacles import Obstacles
from cosim.planners.path import Arc, Line, Path

#: Smallest course change worth reporting, degrees.
NOTE_DEG = 5.0


def course_deg(direction: np.ndarray) -> float:
    """Course of a direction vector, degrees clockwise from north in [0, 360)."""
    return math.degrees(math.atan2(direction[0], direction[1])) % 360.0


def initial_direction(path: Path) -> np.ndarray | None:
    """Unit direction at the start of ``path`` (``None`` for a zero-length path)."""
    for seg in path.segments:
        if seg.length_m <= 1e-9:
            continue
        if isinstance(seg, Line):
            d = np.subtract(seg.end_m, seg.start_m)
            return d / np.linalg.norm(d)
        a = seg.start_angle_rad
        return seg.direction * np.array([-math.sin(a), math.cos(a)])
    return None


def final_direction(path: Path) -> np.ndarray | None:
    """Unit direction at the end of ``path`` (``None`` for a zero-length path)."""
    for seg in reversed(path.segments):
        if seg.length_m <= 1e-9:
            continue
        if isinstance(seg, Line):
            d = np.subtract(seg.end_m, seg.start_m)
            return d / np.linalg.norm(d)
        a = seg.start_angle_rad + seg.sweep_rad
        return seg.direction * np.array([-math.sin(a), math.cos(a)])
    return None


def junction_note(before: Path, after: Path, target_id: str) -> str | None:
    """A note on the sharp turn where two legs meet at a target (no fillet there: the
    target must be overflown)."""
    d0, d1 = final_direction(before), initial_direction(after)
    if d0 is None or d1 is None:
        return None
    turn = math.degrees(math.atan2(abs(d0[0] * d1[1] - d0[1] * d1[0]), float(d0 @ d1)))
    if turn <= NOTE_DEG:
        return None
    return f"turn of {turn:.0f} deg at {target_id}: the legs meet there without a fillet"


def course_note(path: Path, velocity_mps: tuple[float, float]) -> str | None:
    """A note when the first leg leaves at more than :data:`NOTE_DEG` from the initial course."""
    d = initial_direction(path)
    if d is None:
        return None
    c0 = course_deg(np.asarray(velocity_mps, dtype=float))
    c1 = course_deg(d)
    diff = (c1 - c0 + 180.0) % 360.0 - 180.0
    if abs(diff) <= NOTE_DEG:
        return None
    side = "right" if diff > 0 else "left"
    return (f"first leg needs a {abs(diff):.0f} deg turn to the {side} from the initial course "
            f"({c0:.0f} deg -> {c1:.0f} deg); the planned path ignores the initial heading")


def turn_in(points_m: np.ndarray, velocity_mps: tuple[float, float], radius_m: float,
            obst: Obstacles, both_ways: bool = True) -> tuple[Arc, np.ndarray] | None:
    """A minimum-radius arc from the initial course onto a tangent line to ``points_m[1]``.

    The turn goes towards the corner, or (unless ``both_ways`` is False) the other way round
    when the corner lies inside that turn circle or that turn does not fit. Returns the arc
    and the polyline that follows it (starting at the arc's end), or ``None`` when no turn
    tried works, because the corner is inside the circle or the turn or the new leg would
    cross a zone (the caller keeps the path without a turn-in and says so).
    """
    p = np.asarray(points_m, dtype=float)
    if len(p) < 2:
        return None
    h = np.asarray(velocity_mps, dtype=float)
    if not np.hypot(*h) > 0:
        return None
    h = h / np.linalg.norm(h)
    q = p[1]
    rel = q - p[0]
    cross = h[0] * rel[1] - h[1] * rel[0]
    if abs(cross) < 1e-9 * max(float(np.linalg.norm(rel)), 1e-9) and np.dot(h, rel) > 0:
        return None
    # Turn towards the corner; if it lies inside that turn circle (a target just passed, say)
    # no tangent exists, and the aircraft must go round the other way.
    first = 1.0 if cross > 0 else -1.0
    for s in ((first, -first) if both_ways else (first,)):
        c = p[0] + radius_m * s * np.array([-h[1], h[0]])
        dist = np.linalg.norm(q - c)
        if dist <= radius_m * (1 + 1e-9):
            continue
        phi = math.atan2(q[1] - c[1], q[0] - c[0])
        beta = phi - s * math.acos(radius_m / dist)
        beta0 = math.atan2(p[0][1] - c[1], p[0][0] - c[0])
        sweep = (beta - beta0) % (2 * math.pi) if s > 0 else -((beta0 - beta) % (2 * math.pi))
        arc = Arc((float(c[0]), float(c[1])), float(radius_m), beta0, float(sweep))
        t = np.array(arc.end_m)
        if obst.true.touched(shapely.linestrings(arc.sample(0.25))).any():
            continue
        if obst.inflated.blocked(t[None, :], q[None, :]).any():
            continue
        return arc, np.vstack([t, p[1:]])
    return None
