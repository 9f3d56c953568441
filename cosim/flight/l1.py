"""The L1 follower: nonlinear path-following guidance after Park, Deyst & How (2004).

A reference point at distance ``L1`` ahead on the path (on the tangent line of the segment
flown, at the aircraft's point of it) gives the angle ``eta`` from the ground velocity to the
line of sight to it, and the lateral acceleration::

    a = K * V_g**2 / L1 * sin(eta) + V_g**2 * kappa,      K = 4 * zeta**2,
    L1 = period * zeta * V_g / pi

(Park's ``K = 2`` is ``zeta = 0.707``; the distance scales with the groundspeed so that the
linearised loop's period and damping are the same at every speed). ``kappa`` is the path's
curvature fed forward, averaged over a window of ground travel just ahead so that the bank of
each turn ramps in at about the roll rate and is there when the turn starts. The bank is
``phi = atan(a / g)``, clipped at the bank limit, and is commanded through the autopilot's
course loop (:func:`cosim.flight.course_loop.bank_to_course_cmd`): the course command is the
course to the L1 point for the heading loop plus the rest of the bank fed forward, which sum
to ``chi + phi / kp``.

Gains come from the aircraft's ``guidance.yaml`` (:mod:`cosim.flight.guidance_design`).
"""

from __future__ import annotations

import math

from cosim.flight.course_loop import G_MPS2, CourseLoop, bank_to_course_cmd, rollout_course_rad
from cosim.flight.guidance_gains import L1Gains
from cosim.flight.path_geometry import clamp
from cosim.flight.preview import PathPreview
from cosim.flight.sequencer import Location, SegmentSequencer

_PI = math.pi
_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi
_MIN_INTERCEPT_RAD = math.radians(5.0)


class L1Law:
    """The L1 lateral law (one per follower; it keeps no state of its own).

    Parameters
    ----------
    gains : L1Gains
        Period, damping and curvature preview.
    loop : CourseLoop
        The autopilot's course loop (bank limit, proportional gain).
    """

    def __init__(self, gains: L1Gains, loop: CourseLoop) -> None:
        self.gains = gains
        self.loop = loop
        self._k = 4.0 * gains.damping ** 2
        # The same products as l1_m and max_intercept_rad had per call, once per follower.
        self._l1_s = gains.period_s * gains.damping
        self._g_tan_limit = G_MPS2 * math.tan(loop.bank_limit_rad)
        self._window_s = gains.preview_window_s
        # Below this fraction of L1 off the line the intercept cap cannot bind: the cap is
        # never under _MIN_INTERCEPT_RAD (a hair less, for sin's rounding).
        self._uncapped = math.sin(_MIN_INTERCEPT_RAD) * (1.0 - 1e-9)
        #: The last update's time and period, s (the command is held for about a period).
        self._t_prev: float | None = None
        self._period_s = 0.0
        self._course_prev = 0.0
        self._bank_est_rad = 0.0
        self._preview = PathPreview(gains.preview_window_s, gains.preview_ahead_s,
                                    gains.preview_exit_s, hold_gain=gains.preview_hold_gain)

    def l1_m(self, groundspeed_mps: float) -> float:
        """The L1 distance at ``groundspeed_mps``, metres."""
        return self._l1_s * (1.0 if 1.0 > groundspeed_mps else groundspeed_mps) / math.pi

    def max_intercept_rad(self, groundspeed_mps: float) -> float:
        """The steepest intercept of a line the law commands, radians.

        Reaching the L1 circle (``|e| = L1``) on an intercept ``theta``, the aircraft still
        flies ``V sin(theta) * phi_max / p`` toward the line while it rolls in at the rate
        limit ``p`` to the bank limit ``phi_max`` (its course barely moves yet), then turns
        ``R (1 - cos(theta))`` onto it at ``R = V^2 / (g tan(phi_max))``. Their sum equal to L1
        gives ``theta``. A 90 deg intercept (the plain law beyond L1) needs more than L1 for
        any realistic roll rate: the mav85 (120 deg/s, 72 deg, L1 7.65 m at 13.41 m/s) gets
        46 deg, and from 8 m off at 90 deg it overshot the line by 8 m and never captured.
        """
        vg = 1.0 if 1.0 > groundspeed_mps else groundspeed_mps
        loop = self.loop
        p = loop.bank_rate_rps
        a = vg * loop.bank_limit_rad / p if p > 0.0 else 0.0
        r = vg * vg / self._g_tan_limit
        l1 = self.l1_m(vg)
        # a sin(theta) + r (1 - cos(theta)) = L1, i.e. hypot(a, r) sin(theta - atan2(r, a)) = L1 - r
        q = (l1 - r) / math.hypot(a, r)
        if q >= 1.0:
            return _HALF_PI
        theta = math.atan2(r, a) + math.asin(q if q > -1.0 else -1.0)
        # No root (a slow roll, a large circle): the shallowest intercept that still closes.
        return clamp(theta, _MIN_INTERCEPT_RAD, _HALF_PI)

    def course_cmd(self, t_s: float, seq: SegmentSequencer, loc: Location, course_rad: float,
                   groundspeed_mps: float, airspeed_mps: float) -> float:
        """Course command (rad) before the integral compensation."""
        # Conditionals, not the builtin max and min: this runs per UAV per guidance tick.
        # (clamp, wrap_pi and l1_m written out: about 25 small calls per tick were a sixth
        # of the follower's time in the loop.)
        vg = 0.0 if 0.0 > groundspeed_mps else groundspeed_mps
        t_prev = self._t_prev
        if t_prev is not None and t_s > t_prev:
            self._period_s = t_s - t_prev
            # The bank, from the course rate of a coordinated turn (the follower is given no
            # attitude).
            rate = ((course_rad - self._course_prev + _PI) % _TWO_PI - _PI) / self._period_s
            self._bank_est_rad = math.atan(vg * rate / G_MPS2)
        self._t_prev, self._course_prev = t_s, course_rad
        seg = loc.segment
        l1 = self._l1_s * (1.0 if 1.0 > vg else vg) / _PI
        e = loc.xtrack_m
        chi_t = seg.course_at(loc.along_m) if seg.is_arc else seg.course_rad
        # The course the preview makes the aircraft fly here, not the path's tangent: the
        # feedback corrects what the feed-forward does not explain (:mod:`cosim.flight.preview`).
        chi_t, turn, turn_here = self._preview.update(t_s, seq, loc, chi_t, vg)
        # The L1 point on the tangent line, at no more than the intercept angle the aircraft
        # can still turn out of (far off the line, or |e| >= L1 where there is no L1 point).
        q = e / l1
        q = q if q < 1.0 else 1.0
        e_c = (q if q > -1.0 else -1.0) * l1
        e_abs = abs(e_c)
        if e_abs > self._uncapped * l1:
            e_max = l1 * math.sin(self.max_intercept_rad(vg))
            e_c = math.copysign(e_max if e_max < e_abs else e_abs, e)
        chi_l1 = chi_t - math.atan2(e_c, math.sqrt(l1 * l1 - e_c * e_c))
        accel_path = accel_here = 0.0
        if vg > 0.0:
            w = self._window_s
            accel_path = vg * turn / w  # V * (course rate asked)
            accel_here = vg * turn_here / w
        # The course the aircraft will still turn while it rolls back at the rate limit to
        # the bank that flying the preview gives here: the L1 angle is taken from there, so
        # that a capture rolls out in time instead of crossing the path still turning in. The
        # bank of the preview's own command leads the aircraft's by the turn's delay, which
        # the preview already allows for; measured from it, an arc's exit counted the
        # aircraft's lag twice, rolled out early and left it under-turned outside the leg.
        ahead = rollout_course_rad(self._bank_est_rad, math.atan(accel_here / G_MPS2), vg,
                                   self.loop.bank_rate_rps)
        eta = (chi_l1 - course_rad - ahead + _PI) % _TWO_PI - _PI
        eta = eta if eta < _HALF_PI else _HALF_PI
        eta = eta if eta > -_HALF_PI else -_HALF_PI
        accel = self._k * vg * vg / l1 * math.sin(eta) + accel_path
        lim = self.loop.bank_limit_rad
        bank = math.atan(accel / G_MPS2)
        bank = bank if bank < lim else lim
        bank = bank if bank > -lim else -lim
        return bank_to_course_cmd(self.loop, course_rad, bank, vg, self._period_s)
