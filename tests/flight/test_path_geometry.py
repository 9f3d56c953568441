"""The path's turn between two distances (the followers' curvature preview) across joins."""

from __future__ import annotations

import math

import pytest

from cosim.flight.path_geometry import ManagedSegment, turns_between
from cosim.planners.path import Arc, Line

R = 6.5


def _segments() -> list[ManagedSegment]:
    """East 10 m, a left quarter turn of radius R, north 10 m."""
    arc = Arc((10.0, R), R, -math.pi / 2, math.pi / 2)
    after = Line(arc.end_m, (arc.end_m[0], arc.end_m[1] + 10.0))
    return [ManagedSegment(Line((0.0, 0.0), (10.0, 0.0)), 0, 0, 0.0, 1.0),
            ManagedSegment(arc, 1, 1, 10.0, 1.0),
            ManagedSegment(after, 2, 2, 10.0 + arc.length_m, 1.0)]


def turn_between(segs: list[ManagedSegment], i: int, a_m: float, b_m: float) -> float:
    """One window's turn."""
    (turn,) = turns_between(segs, i, 0.0, [a_m], [b_m])
    return turn


def test_a_window_reaching_back_over_a_join_sees_the_segment_before_it():
    segs = _segments()
    # Just onto the leg after the arc, a window from 1 m behind to 2 m ahead: 1 m of arc
    # (a left turn decreases the clockwise course).
    assert turn_between(segs, 2, -1.0, 2.0) == pytest.approx(-1.0 / R)
    # Just onto the arc, 1 m behind is the straight leg: only the 2 m ahead turn.
    assert turn_between(segs, 1, -1.0, 2.0) == pytest.approx(-2.0 / R)
    # Reaching back over the whole arc onto the first leg: the whole quarter turn.
    assert turn_between(segs, 2, -(R * math.pi / 2 + 3.0), 0.0) == pytest.approx(-math.pi / 2)


def test_the_turn_is_the_same_from_either_side_of_a_join():
    segs = _segments()
    arc_len = segs[1].length_m
    for a, b in [(-1.0, 2.0), (-3.0, 0.5), (-0.2, 8.0)]:
        # The same stretch of path, located at the end of the arc or the start of the leg.
        assert turn_between(segs, 1, arc_len + a, arc_len + b) == pytest.approx(
            turn_between(segs, 2, a, b))


def test_before_the_path_and_past_its_end():
    segs = _segments()
    # Before the path's start its first segment is extended (straight), past the end straight.
    assert turn_between(segs, 0, -5.0, 0.0) == 0.0
    assert turn_between(segs, 2, 10.0, 50.0) == 0.0
    # The arc alone extended before its start when it is the first segment.
    assert turn_between(segs[1:], 0, -1.0, 0.0) == pytest.approx(-1.0 / R)


def test_many_windows_at_once_are_each_window_alone_exactly():
    segs = _segments()
    arc_len = segs[1].length_m
    starts = [-12.0, -3.0, -0.2, 0.0, 0.7, 4.0, arc_len - 1.0, 30.0]
    ends = [-11.0, 0.5, 8.0, 0.0, 1.4, 25.0, arc_len + 2.0, 31.0]
    for i, origin in [(0, 3.0), (1, 0.3), (1, -0.4), (2, 1.0)]:
        together = turns_between(segs, i, origin, starts, ends)
        alone = [turn_between(segs, i, origin + a, origin + b)
                 for a, b in zip(starts, ends, strict=True)]
        assert together == alone  # the same floats, not approximately
    # Located on the arc 0.3 m in, 0.7 m to 1.4 m ahead is 0.7 m of arc.
    assert turns_between(segs, 1, 0.3, [0.7], [1.4]) == [pytest.approx(-0.7 / R)]
    # A start without its end is a caller's mistake.
    with pytest.raises(ValueError):
        turns_between(segs, 1, 0.0, [0.0, 1.0], [1.0])
