"""Capture and tracking: the two phases of following a path, measured from a flown track.

Released off its path (a position and course the planner did not choose), an aircraft first
*captures* the path, then *tracks* it. The capture's error is mostly the release's, the
tracking error the follower's and the aircraft's; one figure over the whole flight mixes the
two. Here:

- ``capture_s``: time from release until the course error is under :data:`CAPTURE_COURSE_DEG`
  and the cross-track under :data:`CAPTURE_XTRACK_M`, both held for :data:`CAPTURE_HOLD_S`
  (the start of the first such stretch); ``None`` if never;
- ``xtrack_capture_max_m``: the largest cross-track before it (the whole flight if never);
- ``xtrack_track_max_m``, ``xtrack_track_rms_m``: after it (``None`` if never captured).

The cross-track is the distance to the path followed at that time; the course error is the
measured ground course against the path's tangent at the nearest point of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
import shapely

from cosim.planners.path import Path

#: Capture thresholds (issue #15): course error, deg; cross-track, m; held for, s.
CAPTURE_COURSE_DEG = 10.0
CAPTURE_XTRACK_M = 1.0
CAPTURE_HOLD_S = 0.5
#: Half the chord over which the path's tangent is taken, m.
_TANGENT_HALF_M = 0.05


@dataclass(frozen=True)
class Phases:
    """The capture and tracking figures of one flight (m, s)."""

    capture_s: float | None
    xtrack_capture_max_m: float
    xtrack_track_max_m: float | None
    xtrack_track_rms_m: float | None


def path_errors(xy: np.ndarray, course_rad: np.ndarray, path: Path
                ) -> tuple[np.ndarray, np.ndarray]:
    """Distance of each point to ``path`` (m) and its course error against the path's tangent
    at the nearest point (rad, absolute, in [0, pi])."""
    line = path.linestring()
    pts = shapely.points(xy)
    d = shapely.distance(line, pts)
    s = shapely.line_locate_point(line, pts)
    a = shapely.get_coordinates(shapely.line_interpolate_point(line, s - _TANGENT_HALF_M))
    b = shapely.get_coordinates(shapely.line_interpolate_point(line, s + _TANGENT_HALF_M))
    tangent = np.arctan2(b[:, 0] - a[:, 0], b[:, 1] - a[:, 1])
    err = np.abs((course_rad - tangent + math.pi) % (2 * math.pi) - math.pi)
    return d, err


def errors_along(t_s: np.ndarray, xy: np.ndarray, course_rad: np.ndarray,
                 paths: Sequence[tuple[float, Path]], until_s: float | None = None
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Cross-track and course error of every sample to the path followed at its time (NaN
    where no path was followed, or after ``until_s``)."""
    xt = np.full(len(t_s), np.nan)
    ce = np.full(len(t_s), np.nan)
    starts = [p[0] for p in paths] + [math.inf]
    for (t0, path), t1 in zip(paths, starts[1:], strict=True):
        sel = (t_s >= t0) & (t_s < t1)
        if until_s is not None:
            sel &= t_s <= until_s
        if np.any(sel):
            xt[sel], ce[sel] = path_errors(xy[sel], course_rad[sel], path)
    return xt, ce


def capture_time_s(t_s: np.ndarray, xtrack_m: np.ndarray, course_err_rad: np.ndarray,
                   ) -> float | None:
    """Time (from the first sample) at which the first stretch of :data:`CAPTURE_HOLD_S`
    within both thresholds starts; ``None`` if there is none."""
    ok = (xtrack_m < CAPTURE_XTRACK_M) & (course_err_rad < math.radians(CAPTURE_COURSE_DEG))
    if len(t_s) == 0:
        return None
    start: float | None = None
    for t, good in zip(t_s, ok, strict=True):
        if not good:
            start = None
            continue
        if start is None:
            start = float(t)
        if t - start >= CAPTURE_HOLD_S - 1e-9:
            return start - float(t_s[0])
    return None


def phases(t_s: np.ndarray, xtrack_m: np.ndarray, course_err_rad: np.ndarray) -> Phases:
    """The capture and tracking figures from per-sample errors (NaN samples are ignored)."""
    keep = np.isfinite(xtrack_m)
    t, xt, ce = t_s[keep], xtrack_m[keep], course_err_rad[keep]
    if len(t) == 0:
        return Phases(None, 0.0, None, None)
    cap = capture_time_s(t, xt, ce)
    if cap is None:
        return Phases(None, float(xt.max()), None, None)
    before = t < t[0] + cap
    after = ~before
    return Phases(cap, float(xt[before].max()) if np.any(before) else 0.0,
                  float(xt[after].max()), float(np.sqrt(np.mean(xt[after] ** 2))))
