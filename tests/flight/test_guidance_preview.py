"""The followers' curvature preview (:mod:`cosim.flight.preview`) and the vector field's design
from the L1 gains, checked on geometry alone (no flight)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cosim.flight.course_loop import G_MPS2, CourseLoop
from cosim.flight.guidance_gains import L1Gains
from cosim.flight.l1 import L1Law
from cosim.flight.path_geometry import wrap_pi
from cosim.flight.preview import PathPreview
from cosim.flight.sequencer import SegmentSequencer
from cosim.flight.vector_field import VectorFieldLaw
from cosim.planners.path import Path

V_MPS = 13.41
R_M = 6.5
WINDOW_S = 0.6
LOOP = CourseLoop(course_kp=1.35, course_ki=0.22, bank_limit_rad=math.radians(72.0),
                  bank_rate_rps=math.radians(120.0))
GAINS = L1Gains(period_s=2.53, damping=1.0 / math.sqrt(2.0), preview_ahead_s=0.24,
                preview_exit_s=0.13, preview_window_s=WINDOW_S, preview_hold_gain=1.0)


def _corner() -> SegmentSequencer:
    """A leg east, a right turn of 90 deg filleted at 6.5 m, a leg south."""
    return SegmentSequencer(Path.polyline([(0.0, 0.0), (40.0, 0.0), (40.0, -40.0)]), R_M,
                            t_s=0.0, stall_s=10.0)


def _fly_on_path(seq: SegmentSequencer, preview: PathPreview, s_end_m: float, dt_s: float = 0.025):
    """Move a point along the path (on it, at V), feeding the preview; (s, path course,
    averaged course, previewed turn) at each step."""
    path = seq.managed_path
    out, t, s = [], 0.0, 0.0
    while s <= s_end_m:
        x, y = path.point_at(s)
        loc = seq.locate(t, x, y)
        seg = loc.segment
        chi = seg.course_at(loc.along_m) if seg.is_arc else seg.course_rad
        course, turn, _ = preview.update(t, seq, loc, chi, V_MPS)
        out.append((s, chi, course, turn))
        t += dt_s
        s += V_MPS * dt_s
    return out


def test_averaged_course_is_the_path_course_away_from_curvature_changes():
    seq = _corner()
    arc = seq.managed_path.segments[1]
    start = seq.managed_path.segments[0].length_m
    rows = _fly_on_path(seq, PathPreview(WINDOW_S, GAINS.preview_ahead_s, GAINS.preview_exit_s),
                        start + arc.length_m + 20.0)
    half_m = 0.5 * WINDOW_S * V_MPS
    for s, chi, avg, _ in rows:
        if s < start - half_m - 0.5 or s > start + arc.length_m + half_m + 0.5:
            assert wrap_pi(avg - chi) == pytest.approx(0.0, abs=1e-9), s
    # Half a window before the arc the averaged course has started to turn; at the arc's start
    # it leads the path by about the turn of a quarter window (the mean of the ramp ahead).
    at_start = min(rows, key=lambda r: abs(r[0] - start))
    lead = wrap_pi(at_start[2] - at_start[1])
    quarter = 0.5 * half_m / R_M
    assert 0.0 < lead == pytest.approx(0.5 * quarter, rel=0.15)


def test_averaged_course_sees_the_arc_behind_after_its_end():
    """Just past the arc's end the path behind is the arc the aircraft flew, not the exit leg
    extended backwards: the averaged course still lags the leg's."""
    seq = _corner()
    start = seq.managed_path.segments[0].length_m
    end = start + seq.managed_path.segments[1].length_m
    rows = _fly_on_path(seq, PathPreview(WINDOW_S, GAINS.preview_ahead_s, GAINS.preview_exit_s),
                        end + 1.0)
    s, chi, avg, turn = rows[-1]
    assert s > end
    assert wrap_pi(avg - chi) < -0.05  # right turn: the averaged course is still short of it
    assert turn > 0.0  # the exit window still feeds the arc forward


def test_the_exit_window_holds_the_turn_longer_than_the_entry_window():
    seq = _corner()
    start = seq.managed_path.segments[0].length_m
    end = start + seq.managed_path.segments[1].length_m
    split = _fly_on_path(seq, PathPreview(WINDOW_S, GAINS.preview_ahead_s, GAINS.preview_exit_s),
                         end + 8.0)
    single = _fly_on_path(_corner(), PathPreview(WINDOW_S, GAINS.preview_ahead_s,
                                                 GAINS.preview_ahead_s), end + 8.0)
    for (s, _, _, t_split), (_, _, _, t_single) in zip(split, single, strict=True):
        if s < start:
            assert t_split == pytest.approx(t_single, abs=1e-12)  # entry: the entry window
        else:
            assert t_split >= t_single - 1e-12  # exit: the later of the two
    assert any(t_split > t_single + 0.05 for (s, _, _, t_split), (_, _, _, t_single)
               in zip(split, single, strict=True) if s > end - 2.0)


def test_the_held_turn_is_fed_forward_over_its_gain_as_the_aircraft_turns_it():
    """The entry window's turn over ``1 + (k - 1) w``, ``w`` the part of it turned here (0 on
    the leg before the arc, 1 through the arc); the exit window's as it is. On a reversal
    (half a circle), long enough to be held."""
    k = 1.157

    def reversal() -> SegmentSequencer:
        return SegmentSequencer(Path.polyline([(0.0, 0.0), (40.0, 0.0), (40.0, -2 * R_M),
                                               (0.0, -2 * R_M)]), R_M, t_s=0.0, stall_s=10.0)

    seq, seq_k, seq_in = reversal(), reversal(), reversal()
    plain = PathPreview(WINDOW_S, GAINS.preview_ahead_s, GAINS.preview_exit_s)
    held = PathPreview(WINDOW_S, GAINS.preview_ahead_s, GAINS.preview_exit_s, hold_gain=k)
    entry = PathPreview(WINDOW_S, GAINS.preview_ahead_s, GAINS.preview_ahead_s)
    path = seq.managed_path
    end = sum(seg.length_m for seg in path.segments[:-1])
    t, s, kinds = 0.0, 0.0, set()
    while s <= end + 8.0:
        x, y = path.point_at(s)
        turns = []
        for q, pv in ((seq, plain), (seq_k, held), (seq_in, entry)):
            loc = q.locate(t, x, y)
            seg = loc.segment
            _, turn, turn_here = pv.update(t, q, loc, seg.course_at(loc.along_m) if seg.is_arc
                                           else seg.course_rad, V_MPS)
            turns.append(turn)
            if pv is plain:
                here = turn_here
        t_plain, t_held, t_entry = turns
        if t_plain != t_entry:  # the exit window's
            assert t_held == t_plain
            kinds.add("exit")
        elif t_plain * here > 0.0:
            w = min(1.0, here / t_plain)
            assert t_held == pytest.approx(t_plain / (1.0 + (k - 1.0) * w), rel=1e-12)
            kinds.add("held" if w > 1.0 - 1e-9 else "entry")
        else:
            assert t_held == t_plain
        t, s = t + 0.025, s + V_MPS * 0.025
    assert kinds == {"entry", "held", "exit"}
    with pytest.raises(ValueError):
        PathPreview(WINDOW_S, 0.2, 0.1, hold_gain=0.0)


def test_vector_field_designed_from_the_l1_gains():
    """Approach angle = L1's intercept cap, bend length L1, and the linearised line loop
    ``s^2 + (g kp / V + c K V) s + g kp K`` damped at L1's zeta."""
    vf = VectorFieldLaw.designed(LOOP, R_M, GAINS)
    l1 = L1Law(GAINS, LOOP)
    line = SegmentSequencer(Path.polyline([(0.0, 0.0), (40.0, 0.0)]), R_M, t_s=0.0,
                            stall_s=10.0).segments[0]
    for v in (10.0, 13.41, 16.0):
        chi_inf, k, lead = vf.field(v, line)
        assert chi_inf == pytest.approx(l1.max_intercept_rad(v))
        assert k == pytest.approx(1.0 / l1.l1_m(v))
        gain = chi_inf * 2.0 / math.pi * k
        poles = np.roots([1.0, G_MPS2 * LOOP.course_kp / v + lead * gain * v,
                          G_MPS2 * LOOP.course_kp * gain])
        zeta = -poles.real / np.abs(poles)
        assert zeta == pytest.approx([GAINS.damping] * 2, abs=1e-9)
    # A bare law keeps the hand-tuned constants.
    bare = VectorFieldLaw(LOOP, R_M)
    assert bare.field(13.41, line) == (bare.chi_inf_rad, bare.k_path_per_m, bare.field_lead)


def test_turn_here_is_the_course_rate_flown_on_the_path():
    """Zero on the leg well before the arc, the arc's whole window of turn in its middle
    (window * V / R), and in between while the window straddles the arc's start."""
    seq = _corner()
    start = seq.managed_path.segments[0].length_m
    arc = seq.managed_path.segments[1].length_m
    preview = PathPreview(WINDOW_S, GAINS.preview_ahead_s, GAINS.preview_exit_s)
    path = seq.managed_path
    half_m = 0.5 * WINDOW_S * V_MPS
    t, s, seen = 0.0, 0.0, {}
    while s <= start + 0.5 * arc:
        x, y = path.point_at(s)
        loc = seq.locate(t, x, y)
        seg = loc.segment
        seen[s] = preview.update(t, seq, loc, seg.course_at(loc.along_m) if seg.is_arc
                                 else seg.course_rad, V_MPS).turn_here_rad
        t, s = t + 0.025, s + V_MPS * 0.025
    for s, turn in seen.items():
        if s < start - half_m - 0.5:
            assert turn == pytest.approx(0.0, abs=1e-9), s
    mid = max(seen)
    assert seen[mid] == pytest.approx(WINDOW_S * V_MPS / R_M, rel=0.02)
    at_start = min(seen, key=lambda k: abs(k - start))
    assert 0.3 * seen[mid] < seen[at_start] < 0.7 * seen[mid]
