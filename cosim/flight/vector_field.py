"""The vector-field follower (Beard & McLain, *Small Unmanned Aircraft*, chapter 10).

- straight line: ``chi_c = chi_q - chi_inf * 2/pi * atan(k_path * e)``,
- orbit: ``chi_c = tangent + chi_inf * 2/pi * atan(k_orbit * (d - rho) / rho)``
  toward the circle,

(the orbit's pull capped at ``chi_inf`` like the line's) plus a curvature lead::

    chi_c = chi_field + atan(V_g * rate / g) * g * T / V_a,
    rate  = clip(course rate the path asks for just ahead, +-V_g / R)

A proportional course loop (``phi_c = kp * e_chi``, ``T = V_a / (g kp)`` its time constant)
needs a course error of ``phi / kp`` to hold the bank of a turn; the lead supplies it from the
path's curvature (averaged over a short preview window just ahead) instead of from a growing
cross-track error.

The same loop lags the field itself: closing on the path, the pull term turns the field's
course at ``(d pull / d e) * e_dot``, faster than the course loop follows. A fraction
``FIELD_LEAD`` of that rate is added to the lead's ``rate`` (before the cap). Only a fraction,
because ``e_dot`` is measured: all of it would cancel the field's damping.

The autopilot changes its bank command at no more than its rate limit ``p``, so the follower
estimates the bank from the course rate and takes off its command the course still to be
turned while rolling back to the path's bank at the rate limit::

    chi_c -= g / (V_g * p) * sign(phi - phi_p) * (L(phi) - L(phi_p) - tan(phi_p) * (phi - phi_p)),
    L(phi) = -ln(cos(phi))

Everything is on the ground track (wind-aware: commands are ground courses).

Designed (:meth:`VectorFieldLaw.designed`, what :func:`cosim.flight.guidance.make_law` builds
from the aircraft's ``guidance.yaml``), the field takes its shape from the L1 follower's
design: the approach angle ``chi_inf`` is the steepest intercept the aircraft can turn out of
within L1 (:meth:`cosim.flight.l1.L1Law.max_intercept_rad`, where L1 caps its own), and the
field bends over L1 (``k = 1 / L1`` per metre, line and orbit alike), the distance that
turning out of ``chi_inf`` takes. Linearised about a line through the proportional course
loop (``phi_c = kp (chi_c - chi)``, ``e'' = g phi``, the field lead ``c`` adding ``c K V / g``
of ``e'``), the loop is ``s^2 + (g kp / V + c K V) s + g kp K`` with ``K = chi_inf 2/pi k``;
``c`` gives it L1's damping ``zeta``::

    c = (2 zeta sqrt(g kp K) - g kp / V) / (K V)

(mav85 at 13.41 m/s: ``chi_inf`` 47 deg, ``k`` 0.13 /m, ``c`` 0.39). The module's constants
are the field as first tuned by hand in JSBSim on the mav85 (squares filleted at 6.5, 8 and
9.5 m and the figure eight, guidance at 20-60 Hz, on the first autopilot): a bare
:class:`VectorFieldLaw`'s defaults, kept for comparison. The L1 follower is the default.
"""

from __future__ import annotations

import math

from cosim.flight.course_loop import G_MPS2, CourseLoop, rollout_course_rad
from cosim.flight.guidance_gains import L1Gains
from cosim.flight.l1 import L1Law
from cosim.flight.path_geometry import ManagedSegment, wrap_pi
from cosim.flight.preview import PathPreview
from cosim.flight.sequencer import Location, SegmentSequencer

#: Approach angle far from a line (B&M recommend below 90 deg so the field points forward).
CHI_INF_RAD = math.radians(60.0)
#: Line field gain, 1/m (the approach bends over about 3 m). Tuned on the mav85.
K_PATH_PER_M = 0.32
#: Orbit field gain (dimensionless): the approach bends over rho/k_orbit. Soft, because at
#: 6.5 m the mav85 banks 70 of its 74 deg and has little turn rate left to correct with.
K_ORBIT = 1.0
#: Preview: the lead uses the path's mean course rate over a window of ground travel centred
#: this far ahead, s. Defaults only, tuned on the first mav85 autopilot (200 deg/s, about half
#: its 0.35 s roll-in); :func:`cosim.flight.guidance.make_law` passes the aircraft's designed
#: preview (``guidance.yaml``) instead: at the retuned 120 deg/s these overshot the first
#: corner of the filleted square by 2.4 m.
PREVIEW_S = 0.15
PREVIEW_WINDOW_S = 0.3
#: Fraction of the field's own turn rate that the lead covers (0 is B&M's plain field).
#: Measured in JSBSim (mav85): captures 20-60 deg off a line cross back over by 0.08-0.24 of
#: the first excursion at 0.3 (0.22-0.35 at 0); above about 0.4 small captures ring.
FIELD_LEAD = 0.3


def lead_rad(rate_rps: float, vg_mps: float, course_kp: float) -> float:
    """The course error a proportional course loop of gain ``course_kp`` (rad bank per rad)
    needs to turn at ``rate_rps``: the turn's bank over the gain (in gentle turns
    ``rate * T`` with ``T = V / (g kp)`` the loop's time constant)."""
    return math.atan(vg_mps * rate_rps / G_MPS2) / course_kp


class VectorFieldLaw:
    """B&M's vector fields with curvature lead, field lead and roll-out anticipation.

    Parameters
    ----------
    loop : CourseLoop
        The autopilot's course loop.
    turn_radius_m : float
        The plan's turn radius: the lead's course rate is capped at ``V_g / turn_radius_m``.
    design : L1Law, optional
        The L1 law the field is designed from (see the module); then ``chi_inf_rad``,
        ``k_path_per_m``, ``k_orbit`` and ``field_lead`` are not used.
    """

    def __init__(self, loop: CourseLoop, turn_radius_m: float, *,
                 chi_inf_rad: float = CHI_INF_RAD, k_path_per_m: float = K_PATH_PER_M,
                 k_orbit: float = K_ORBIT, preview_s: float = PREVIEW_S,
                 preview_window_s: float = PREVIEW_WINDOW_S,
                 field_lead: float = FIELD_LEAD, preview_exit_s: float | None = None,
                 design: L1Law | None = None) -> None:
        if not 0 < chi_inf_rad <= 0.5 * math.pi:
            raise ValueError(f"chi_inf_rad must be in (0, pi/2], got {chi_inf_rad!r}")
        if k_path_per_m <= 0 or k_orbit <= 0 or preview_window_s <= 0 or field_lead < 0:
            raise ValueError("k_path_per_m, k_orbit and preview_window_s must be positive, "
                             "field_lead >= 0")
        self.loop = loop
        self.turn_radius_m = float(turn_radius_m)
        self.chi_inf_rad = float(chi_inf_rad)
        self.k_path_per_m = float(k_path_per_m)
        self.k_orbit = float(k_orbit)
        self.preview_s = float(preview_s)
        #: The exit's preview centre (:class:`cosim.flight.preview.PathPreview`).
        self.preview_exit_s = self.preview_s if preview_exit_s is None else float(preview_exit_s)
        self.preview_window_s = float(preview_window_s)
        self.field_lead = float(field_lead)
        self.design = design
        self._course_prev: tuple[float, float] | None = None
        self._bank_est_rad = 0.0
        self._preview = PathPreview(self.preview_window_s, self.preview_s, self.preview_exit_s)

    @classmethod
    def designed(cls, loop: CourseLoop, turn_radius_m: float, gains: L1Gains) -> VectorFieldLaw:
        """The field designed from the L1 follower's ``gains`` (see the module), with its
        curvature preview."""
        return cls(loop, turn_radius_m, preview_s=gains.preview_ahead_s,
                   preview_window_s=gains.preview_window_s, preview_exit_s=gains.preview_exit_s,
                   design=L1Law(gains, loop))

    def field(self, vg_mps: float, seg: ManagedSegment) -> tuple[float, float, float]:
        """``(chi_inf rad, k 1/m, field lead)`` of the field on ``seg`` at ``vg_mps``."""
        d = self.design
        if d is None:
            k = self.k_orbit / seg.radius_m if seg.is_arc else self.k_path_per_m
            return self.chi_inf_rad, k, self.field_lead
        v = max(vg_mps, 1.0)
        chi_inf = d.max_intercept_rad(v)
        k = 1.0 / d.l1_m(v)
        kp = self.loop.course_kp
        gain = chi_inf * (2.0 / math.pi) * k
        w_n = math.sqrt(G_MPS2 * kp * gain)
        lead = (2.0 * d.gains.damping * w_n - G_MPS2 * kp / v) / (gain * v)
        return chi_inf, k, max(lead, 0.0)

    def course_cmd(self, t_s: float, seq: SegmentSequencer, loc: Location, course_rad: float,
                   groundspeed_mps: float, airspeed_mps: float) -> float:
        """Course command (rad) before the integral compensation."""
        vg = max(groundspeed_mps, 0.0)
        self._estimate_bank(t_s, course_rad, vg)
        seg, e = loc.segment, loc.xtrack_m
        chi_p = seg.course_at(loc.along_m) if seg.is_arc else seg.course_rad
        # The field about the course the preview makes the aircraft fly (as L1's feedback).
        chi_p, turn, turn_here = self._preview.update(t_s, seq, loc, chi_p, vg)
        chi_inf, k, lead = self.field(vg, seg)
        chi_c = chi_p + _pull(e, chi_inf, k)
        if vg <= 0.0:
            return chi_c
        w = self.preview_window_s
        field_rate = lead * _field_rate_rps(seg, e, course_rad, vg, loc, chi_inf, k)
        cap = vg / self.turn_radius_m
        rate = max(-cap, min(cap, turn / w + field_rate))
        chi_c += lead_rad(rate, vg, self.loop.course_kp)
        # Rolled out toward the bank that flying the preview gives here, not toward the
        # preview's lead command (as L1: :meth:`cosim.flight.l1.L1Law.course_cmd`).
        here = max(-cap, min(cap, turn_here / w + field_rate))
        bank_ref = math.atan(vg * here / G_MPS2)
        return chi_c - rollout_course_rad(self._bank_est_rad, bank_ref, vg,
                                          self.loop.bank_rate_rps)

    def _estimate_bank(self, t_s: float, course_rad: float, vg: float) -> None:
        # The bank, from the course rate of a coordinated turn (the follower is given no
        # attitude): one guidance step late, which the roll-out term tolerates.
        if self._course_prev is not None and t_s > self._course_prev[0]:
            t0, c0 = self._course_prev
            self._bank_est_rad = math.atan(vg * wrap_pi(course_rad - c0) / (t_s - t0) / G_MPS2)
        self._course_prev = (t_s, course_rad)



def _pull(e_m: float, chi_inf_rad: float, k_per_m: float) -> float:
    """The field's pull toward the path, rad."""
    return -chi_inf_rad * (2.0 / math.pi) * math.atan(k_per_m * e_m)


def _field_rate_rps(seg: ManagedSegment, e_m: float, course_rad: float, vg_mps: float,
                    loc: Location, chi_inf_rad: float, k_per_m: float) -> float:
    """Rate at which the pull term turns as the aircraft closes on the path, rad/s."""
    chi_t = seg.course_at(loc.along_m) if seg.is_arc else seg.course_rad
    # The cross-track rate: the velocity off the tangent (outward for left turns on arcs).
    e_dot = vg_mps * math.sin(course_rad - chi_t)
    return -chi_inf_rad * (2.0 / math.pi) * k_per_m / (1.0 + (k_per_m * e_m) ** 2) * e_dot
