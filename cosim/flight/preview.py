"""The followers' curvature preview, and the course it makes the aircraft fly.

The feed-forward banks for the path's mean course rate over a window ``W`` of ground travel
(the roll-in time to the bank of the plans' turns at the rate limit), centred ahead by the delay of the
aircraft's turn behind the command. That delay is not one number: rolling in, the turn
waits for the lift to build up after the bank; rolling out, the turn rate falls with the
bank at once (mav85 at the 70.5 deg of a 6.5 m turn: 0.23 s in, 0.16 s out, :func:`cosim.flight.guidance_design.
turn_rate_delays_s`; the bank-rate limit clipping the ramp's steep start is the smaller
part: with a ramp shaped to the limit the entry delay was 0.20 s against 0.22 s). :attr:`Previewed.turn_rad`
takes each turn's entry from the window centred at the entry delay and its exit from the one
at the exit delay: of the two windows' turns, the larger where they agree in sense (the
entry window sees a coming turn first, the exit window still sees the one ending), the entry
window's where they disagree (a reversal: the new bank is wanted as early as roll-in allows).

Through a held turn the aircraft turns faster than the bank commanded for it, by the held
turn's gain ``k`` of its design (mav85: 1.147; the lift the autopilot adds to win back the
roll-in's sink turns it too, :mod:`cosim.flight.guidance_design`). The entry window's turn
is divided by ``1 + (k - 1) w``, ``w`` the part of it that the aircraft already turns here
(the turn of the window centred on the aircraft over the entry window's, within [0, 1]): 0
as a turn starts, 1 through it, so that the excess is taken off as it builds up with the
turn flown. The exit window's turn is fed forward as it is: rolling out, the turn follows the
bank down within the exit delay (over the exit ramp the design flight turns 1.001 times the
course commanded); divided there too (by the entry window's part of it), the L1
follower's peak on the guidance bench's 180 deg fillet grew to 0.61 m where this gives
0.37 m (0.40 m without the gain).

Flying that preview, the aircraft turns the path's course averaged over the window centred on
itself: it rolls in before each arc and out before its end.
:attr:`Previewed.course_rad` is that course, for the followers' feedback to hold
instead of the path's own tangent; held to the tangent, the feedback banked out of the early
roll-in (on the line before an arc the aircraft turns off it) and the aircraft came out of
the arc late.

Both windows reach behind the aircraft. Behind it the path is what it has flown past (the
path's course at each point passed, kept for half a window), not the segment it is on
extended backwards: that lost an arc's exit the moment the aircraft passed the arc's end.

Every window's turn and the mean course are differences of cumulative functions, exact for
the piecewise-linear course they integrate: ahead, the path's turn and its integral tabulated
at the segments' starts (:class:`cosim.flight.path_geometry.PathTurns`); behind, the course
passed (linear between the points passed) and its running integral, kept with each point. A
tick is thus a few bisections, not a walk over the segments per window and a quadrature of
the mean (17 points, 9.3 us of the loop's ~23 us per UAV and tick).
"""

from __future__ import annotations

from bisect import bisect_left
from typing import Callable, NamedTuple

from cosim.flight.path_geometry import wrap_pi
from cosim.flight.sequencer import Location, SegmentSequencer

_new_tuple = tuple.__new__


class Previewed(NamedTuple):
    """The preview of one tick.

    Attributes
    ----------
    course_rad : float
        The path's course averaged over the window centred on the aircraft, radians (within
        pi of the path's course there): the course the aircraft flies here when it flies the
        preview, which the followers' feedback holds instead of the path's tangent.
    turn_rad : float
        The path's course change over the preview window (rad, clockwise): of the entry and
        exit windows', the entry window's less the held turn's excess (see the module); the
        fed-forward course rate is this over the window.
    turn_here_rad : float
        The course change over the window centred on the aircraft (rad, clockwise): over the
        window it is the course rate the aircraft flies here when it flies the preview.
    """

    course_rad: float
    turn_rad: float
    turn_here_rad: float


#: Points passed dropped from the front of the history before the lists are compacted.
_COMPACT = 64


class PathPreview:
    """The curvature preview of one follower and the averaged course (it keeps the path's
    course at the points the aircraft has passed, so one per follower).

    :meth:`update`, once per guidance tick, records the aircraft's point and evaluates every
    window of the tick at once.

    Parameters
    ----------
    window_s : float
        Width of the preview window, seconds of ground travel.
    entry_s, exit_s : float
        Centres of the entry and exit windows, seconds of ground travel ahead.
    hold_gain : float
        Course rate flown through a held turn over the commanded (see the module); 1 feeds
        every turn forward as it is.
    """

    __slots__ = ("window_s", "entry_s", "exit_s", "hold_gain", "_hold_excess", "_seq", "_d",
                 "_c", "_j", "_start", "_dist_m", "_t_prev", "_vg", "_half_s", "_in_lo_s",
                 "_in_hi_s", "_out_lo_s", "_out_hi_s", "_reach_s", "_bent", "_avg_rad", "_turn_rad",
                 "_here_rad")

    def __init__(self, window_s: float, entry_s: float, exit_s: float, *,
                 hold_gain: float = 1.0) -> None:
        if not hold_gain > 0:
            raise ValueError(f"hold_gain must be positive, got {hold_gain!r}")
        self.window_s = float(window_s)
        self.entry_s = float(entry_s)
        self.exit_s = float(exit_s)
        self.hold_gain = float(hold_gain)
        self._hold_excess = self.hold_gain - 1.0
        half = self._half_s = 0.5 * self.window_s
        self._in_lo_s, self._in_hi_s = self.entry_s - half, self.entry_s + half
        self._out_lo_s, self._out_hi_s = self.exit_s - half, self.exit_s + half
        #: How far ahead the windows reach, seconds of ground travel.
        self._reach_s = max(self._in_hi_s, self._out_hi_s, half)
        self._seq: SegmentSequencer | None = None
        #: Distance flown (m), path course at the aircraft's point (rad) and that course's
        #: integral over the distance flown (rad m) of the points passed, oldest first from
        #: ``_start`` (parallel lists: dropping the oldest moves the start instead of
        #: shifting the lists).
        self._d: list[float] = []
        self._c: list[float] = []
        self._j: list[float] = []
        self._start = 0
        #: Index of the last point passed whose course differs from the one before it (the
        #: course passed is all one from there on).
        self._bent = 0
        self._dist_m = 0.0
        self._t_prev: float | None = None
        self._vg = 0.0
        self._avg_rad = self._turn_rad = self._here_rad = 0.0

    def update(self, t_s: float, seq: SegmentSequencer, loc: Location, path_course_rad: float,
               groundspeed_mps: float) -> Previewed:
        """The preview at the aircraft's location ``loc`` on ``seq`` (once per guidance tick).

        Parameters
        ----------
        t_s : float
            Simulated time, seconds (non-decreasing).
        seq, loc : SegmentSequencer, Location
            The path and where the aircraft is on it.
        path_course_rad : float
            The path's course at the aircraft's point, radians clockwise from north.
        groundspeed_mps : float
            Groundspeed, m/s (the windows are seconds of ground travel).
        """
        self._observe(t_s, seq, path_course_rad, groundspeed_mps)
        self._evaluate(seq, loc)
        return _new_tuple(Previewed, (path_course_rad + self._avg_rad, self._turn_rad, self._here_rad))

    def _observe(self, t_s: float, seq: SegmentSequencer, path_course_rad: float,
                 groundspeed_mps: float) -> None:
        """Record the path's course at the aircraft's point, unwrapped to continue the
        course passed."""
        d, c, j = self._d, self._c, self._j
        if seq is not self._seq:
            # A new path: the points passed of the old one are no part of it.
            self._seq, self._t_prev = seq, None
            d.clear()
            c.clear()
            j.clear()
            self._start = self._bent = 0
        t_prev = self._t_prev
        if t_prev is not None and t_s > t_prev:
            self._dist_m += groundspeed_mps * (t_s - t_prev)
        self._t_prev, self._vg = t_s, groundspeed_mps
        now = self._dist_m
        chi = path_course_rad
        s = self._start
        if d:
            c_prev = c[-1]
            if chi != c_prev:  # (on a leg it is the same float: nothing to unwrap)
                chi = c_prev + wrap_pi(chi - c_prev)
                if chi != c_prev:
                    self._bent = len(d)
            j_now = j[-1] + 0.5 * (c_prev + chi) * (now - d[-1])
            if chi == c_prev and len(d) - 2 >= s and c[-2] == chi:
                # A straight run (three points of one course): its last point moves on, as
                # the course between its ends is that one course (and the integral is
                # linear there). A leg keeps two points, not one a tick.
                d[-1] = now
                j[-1] = j_now
            else:
                d.append(now)
                c.append(chi)
                j.append(j_now)
        else:
            d.append(now)
            c.append(chi)
            j.append(0.0)
        keep_m = self._half_s * groundspeed_mps
        while len(d) - s > 2 and d[s + 1] <= now - keep_m:
            s += 1
        if s >= _COMPACT:
            del d[:s]
            del c[:s]
            del j[:s]
            self._bent = self._bent - s if self._bent > s else 0
            s = 0
        self._start = s

    # --- internals -----------------------------------------------------------------------

    def _evaluate(self, seq: SegmentSequencer, loc: Location) -> None:
        """Every window of this tick: the averaged course's offset and the turns of
        :class:`Previewed`.

        A window from ``a`` to ``b`` metres (from the aircraft's point) turns the path's
        ``theta(S + b) - theta(S + max(a, 0))`` ahead (``b > 0``) plus, reaching behind
        (``a < 0``), the course passed at ``min(b, 0)`` less at ``a``; the mean course over
        the window centred here is the integral of both over it, divided by its width.
        """
        v = self._vg
        half_m = self._half_s * v
        c_now = self._c[-1]
        now = self._dist_m
        holding = seq.holding
        turns = seq.turns
        s_here = turns.starts_m[loc.managed_index] + loc.along_m if not holding else 0.0
        if self._bent <= self._start and (holding or turns.straight(s_here, s_here + v * self._reach_s)):
            # Nothing turns in any window (a straight leg, flown straight): every turn and
            # the mean course's offset are zero, exactly.
            self._avg_rad = self._turn_rad = self._here_rad = 0.0
            return
        theta = None
        th_here = i_here = 0.0
        if not holding:
            theta = turns.at
            th_here, i_here = theta(s_here)
        passed = self._passed
        # The window here, [-h, h]: its turn and the mean course over it.
        th_ahead, i_ahead = theta(s_here + half_m) if theta is not None else (th_here, i_here)
        c_behind, j_behind = passed(now - half_m)
        here = self._here_rad = th_ahead - th_here + c_now - c_behind
        self._avg_rad = 0.0
        if half_m > 0.0:
            self._avg_rad = ((i_ahead - i_here - half_m * th_here)
                             + (self._j[-1] - j_behind - half_m * c_now)) / (2.0 * half_m)
        # The entry and exit windows.
        turn_in = self._window(theta, s_here, th_here, now, c_now, v * self._in_lo_s, v * self._in_hi_s)
        turn_out = self._window(theta, s_here, th_here, now, c_now, v * self._out_lo_s, v * self._out_hi_s)
        if turn_in * turn_out >= 0.0 and abs(turn_out) > abs(turn_in):
            turn_in = turn_out  # the exit window's: fed forward as it is
        elif self._hold_excess != 0.0 and turn_in * here > 0.0:
            w = here / turn_in
            turn_in /= 1.0 + self._hold_excess * (1.0 if w > 1.0 else w)
        self._turn_rad = turn_in

    def _window(self, theta: Callable[[float], tuple[float, float]] | None, s_here: float,
                th_here: float, now: float, c_now: float, a_m: float, b_m: float) -> float:
        """The turn of the window from ``a_m`` to ``b_m`` metres (rad, clockwise): ahead on the
        path (``theta``; None: nothing ahead), behind in the course passed."""
        turn = 0.0
        if b_m > 0.0 and theta is not None:
            turn = theta(s_here + b_m)[0] - (th_here if a_m <= 0.0 else theta(s_here + a_m)[0])
        if a_m < 0.0:
            turn += (c_now if b_m >= 0.0 else self._passed(now + b_m)[0]) - self._passed(now + a_m)[0]
        return turn

    def _passed(self, x_m: float) -> tuple[float, float]:
        """The path's course at the aircraft's point when it had flown ``x_m`` (rad; before
        the first point kept, the course there; past the last, the last), linear between
        points, and its integral over the distance flown up to ``x_m`` (rad m, from the same
        origin as the points' running integrals)."""
        d, c, j, s = self._d, self._c, self._j, self._start
        if x_m <= d[s]:
            return c[s], j[s] - c[s] * (d[s] - x_m)
        last = len(d) - 1
        if x_m >= d[last]:
            return c[last], j[last] + c[last] * (x_m - d[last])
        # The first point at or past x: d[i - 1] < x <= d[i], s < i <= last.
        i = bisect_left(d, x_m, s + 1, last)
        da, ca = d[i - 1], c[i - 1]
        course = ca + (c[i] - ca) * (x_m - da) / (d[i] - da)
        return course, j[i - 1] + 0.5 * (ca + course) * (x_m - da)
