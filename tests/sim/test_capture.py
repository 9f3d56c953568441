"""Cross-track and course error of samples against a path (:mod:`cosim.sim.capture`)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cosim.planners.path import Arc, Line, Path
from cosim.sim.capture import path_errors


def _errors(path: Path, xy: list[tuple[float, float]], course_deg: float = 90.0) -> np.ndarray:
    pts = np.asarray(xy, dtype=float)
    d, _ = path_errors(pts, np.full(len(pts), math.radians(course_deg)), path)
    return d


def test_past_the_end_the_cross_track_is_off_the_final_course_not_to_the_end_point():
    path = Path.polyline([(0.0, 0.0), (10.0, 0.0)])
    # Beside the path, 0.3 m past its end (the sample the end is seen passed on), 0.2 m before
    # its start: all 0.5 m (or 0.4 m) off the line; the end point is 0.58 m away.
    d = _errors(path, [(5.0, 0.5), (10.3, 0.5), (10.3, -0.5), (-0.2, 0.4)])
    assert d == pytest.approx([0.5, 0.5, 0.5, 0.4], abs=1e-9)


def test_past_the_end_of_an_arc_the_cross_track_is_off_its_tangent():
    # A quarter circle left of radius 5 about the origin, from (5, 0) to (0, 5): it ends
    # heading west, so 0.3 m past the end and 0.4 m outside is (-0.3, 5.4).
    arc = Arc((0.0, 0.0), 5.0, 0.0, math.pi / 2)
    path = Path((Line((5.0, -3.0), (5.0, 0.0)), arc))
    d = _errors(path, [(-0.3, 5.4), (-0.3, 4.6)], course_deg=270.0)
    # The linestring samples the arc every 0.25 m: its last chord is within 1.5 deg of the tangent.
    assert d == pytest.approx([0.4, 0.4], abs=0.3 * math.radians(1.5) + 1e-6)


def test_after_a_corner_only_what_is_past_the_end_is_measured_off_the_final_course():
    # A corner, then north to (10, 10): (9, 10.5) is 0.5 m past the end and 1 m west of the
    # final course (1.12 m from the end point); (11, 9) is beside the last leg, 1 m off it.
    path = Path.polyline([(0.0, 0.0), (10.0, 0.0), (10.0, 10.0)])
    d = _errors(path, [(9.0, 10.5), (11.0, 9.0), (10.0, 5.0)], course_deg=0.0)
    assert d == pytest.approx([1.0, 1.0, 0.0], abs=1e-9)
