"""The UAV's initial course, which the thesis ignores.

With ``turn_in: false`` (the thesis) the path starts straight along its first leg and
:func:`course_note` says how far that leg is from the initial course (the guidance has to
turn onto it); by default the path starts from the course (:mod:`.start`).
"""

from __future__ import annotations

import math

import numpy as np

from cosim.planners.path import Line, Path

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
