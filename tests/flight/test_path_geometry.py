"""The path's turn and its integral along it (the followers' curvature preview), across joins."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cosim.flight.path_geometry import ManagedSegment, PathTurns
from cosim.planners.path import Arc, Line

R = 6.5


def _segments() -> list[ManagedSegment]:
    """East 10 m, a left quarter turn of radius R, north 10 m."""
    arc = Arc((10.0, R), R, -math.pi / 2, math.pi / 2)
    after = Line(arc.end_m, (arc.end_m[0], arc.end_m[1] + 10.0))
    return [ManagedSegment(Line((0.0, 0.0), (10.0, 0.0)), 0, 0, 0.0, 1.0),
            ManagedSegment(arc, 1, 1, 10.0, 1.0),
            ManagedSegment(after, 2, 2, 10.0 + arc.length_m, 1.0)]


def _theta_brute(segs: list[ManagedSegment], s_m: float) -> float:
    """The course change from the start to ``s_m``, summed segment by segment."""
    turn, start = 0.0, 0.0
    if s_m < 0.0:
        return segs[0].course_rate_per_m * s_m
    for seg in segs:
        part = min(max(s_m - start, 0.0), seg.length_m)
        turn += seg.course_rate_per_m * part
        start += seg.length_m
    return turn


def test_the_turn_between_two_distances_across_joins():
    segs = _segments()
    turns = PathTurns(segs)
    arc_end = 10.0 + segs[1].length_m

    def between(a: float, b: float) -> float:
        return turns.at(b)[0] - turns.at(a)[0]

    # 1 m behind the arc's end to 2 m past it: 1 m of arc (a left turn decreases the course).
    assert between(arc_end - 1.0, arc_end + 2.0) == pytest.approx(-1.0 / R)
    # From 1 m before the arc to 2 m into it: only the 2 m of arc turn.
    assert between(9.0, 12.0) == pytest.approx(-2.0 / R)
    # The whole quarter turn, and nothing before the path (its first leg extended) or past it.
    assert between(7.0, arc_end) == pytest.approx(-math.pi / 2)
    assert between(-5.0, 0.0) == 0.0
    assert between(arc_end + 10.0, arc_end + 50.0) == 0.0
    # An arc as the first segment is extended before its start.
    first_arc = PathTurns(segs[1:])
    assert first_arc.at(0.0)[0] - first_arc.at(-1.0)[0] == pytest.approx(-1.0 / R)


def test_at_matches_a_brute_force_sum_and_integral():
    segs = _segments()
    turns = PathTurns(segs)
    s = np.linspace(-3.0, 35.0, 3801)
    theta = np.array([turns.at(x)[0] for x in s])
    assert theta == pytest.approx([_theta_brute(segs, x) for x in s], abs=1e-12)
    # The integral is the integral of theta: against a fine trapezoid of the brute force.
    integral = np.array([turns.at(x)[1] for x in s])
    brute = np.concatenate([[0.0], np.cumsum(0.5 * (theta[1:] + theta[:-1]) * np.diff(s))])
    assert integral - integral[0] == pytest.approx(brute, abs=1e-4)


def test_no_segments_is_a_mistake():
    with pytest.raises(ValueError):
        PathTurns([])


def test_straight_is_true_only_where_no_curved_segment_lies_between():
    segs = _segments()
    turns = PathTurns(segs)
    arc_end = 10.0 + segs[1].length_m
    assert turns.straight(0.0, 10.0)  # the first leg up to the arc's start
    assert turns.straight(-5.0, 9.9)  # before the path: its first (straight) leg extended
    assert not turns.straight(9.0, 10.5)  # reaches onto the arc
    assert not turns.straight(12.0, 12.5)  # on the arc
    assert turns.straight(arc_end, arc_end + 100.0)  # the last leg and straight on past it
    assert not PathTurns(segs[1:]).straight(-2.0, -1.0)  # a first arc extended before its start
    # A zero-length arc turns nothing.
    flat = [segs[0], ManagedSegment(Arc((10.0, R), R, -math.pi / 2, 0.0), 1, 1, 10.0, 1.0), segs[2]]
    assert PathTurns(flat).straight(0.0, 30.0)


def _straight_brute(segs: list[ManagedSegment], s0_m: float, s1_m: float) -> bool:
    """No segment of non-zero length and curvature overlaps [s0, s1] (the first extended
    before the start, the path straight past its end)."""
    start = 0.0
    for k, seg in enumerate(segs):
        end = start + seg.length_m
        lo = -math.inf if k == 0 else start
        if seg.course_rate_per_m != 0.0 and seg.length_m > 0.0 and lo < s1_m and s0_m < end:
            return False
        start = end
    return True


def test_straight_remembers_its_stretch_without_changing_an_answer():
    """Queries in any order (the cached stretch hit, missed and replaced) answer as the brute
    force does, on a path of legs, arcs and a zero-length arc."""
    segs = _segments()
    far = Line(segs[2].geometry.end_m, (segs[2].geometry.end_m[0], segs[2].geometry.end_m[1] + 5.0))
    arc2 = Arc((segs[2].geometry.end_m[0] + R, far.end_m[1]), R, math.pi, -math.pi / 3)
    zero = Arc(far.end_m, R, 0.0, 0.0)
    s = [0.0, 10.0, 10.0 + segs[1].length_m]
    extra = [ManagedSegment(far, 3, 3, s[2] + 10.0, 1.0), ManagedSegment(zero, 4, 4, s[2] + 15.0, 1.0),
             ManagedSegment(arc2, 5, 5, s[2] + 15.0, 1.0)]
    segs = segs + extra
    turns = PathTurns(segs)
    rng = np.random.default_rng(3)
    s0 = rng.uniform(-5.0, 60.0, 4000)
    # Runs of nearby queries (as a follower makes) mixed with jumps.
    s0[::3] = np.sort(s0[::3])
    s1 = s0 + rng.uniform(0.0, 8.0, 4000)
    for a, b in zip(s0.tolist(), s1.tolist(), strict=True):
        assert turns.straight(a, b) == _straight_brute(segs, a, b), (a, b)
