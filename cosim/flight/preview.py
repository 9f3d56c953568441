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

from collections import deque
from itertools import islice

from cosim.flight.path_geometry import wrap_pi
from cosim.flight.sequencer import Location, SegmentSequencer

#: Quadrature intervals per half window of the averaged course.
_NODES = 8


class PathPreview:
    """The curvature preview of one follower and the averaged course (it keeps the path's
    course at the points the aircraft has passed, so one per follower).

    Parameters
    ----------
    window_s : float
        Width of the preview window, seconds of ground travel.
    entry_s, exit_s : float
        Centres of the entry and exit windows, seconds of ground travel ahead.
    """

    __slots__ = ("window_s", "entry_s", "exit_s", "_seq", "_hist", "_dist_m", "_t_prev",
                 "_vg")

    def __init__(self, window_s: float, entry_s: float, exit_s: float) -> None:
        self.window_s = float(window_s)
        self.entry_s = float(entry_s)
        self.exit_s = float(exit_s)
        self._seq: SegmentSequencer | None = None
        #: (distance flown m, path course at the aircraft's point rad), oldest first.
        self._hist: deque[tuple[float, float]] = deque()
        self._dist_m = 0.0
        self._t_prev: float | None = None
        self._vg = 0.0

    def observe(self, t_s: float, seq: SegmentSequencer, path_course_rad: float,
                groundspeed_mps: float) -> float:
        """Record the path's course at the aircraft's point (call once per update, first);
        returns it unwrapped to continue the course passed."""
        if seq is not self._seq:
            # A new path: the points passed of the old one are no part of it.
            self._seq, self._t_prev = seq, None
            self._hist.clear()
        if self._t_prev is not None:
            self._dist_m += groundspeed_mps * max(t_s - self._t_prev, 0.0)
        self._t_prev, self._vg = t_s, groundspeed_mps
        hist = self._hist
        chi = path_course_rad
        if hist:
            chi = hist[-1][1] + wrap_pi(chi - hist[-1][1])
        hist.append((self._dist_m, chi))
        keep_m = 0.5 * self.window_s * groundspeed_mps
        while len(hist) > 2 and hist[1][0] <= self._dist_m - keep_m:
            hist.popleft()
        return chi

    def turn_rad(self, seq: SegmentSequencer, loc: Location) -> float:
        """The path's course change over the preview window (rad, clockwise): of the entry
        and exit windows' (see the module); the fed-forward course rate is this over
        ``window_s``."""
        half, v = 0.5 * self.window_s, self._vg
        turn_in = self._turn(seq, loc, v * (self.entry_s - half), v * (self.entry_s + half))
        if self.exit_s == self.entry_s:
            return turn_in
        turn_out = self._turn(seq, loc, v * (self.exit_s - half), v * (self.exit_s + half))
        if turn_in * turn_out >= 0.0 and abs(turn_out) > abs(turn_in):
            return turn_out
        return turn_in

    def turn_here_rad(self, seq: SegmentSequencer, loc: Location) -> float:
        """The path's course change over the window centred on the aircraft (rad, clockwise):
        over ``window_s`` it is the course rate the aircraft flies here when it flies the
        preview (the rate of :meth:`averaged_course_rad`)."""
        half_m = 0.5 * self.window_s * self._vg
        return self._turn(seq, loc, -half_m, half_m)

    def averaged_course_rad(self, seq: SegmentSequencer, loc: Location,
                            path_course_rad: float) -> float:
        """The path's course averaged over the window centred on the aircraft, radians
        (within pi of ``path_course_rad``)."""
        half_m = 0.5 * self.window_s * self._vg
        if half_m <= 0.0:
            return path_course_rad
        du = half_m / _NODES
        ahead, cum = [0.0], 0.0
        for k in range(_NODES):
            cum += seq.turn_ahead(loc, k * du, (k + 1) * du)
            ahead.append(cum)
        now = self._dist_m
        behind = [self._passed(now - k * du) - self._hist[-1][1] for k in range(_NODES + 1)]
        return path_course_rad + (_trapezoid(ahead) + _trapezoid(behind)) / (2.0 * _NODES)

    def _turn(self, seq: SegmentSequencer, loc: Location, a_m: float, b_m: float) -> float:
        """Course change of the path between ``a_m`` and ``b_m`` metres from the aircraft's
        point, rad: ahead along the path, behind along the points passed."""
        turn = seq.turn_ahead(loc, max(a_m, 0.0), b_m) if b_m > 0.0 else 0.0
        if a_m < 0.0:
            now = self._dist_m
            turn += self._passed(now + min(b_m, 0.0)) - self._passed(now + a_m)
        return turn

    def _passed(self, dist_m: float) -> float:
        """The path's course at the aircraft's point when it had flown ``dist_m``, rad (before
        the first point kept: the course there)."""
        hist = self._hist
        d0, c0 = hist[0]
        if dist_m <= d0:
            return c0
        for d1, c1 in islice(hist, 1, None):  # no copy of the history per call (13 per tick)
            if dist_m <= d1:
                return c0 + (c1 - c0) * (dist_m - d0) / (d1 - d0) if d1 > d0 else c1
            d0, c0 = d1, c1
        return c0


def _trapezoid(ys: list[float]) -> float:
    """Trapezoid sum of equally spaced samples, in units of the spacing."""
    return sum(ys) - 0.5 * (ys[0] + ys[-1])
