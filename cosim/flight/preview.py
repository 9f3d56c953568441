"""The followers' curvature preview, and the course it makes the aircraft fly.

The feed-forward banks for the path's mean course rate over a window ``W`` of ground travel
(the roll-in time to the bank of the plans' turns at the rate limit), centred ahead by the delay of the
aircraft's turn behind the command. That delay is not one number: rolling in, the turn
waits for the lift to build up after the bank; rolling out, the turn rate falls with the
bank at once (mav85 at the 70.5 deg of a 6.5 m turn: 0.23 s in, 0.16 s out, :func:`cosim.flight.guidance_design.
turn_rate_delays_s`; the bank-rate limit clipping the ramp's steep start is the smaller
part: with a ramp shaped to the limit the entry delay was 0.20 s against 0.22 s). :meth:`PathPreview.turn_rad`
takes each turn's entry from the window centred at the entry delay and its exit from the one
at the exit delay: of the two windows' turns, the larger where they agree in sense (the
entry window sees a coming turn first, the exit window still sees the one ending), the entry
window's where they disagree (a reversal: the new bank is wanted as early as roll-in allows).

Flying that preview, the aircraft turns the path's course averaged over the window centred on
itself: it rolls in before each arc and out before its end.
:meth:`PathPreview.averaged_course_rad` is that course, for the followers' feedback to hold
instead of the path's own tangent; held to the tangent, the feedback banked out of the early
roll-in (on the line before an arc the aircraft turns off it) and the aircraft came out of
the arc late.

Both windows reach behind the aircraft. Behind it the path is what it has flown past (the
path's course at each point passed, kept for half a window), not the segment it is on
extended backwards: that lost an arc's exit the moment the aircraft passed the arc's end.
"""

from __future__ import annotations

import math

from cosim.flight.path_geometry import wrap_pi
from cosim.flight.sequencer import Location, SegmentSequencer

#: Quadrature intervals per half window of the averaged course.
_NODES = 8
#: Points passed dropped from the front of the history before the lists are compacted.
_COMPACT = 64
#: The quadrature nodes' indices as floats (``k * du`` is the same float with ``k`` an int).
_KS = tuple(float(k) for k in range(_NODES + 1))
#: The points passed less the course here where the course passed is all one.
_ZEROS = [0.0] * (_NODES + 1)


class PathPreview:
    """The curvature preview of one follower and the averaged course (it keeps the path's
    course at the points the aircraft has passed, so one per follower).

    Per guidance tick the first call after :meth:`observe` (:meth:`averaged_course_rad`)
    evaluates every window of the tick at once: the 11 windows ahead in one walk over the
    segments (:meth:`SegmentSequencer.turns_ahead`), the points passed in one backward pass
    over the history; :meth:`turn_rad` and :meth:`turn_here_rad` then return what it kept.
    Each number is computed with the same operations as a window on its own, so the floats
    do not depend on this grouping.

    Parameters
    ----------
    window_s : float
        Width of the preview window, seconds of ground travel.
    entry_s, exit_s : float
        Centres of the entry and exit windows, seconds of ground travel ahead.
    """

    __slots__ = ("window_s", "entry_s", "exit_s", "_seq", "_d", "_c", "_start", "_dist_m",
                 "_t_prev", "_vg", "_half_s", "_in_lo_s", "_in_hi_s", "_out_lo_s",
                 "_out_hi_s", "_same_from", "_loc", "_avg_rad", "_turn_rad", "_here_rad")

    def __init__(self, window_s: float, entry_s: float, exit_s: float) -> None:
        self.window_s = float(window_s)
        self.entry_s = float(entry_s)
        self.exit_s = float(exit_s)
        half = self._half_s = 0.5 * self.window_s
        self._in_lo_s, self._in_hi_s = self.entry_s - half, self.entry_s + half
        self._out_lo_s, self._out_hi_s = self.exit_s - half, self.exit_s + half
        self._seq: SegmentSequencer | None = None
        #: Distance flown (m) and path course at the aircraft's point (rad) of the points
        #: passed, oldest first from ``_start`` (parallel lists: dropping the oldest moves
        #: the start instead of shifting the lists).
        self._d: list[float] = []
        self._c: list[float] = []
        self._start = 0
        #: Index of the first of the latest points passed whose courses are all the same float.
        self._same_from = 0
        self._dist_m = 0.0
        self._t_prev: float | None = None
        self._vg = 0.0
        #: The location this tick's windows were evaluated at (None: not yet this tick).
        self._loc: Location | None = None
        self._avg_rad = self._turn_rad = self._here_rad = 0.0

    def observe(self, t_s: float, seq: SegmentSequencer, path_course_rad: float,
                groundspeed_mps: float) -> float:
        """Record the path's course at the aircraft's point (call once per update, first);
        returns it unwrapped to continue the course passed."""
        self._loc = None
        d, c = self._d, self._c
        if seq is not self._seq:
            # A new path: the points passed of the old one are no part of it.
            self._seq, self._t_prev = seq, None
            d.clear()
            c.clear()
            self._start = 0
        if self._t_prev is not None:
            self._dist_m += groundspeed_mps * max(t_s - self._t_prev, 0.0)
        self._t_prev, self._vg = t_s, groundspeed_mps
        chi = path_course_rad
        if d:
            chi = c[-1] + wrap_pi(chi - c[-1])
        if not d or not _same(chi, c[-1]):
            self._same_from = len(d)
        now = self._dist_m
        d.append(now)
        c.append(chi)
        keep_m = 0.5 * self.window_s * groundspeed_mps
        s = self._start
        while len(d) - s > 2 and d[s + 1] <= now - keep_m:
            s += 1
        if s >= _COMPACT:
            del d[:s]
            del c[:s]
            self._same_from -= s
            s = 0
        self._start = s
        return chi

    def turn_rad(self, seq: SegmentSequencer, loc: Location) -> float:
        """The path's course change over the preview window (rad, clockwise): of the entry
        and exit windows' (see the module); the fed-forward course rate is this over
        ``window_s``."""
        if loc is not self._loc:
            self._evaluate(seq, loc)
        return self._turn_rad

    def turn_here_rad(self, seq: SegmentSequencer, loc: Location) -> float:
        """The path's course change over the window centred on the aircraft (rad, clockwise):
        over ``window_s`` it is the course rate the aircraft flies here when it flies the
        preview (the rate of :meth:`averaged_course_rad`)."""
        if loc is not self._loc:
            self._evaluate(seq, loc)
        return self._here_rad

    def averaged_course_rad(self, seq: SegmentSequencer, loc: Location,
                            path_course_rad: float) -> float:
        """The path's course averaged over the window centred on the aircraft, radians
        (within pi of ``path_course_rad``)."""
        if self._half_s * self._vg <= 0.0:
            return path_course_rad
        if loc is not self._loc:
            self._evaluate(seq, loc)
        return path_course_rad + self._avg_rad

    # --- internals -----------------------------------------------------------------------

    def _evaluate(self, seq: SegmentSequencer, loc: Location) -> None:
        """Every window of this tick: the averaged course's offset, :meth:`turn_rad`'s and
        :meth:`turn_here_rad`'s turns."""
        v = self._vg
        half_m = self._half_s * v
        # The windows (metres from the aircraft's point): the entry, the exit, here.
        wins = [(v * self._in_lo_s, v * self._in_hi_s), (-half_m, half_m)]
        two = self.exit_s != self.entry_s
        if two:
            wins.insert(1, (v * self._out_lo_s, v * self._out_hi_s))
        # Their parts ahead (behind the aircraft is the history's): [max(a, 0), b] for b > 0.
        starts = [0.0 if 0.0 > a_m else a_m for a_m, b_m in wins if b_m > 0.0]
        ends = [b_m for _, b_m in wins if b_m > 0.0]
        n_win = len(starts)
        du = half_m / _NODES
        quad = half_m > 0.0
        if quad:
            starts += [k * du for k in _KS[:-1]]
            ends += [k * du for k in _KS[1:]]
        turns = seq.turns_ahead(loc, starts, ends)
        # Where the course passed is all one (a straight leg), every difference of points
        # passed is 0.0: the backward pass is skipped, not approximated.
        bent = self._same_from > self._start
        now = self._dist_m
        want = [now - k * du for k in _KS] if quad and bent else []
        n_q = len(want)
        if bent:
            for a_m, b_m in wins:
                if a_m < 0.0:
                    want.append(now + (0.0 if 0.0 < b_m else b_m))  # now + min(b_m, 0.0)
                    want.append(now + a_m)
        passed = self._passed(want) if want else want
        out = _window_turns(wins, turns, passed[n_q:] if bent else [])
        turn_in, self._here_rad = out[0], out[-1]
        if two:
            turn_out = out[1]
            if turn_in * turn_out >= 0.0 and abs(turn_out) > abs(turn_in):
                turn_in = turn_out
        self._turn_rad = turn_in
        if quad:
            self._avg_rad = _averaged_offset(turns[n_win:], passed[:n_q] if bent else _ZEROS,
                                             self._c[-1] if bent else 0.0)
        self._loc = loc

    def _passed(self, dists_m: list[float]) -> list[float]:
        """The path's course at the aircraft's point when it had flown each of ``dists_m``,
        rad (before the first point kept: the course there; past the last, the last).

        A backward pass: the distances flown never decrease, so the point kept at or after
        each distance is found from the end, from where the previous (larger) one was.
        Linear between points, as ``c0 + (c1 - c0) * (x - d0) / (d1 - d0)``.
        """
        d, c, s = self._d, self._c, self._start
        d0, c0 = d[s], c[s]
        last = len(d) - 1
        d_last = d[last]
        out = []
        j = last
        prev = d_last
        for x in dists_m:
            if x <= d0:
                out.append(c0)
                continue
            if x > d_last:
                out.append(c[last])
                continue
            if x > prev:
                j = last  # out of order: search from the end again
            prev = x
            # The first point at or past x: d[j - 1] < x <= d[j], j > s.
            while j - 1 > s and d[j - 1] >= x:
                j -= 1
            da, db = d[j - 1], d[j]
            ca, cb = c[j - 1], c[j]
            out.append(ca + (cb - ca) * (x - da) / (db - da) if db > da else cb)
        return out


def _window_turns(wins: list[tuple[float, float]], turns_ahead: list[float],
                  passed_rad: list[float]) -> list[float]:
    """Each window's turn, rad: its part ahead (``turns_ahead``, one per window reaching
    ahead) plus, for one reaching behind, the course passed at its end less at its start
    (``passed_rad``, two per window reaching behind; none where the course passed is all
    one, whose differences are all 0.0)."""
    out, w, p = [], 0, 0
    for a_m, b_m in wins:
        turn = 0.0
        if b_m > 0.0:
            turn = turns_ahead[w]
            w += 1
        if a_m < 0.0 and passed_rad:
            turn += passed_rad[p] - passed_rad[p + 1]
            p += 2
        out.append(turn)
    return out


def _same(a: float, b: float) -> bool:
    """``a`` and ``b`` are the same float (``-0.0`` is not ``0.0`` here: the sums differ)."""
    return a == b and (a != 0.0 or math.copysign(1.0, a) == math.copysign(1.0, b))


def _averaged_offset(turns_ahead: list[float], passed_rad: list[float], now_rad: float) -> float:
    """The averaged course less the path's course here, rad: the trapezoid mean over the
    window of the course ahead (the cumulative ``turns_ahead`` of the half window's
    intervals) and behind (``passed_rad``, from here back, less the course here ``now_rad``).
    """
    ahead, cum = [0.0], 0.0
    for turn in turns_ahead:
        cum += turn
        ahead.append(cum)
    behind = [x - now_rad for x in passed_rad]
    return (_trapezoid(ahead) + _trapezoid(behind)) / (2.0 * _NODES)


def _trapezoid(ys: list[float]) -> float:
    """Trapezoid sum of equally spaced samples, in units of the spacing."""
    return sum(ys) - 0.5 * (ys[0] + ys[-1])
