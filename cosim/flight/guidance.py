"""Path-following guidance: course and airspeed commands from the aircraft's ground track.

The follower flies the managed path of :mod:`cosim.flight.path_manager` (lines and fillet
arcs) with Beard & McLain's vector fields (*Small Unmanned Aircraft*, chapter 10):

- straight line: ``chi_c = chi_q - chi_inf * 2/pi * atan(k_path * e)``,
- orbit: ``chi_c = tangent + chi_inf * 2/pi * atan(k_orbit * (d - rho) / rho)``
  toward the circle,

(the orbit's pull capped at ``chi_inf`` like the line's) plus a curvature lead::

    chi_c = chi_field + atan(V_g * rate / g) * g * T / V_a,
    rate  = clip(course rate the path asks for just ahead, +-V_g / R_min)

A course-hold autopilot whose proportional course loop commands ``phi_c = K * e_chi``
(``K = V_a / (g * T)``, ``T`` the loop's time constant) needs a course error of
``phi / K`` to hold the bank ``phi = atan(V_g * rate / g)`` of a turn; the lead supplies it
from the path's curvature (averaged over a short preview window just ahead, which also
starts each turn by about the roll-in time before its tangent point) instead of from a
growing cross-track error. In gentle turns it is ``rate * T``. Set ``lead_s = T``
(``0`` gives the plain vector fields). The cap keeps it sane round corners tighter than
the aircraft can turn.

The same loop lags the field itself: closing on the path, the pull term turns the field's
course at ``(d pull / d e) * e_dot`` (``e_dot = V_g * sin(chi - chi_q)`` for a line), up to
2.9 rad/s at the line gains below, faster than the 1.6 rad/s course loop. A fraction
``field_lead`` of that rate is added to the lead's ``rate`` (before the cap), so the
aircraft starts to straighten out as the field does instead of crossing the line still
turning in. Only a fraction, because ``e_dot`` is measured: all of it would cancel the
field's damping.

The autopilot changes its bank command at no more than ``p`` (200 deg/s for the mav85):
rolling out of the bank limit takes 0.37 s, in which the course turns on by 15 deg. A
capture from a release 30-50 deg off the first leg rolls to the limit, and a course loop
that starts to roll out only when its error has shrunk overshoots the line by about as
much as the aircraft first deviated. So the follower estimates the bank ``phi`` from the
course rate and takes off its command the course still to be turned while rolling back to
the path's bank ``phi_p`` (the lead's) at the rate limit::

    chi_c -= g / (V_g * p) * sign(phi - phi_p) * (L(phi) - L(phi_p) - tan(phi_p) * (phi - phi_p)),
    L(phi) = -ln(cos(phi))

zero on the path, quadratic in the excess bank (negligible in gentle corrections), 15 deg
out of 74 deg. When homing on the end point (below) it is left out: the bearing to a
point swings into the turn as the aircraft closes, which a late roll-out matches.

Everything works on the *ground* track: the aircraft's measured course (``atan2(v_east,
v_north)``) and groundspeed. That is the wind-aware form: commands are ground courses (the
autopilot closes its loop on ground course, not heading), and the turn's bank follows from
the groundspeed (downwind the same bank gives less course rate, so more is asked).

On the last line, when less than ``home_s`` of ground travel is left, the aircraft steers
straight at the end point (usually a target), so that a line it has not captured yet (a
first leg that ignores the initial heading) does not make it pass beside the target.

Segments are switched by half-plane tests (a line is passed when the aircraft's
projection passes its end; an arc when its unwrapped angular progress passes its sweep,
which is the half-plane through the centre and the arc's end but safe for sweeps over
180 deg). A segment passed far off the path, segments passed in one step and a stall (no
progress along the path for ``stall_s``) are recorded as :class:`GuidanceIssue`; a stall
also ends the path, so the follower always terminates.

Courses are radians clockwise from north in the interface; commands are returned within
pi of the measured course so a controller may subtract them directly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

from cosim.flight.path_manager import GuidanceIssue, ManagedSegment, manage, managed_path
from cosim.planners.path import Arc, Path

Vec2 = tuple[float, float]

_TWO_PI = 2.0 * math.pi
_HALF_PI = 0.5 * math.pi
#: Standard gravity, m/s^2 (the bank of a coordinated turn; JSBSim's local value differs
#: by 0.3 %, far below what the lead needs).
G_MPS2 = 9.80665

#: Default gains: the mav85 and its autopilot (PI course loop kp = 2.26, ki = 0.60, 1.6 rad/s
#: crossover; 20 rad/s bank loop; 200 deg/s roll-rate and 74 deg bank limits;
#: ``aircraft/mav85/autopilot.yaml`` and ``envelope.yaml``) at 13.41 m/s, tuned in JSBSim on
#: squares filleted at 6.5, 8 and 9.5 m and the figure eight, guidance at 20-60 Hz. For
#: another aircraft take the first three from its autopilot with :func:`autopilot_gains`.
#: Lead, s: the course loop's time constant V/(g*kp) at cruise. A proportional course loop
#: needs a course error to hold a turn; the lead supplies it from the path's curvature
#: ahead instead of from a cross-track error.
LEAD_S = 0.62
#: The autopilot's course ki/kp, 1/s: its integral is compensated (see ``PathFollower``).
COURSE_KI_RATIO_PER_S = 0.267
#: The autopilot's bank limit (the envelope's), rad: for the compensation's anti-windup.
BANK_LIMIT_RAD = math.radians(74.0)
#: The autopilot's bank-command rate limit, rad/s (mav85: 200 deg/s): how fast it rolls out.
BANK_RATE_RPS = math.radians(200.0)
#: Approach angle far from a line (B&M recommend below 90 deg so the field points forward).
CHI_INF_RAD = math.radians(60.0)
#: Line field gain, 1/m (the approach bends over about 3 m). Stiffer lines ring after turns.
K_PATH_PER_M = 0.32
#: Orbit field gain (dimensionless): the approach bends over rho/k_orbit. Soft, because at
#: 6.5 m the aircraft banks 70 of its 74 deg and has little turn rate left to correct with.
K_ORBIT = 1.0
#: Preview: the lead uses the path's mean course rate over a window of ground travel centred
#: this far ahead, s. It starts each turn early by about the roll-in time (70 deg at
#: 200 deg/s is 0.35 s), which the lead itself cannot cover.
PREVIEW_S = 0.15
PREVIEW_WINDOW_S = 0.3
#: Time to go below which the last line is flown straight at its end point, s: about the
#: line field's convergence time (V*(2/pi)*chi_inf*k_path is about 2.9 rad/s) plus margin.
#: On s4 (first legs 52 deg off the initial course, 15 m long) it takes the misses from
#: 0.8 and 1.9 m to 0.5 and 0.1 m.
HOME_S = 1.2
#: Fraction of the field's own turn rate that the lead covers (dimensionless; 0 is B&M's
#: plain field). Closing on a line at the stiff K_PATH_PER_M, the pull term turns the field
#: at up to V * k_path * chi_inf * 2/pi = 2.9 rad/s, faster than the 1.6 rad/s course loop
#: follows, so the aircraft crosses the line still turning in. Measured in JSBSim with the
#: bank-rate limit holding from release (20-60 deg off a line): the crossing after the first
#: excursion falls from 0.22-0.35 of it to 0.08-0.24 at 0.3; the figure eight's worst
#: cross-track from 0.80 to 0.70 m, the loiter roll-in from 1.12 to 0.63 m. Above about 0.4
#: the small (20 deg) captures ring (0.52 of the excursion back over at 0.5, 1.44 at 1.0):
#: the cross-track rate it uses is the measured one, so leading all of it cancels the
#: field's damping.
FIELD_LEAD = 0.3
#: Sweep of the loiter circle, rad: a million turns, which is to say until replaced.
LOITER_SWEEP_RAD = 2.0e6 * math.pi
#: Progress along the path below this in ``stall_s`` counts as none, metres.
STALL_PROGRESS_M = 0.5
#: Passing a segment end farther than this from the path is an overshoot issue, metres.
MISS_TOL_M = 2.0


def wrap_pi(a: float) -> float:
    """``a`` wrapped to [-pi, pi), radians."""
    return (a + math.pi) % _TWO_PI - math.pi


@dataclass(frozen=True)
class GuidanceCommand:
    """What the guidance asks of the autopilot at one step.

    Attributes
    ----------
    course_cmd_rad : float
        Ground course to hold, radians clockwise from north, within pi of the measured
        course.
    airspeed_cmd_mps : float
        Airspeed to hold, m/s.
    xtrack_m : float
        Signed distance from the current segment, metres, positive right of the path.
    s_m : float
        Progress along the *input* path (the planner's arc length, as in ``target_s_m``),
        metres.
    segment : int
        Index of the input path segment being flown.
    done : bool
        The end of the path has been passed (or the follower gave up: see ``issues``).
    """

    course_cmd_rad: float
    airspeed_cmd_mps: float
    xtrack_m: float
    s_m: float
    segment: int
    done: bool


@dataclass(frozen=True)
class Orbit:
    """A loiter circle.

    Attributes
    ----------
    center_m : (float, float)
        Centre, metres.
    radius_m : float
        Radius, metres (at least the aircraft's minimum turn radius).
    direction : int
        +1 counter-clockwise (left turns), -1 clockwise (right turns), as
        :attr:`cosim.planners.path.Arc.direction`.
    """

    center_m: Vec2
    radius_m: float
    direction: int

    def __post_init__(self) -> None:
        if self.direction not in (1, -1):
            raise ValueError(f"orbit direction must be +1 or -1, got {self.direction!r}")
        if not self.radius_m > 0:
            raise ValueError(f"orbit radius must be positive, got {self.radius_m!r} m")

    @classmethod
    def tangent_to(cls, point_m: Vec2, course_rad: float, radius_m: float,
                   direction: int) -> "Orbit":
        """The circle through ``point_m`` that an aircraft on ``course_rad`` flies into.

        Parameters
        ----------
        point_m : (float, float)
            A point of the circle, metres.
        course_rad : float
            Course at that point, radians clockwise from north.
        radius_m : float
        direction : int
            +1 left (counter-clockwise), -1 right.
        """
        ux, uy = math.sin(course_rad), math.cos(course_rad)
        # The centre is on the inside of the turn: left of the course for a left orbit.
        return cls((point_m[0] - direction * radius_m * uy, point_m[1] + direction * radius_m * ux),
                   float(radius_m), direction)


def _orbit_correction(e_m: float, radius_m: float, k_orbit: float, chi_inf_rad: float) -> float:
    """The orbit field term, rad: toward the circle, 0 on it, up to ``chi_inf_rad`` far off.

    B&M let it reach 90 deg (straight at the centre); arriving square to a small circle then
    needs a 90 deg turn at the bank limit and the capture rings for several orbits, so the
    approach angle is capped like the line field's.
    """
    return -chi_inf_rad * (2.0 / math.pi) * math.atan(k_orbit * e_m / radius_m)


def _log_sec(phi_rad: float) -> float:
    """``L(phi) = -ln(cos(phi))``, the integral of ``tan`` from 0 to ``phi``: even, with slope
    ``tan(phi)`` (bank capped at 85 deg)."""
    return -math.log(math.cos(min(abs(phi_rad), 1.48)))


def _rollout_course_rad(bank_rad: float, bank_ref_rad: float, vg_mps: float,
                        bank_rate_rps: float) -> float:
    """Course the aircraft still turns, beyond the path's, while it rolls to the path's bank.

    Rolling from ``bank_rad`` to ``bank_ref_rad`` at the autopilot's bank-rate limit
    ``p`` takes ``|bank - bank_ref| / p``; the course rate ``g * tan(phi) / V_g`` meanwhile
    exceeds the one the path asks (``g * tan(bank_ref) / V_g``) by an integral of ``tan``:
    ``(g / (V_g p)) * (L(bank) - L(bank_ref) - tan(bank_ref) * (bank - bank_ref))`` with
    ``L = -ln cos``, signed like ``bank - bank_ref``. Zero when the bank is the path's; small
    (quadratic) for small excesses; 15 deg for the mav85 rolling out of 74 deg.
    """
    if bank_rate_rps <= 0.0 or vg_mps <= 0.0:
        return 0.0
    b = max(-1.48, min(1.48, bank_rad))
    r = max(-1.48, min(1.48, bank_ref_rad))
    # L is convex with slope tan: the gap below its tangent at the path's bank is the
    # integral of the excess course rate over the roll, times the rate limit.
    gap = _log_sec(b) - _log_sec(r) - math.tan(r) * (b - r)
    gap = math.copysign(gap, b - r)
    return G_MPS2 / (vg_mps * bank_rate_rps) * gap


def _lead_rad(rate_rps: float, vg_mps: float, va_mps: float, lead_s: float) -> float:
    """The course error a proportional course-to-bank loop needs to turn at ``rate_rps``.

    That is the bank of the turn, ``atan(V_g * rate / g)``, over the loop's gain
    ``V_a / (g * lead_s)``, where ``lead_s`` is the loop's time constant at airspeed ``V_a``
    (in gentle turns the error is ``rate * lead_s``). Using ``V_g`` makes it the wind-aware
    form: downwind the same bank gives less course rate, so more is needed.
    """
    return math.atan(vg_mps * rate_rps / G_MPS2) * G_MPS2 * lead_s / va_mps


def autopilot_gains(course_kp: float, course_ki: float, bank_limit_rad: float,
                    airspeed_mps: float, bank_rate_rps: float | None = None
                    ) -> dict[str, float]:
    """The follower's keywords that must match the autopilot's course loop.

    Parameters
    ----------
    course_kp : float
        Bank command per course error, rad/rad (``phi_c = kp * e + ki * int(e)``).
    course_ki : float
        Bank command per integrated course error, rad/(rad s).
    bank_limit_rad : float
        The autopilot's bank limit, radians.
    airspeed_mps : float
        The airspeed the follower commands (cruise), m/s.
    bank_rate_rps : float, optional
        The autopilot's bank-command rate limit, rad/s (``Gains.bank_rate_rps``); the
        follower's default (the mav85's) when omitted.

    Returns
    -------
    dict
        ``lead_s``, ``course_ki_ratio_per_s``, ``bank_limit_rad`` (and ``bank_rate_rps``
        when given), to pass to :class:`PathFollower` as keywords.
    """
    if not course_kp > 0:
        raise ValueError(f"course_kp must be positive, got {course_kp!r}")
    out = {"lead_s": airspeed_mps / (G_MPS2 * course_kp),
           "course_ki_ratio_per_s": course_ki / course_kp,
           "bank_limit_rad": float(bank_limit_rad)}
    if bank_rate_rps is not None:
        out["bank_rate_rps"] = float(bank_rate_rps)
    return out


class _IntegralCompensator:
    """A copy of the autopilot's course-error integral, taken off the commanded error.

    The autopilot banks ``kp * e + ki * int(e)``; commanding ``e = e_wanted - (ki/kp) * I``
    with ``I`` this copy of ``int(e)`` leaves it banking ``kp * e_wanted``: a proportional
    loop, which is what the lead assumes. Its anti-windup is copied too (no integration while
    the bank command sits on the limit and the error pushes it further).
    """

    __slots__ = ("ratio_per_s", "bank_limit_rad", "lead_s", "integral_rad_s", "last")

    def __init__(self, ratio_per_s: float, bank_limit_rad: float, lead_s: float) -> None:
        self.ratio_per_s = ratio_per_s
        self.bank_limit_rad = bank_limit_rad
        self.lead_s = lead_s
        self.integral_rad_s = 0.0
        #: The last command: time, course command, course error commanded.
        self.last: tuple[float, float, float] | None = None

    def command(self, t_s: float, course_rad: float, chi_c: float, airspeed_mps: float) -> float:
        """``chi_c`` less the autopilot's integral term, as a course command (rad)."""
        z = self.ratio_per_s
        if self.last is not None:
            t0, cmd0, e0 = self.last
            # The autopilot held cmd0 since t0 and integrated its error at every step: the
            # mean of the error then and now is close to what it added.
            e_mid = 0.5 * (e0 + wrap_pi(cmd0 - course_rad))
            kp = airspeed_mps / (G_MPS2 * self.lead_s)
            bank = kp * (e_mid + z * self.integral_rad_s)
            if not (abs(bank) >= 0.999 * self.bank_limit_rad and bank * e_mid > 0.0):
                self.integral_rad_s += e_mid * max(t_s - t0, 0.0)
        e_cmd = wrap_pi(chi_c - course_rad) - z * self.integral_rad_s
        cmd = course_rad + e_cmd
        self.last = (t_s, cmd, e_cmd)
        return cmd


def _compensator(ratio_per_s: float, bank_limit_rad: float, lead_s: float
                 ) -> _IntegralCompensator | None:
    if ratio_per_s < 0 or (ratio_per_s > 0 and lead_s <= 0):
        raise ValueError("course_ki_ratio_per_s must be >= 0, and needs lead_s > 0")
    return _IntegralCompensator(ratio_per_s, bank_limit_rad, lead_s) if ratio_per_s > 0 else None


class PathFollower:
    """Follow a planned path with vector-field guidance.

    Parameters
    ----------
    path : Path
        The planned path (lines and arcs, local frame, metres). Corners between lines are
        filleted at ``min_turn_radius_m`` where they fit (:func:`path_manager.manage`).
    airspeed_mps : float
        Airspeed command, m/s, wherever ``speeds_mps`` does not say otherwise.
    min_turn_radius_m : float
        The aircraft's smallest turn radius, metres.
    speeds_mps : sequence of float, optional
        Airspeed per segment of ``path`` (e.g. the combined planner's per-step speeds), m/s.
    chi_inf_rad : float
        Line approach angle far from the path, radians, in (0, pi/2].
    k_path_per_m : float
        Line field gain, 1/m.
    k_orbit : float
        Orbit field gain, dimensionless.
    lead_s : float
        Curvature lead, seconds: the course loop's time constant at ``airspeed_mps``
        (0 gives the plain vector fields).
    preview_s, preview_window_s : float
        Centre and width of the window ahead (seconds of ground travel) whose mean path
        course rate the lead uses: about half the roll-in time, so turns start early by
        what the roll takes.
    stall_s : float, optional
        No progress along the path for this long ends the path with a ``"stall"`` issue,
        seconds. Default: two go-arounds of the minimum turn circle at ``airspeed_mps``
        (recovering from a missed segment legitimately takes up to one).
    stall_progress_m : float
        Progress smaller than this does not count, metres.
    miss_tol_m : float
        Passing a segment end farther than this from the path records an overshoot, metres.
    home_s : float
        On the last line, once the end is less than this much ground travel away, the
        aircraft steers straight at the end point (usually a target), seconds; 0 disables
        it. The line field needs about a second to take out a cross-track error; with less
        time to go an uncaptured line would pass beside the target.
    course_ki_ratio_per_s : float
        The autopilot's course loop integral-to-proportional gain ratio ``ki/kp``, 1/s
        (0: do not compensate, for an autopilot without a course integrator). A PI course
        loop integrates the course error the lead asks for through every turn and banks the
        aircraft off the next line afterwards; with this set, the follower keeps a copy of
        that integral and takes it off the error it commands, so the loop acts as a
        proportional one for the guidance.
    bank_limit_rad : float
        The autopilot's bank limit, radians, for the copy's anti-windup (the autopilot
        stops integrating while its bank command is on the limit).
    field_lead : float
        Fraction of the field's own turn rate (its pull term's slope times the measured
        cross-track rate) added to the lead's course rate, dimensionless (0: B&M's plain
        field). Not while homing on the end point, whose bearing is flown instead of the
        line's field.
    bank_rate_rps : float
        The autopilot's bank-command rate limit, rad/s, for the roll-out anticipation
        (0 turns it off). The bank is estimated from the measured course rate; the course
        the aircraft will still turn while it rolls back to the path's bank at this rate
        is taken off the command, so that a capture ends on the field's course instead of
        overshooting it.

    Raises
    ------
    TypeError
        For any other keyword (a mistyped gain must not be ignored).
    ValueError
        For an empty path, non-positive speeds or radius, or a ``speeds_mps`` of the wrong
        length.
    """

    def __init__(self, path: Path, *, airspeed_mps: float, min_turn_radius_m: float,
                 speeds_mps: Sequence[float] | None = None, chi_inf_rad: float = CHI_INF_RAD,
                 k_path_per_m: float = K_PATH_PER_M, k_orbit: float = K_ORBIT,
                 lead_s: float = LEAD_S, preview_s: float = PREVIEW_S,
                 preview_window_s: float = PREVIEW_WINDOW_S, stall_s: float | None = None,
                 stall_progress_m: float = STALL_PROGRESS_M,
                 miss_tol_m: float = MISS_TOL_M, home_s: float = HOME_S,
                 course_ki_ratio_per_s: float = COURSE_KI_RATIO_PER_S,
                 bank_limit_rad: float = BANK_LIMIT_RAD,
                 bank_rate_rps: float = BANK_RATE_RPS,
                 field_lead: float = FIELD_LEAD) -> None:
        if bank_rate_rps < 0:
            raise ValueError(f"bank_rate_rps must be >= 0, got {bank_rate_rps!r}")
        self.bank_rate_rps = float(bank_rate_rps)
        #: The last measured course and its time, for the course-rate (bank) estimate.
        self._course_prev: tuple[float, float] | None = None
        self._bank_est_rad = 0.0
        if not airspeed_mps > 0:
            raise ValueError(f"airspeed_mps must be positive, got {airspeed_mps!r}")
        if not min_turn_radius_m > 0:
            raise ValueError(f"min_turn_radius_m must be positive, got {min_turn_radius_m!r}")
        if not 0 < chi_inf_rad <= _HALF_PI:
            raise ValueError(f"chi_inf_rad must be in (0, pi/2], got {chi_inf_rad!r}")
        if k_path_per_m <= 0 or k_orbit <= 0 or lead_s < 0:
            raise ValueError("k_path_per_m and k_orbit must be positive and lead_s >= 0")
        self.airspeed_mps = float(airspeed_mps)
        self.min_turn_radius_m = float(min_turn_radius_m)
        self.chi_inf_rad = float(chi_inf_rad)
        self.k_path_per_m = float(k_path_per_m)
        self.k_orbit = float(k_orbit)
        self.lead_s = float(lead_s)
        if not field_lead >= 0:
            raise ValueError(f"field_lead must be >= 0, got {field_lead!r}")
        self.field_lead = float(field_lead)
        if not preview_window_s > 0:
            raise ValueError(f"preview_window_s must be positive, got {preview_window_s!r}")
        self.preview_s = float(preview_s)
        self.preview_window_s = float(preview_window_s)
        self.stall_s = (2 * _TWO_PI * self.min_turn_radius_m / self.airspeed_mps
                        if stall_s is None else float(stall_s))
        self.stall_progress_m = float(stall_progress_m)
        self.miss_tol_m = float(miss_tol_m)
        self.home_s = float(home_s)
        self.course_ki_ratio_per_s = float(course_ki_ratio_per_s)
        self.bank_limit_rad = float(bank_limit_rad)
        self._comp = _compensator(self.course_ki_ratio_per_s, self.bank_limit_rad, self.lead_s)
        self._issues: list[GuidanceIssue] = []
        self._t_s = 0.0
        self._set_path(path, speeds_mps)

    # --- public ---------------------------------------------------------------------------

    @property
    def issues(self) -> tuple[GuidanceIssue, ...]:
        """Everything recorded so far (path geometry, overshoots, skips, stall), in order."""
        return tuple(self._issues)

    @property
    def done(self) -> bool:
        """The end of the path has been passed (or the follower gave up on it)."""
        return self._done

    def loiter(self, direction: int = 1, radius_m: float | None = None) -> Orbit:
        """Loiter mode: carry on past the end of the path round :meth:`loiter_orbit`.

        Best called before the end is reached (at once, say): the circle is then part of
        the path the lead previews, so the aircraft rolls into it like into a fillet
        instead of overshooting it. ``done`` still turns true at the end of the path; the
        commands then keep the aircraft on the circle until the path is replaced.

        Parameters
        ----------
        direction : int
            +1 left (counter-clockwise), -1 right.
        radius_m : float, optional
            Default: the minimum turn radius; it may not be smaller.

        Returns
        -------
        Orbit
            The circle.
        """
        orbit = self.loiter_orbit(direction, radius_m)
        if orbit.radius_m < self.min_turn_radius_m * (1 - 1e-6):
            raise ValueError(f"loiter radius {orbit.radius_m:.2f} m is below the minimum turn "
                             f"radius {self.min_turn_radius_m:.2f} m")
        last = self._segs[self._last_path]
        end = last.geometry.end_m
        start = math.atan2(end[1] - orbit.center_m[1], end[0] - orbit.center_m[0])
        arc = Arc(orbit.center_m, orbit.radius_m, start, direction * LOITER_SWEEP_RAD)
        n_src = len(self._path.segments) - 1
        del self._segs[self._last_path + 1:]
        del self._starts_m[self._last_path + 1:]
        self._starts_m.append(self._path_length_m())
        self._segs.append(ManagedSegment(arc, n_src, n_src, self._path_src_length_m, 1.0))
        if self._hold and self._i == self._last_path:
            # Already past the end and holding: start circling from here.
            self._hold = False
            self._i = self._last_path + 1
            self._entered = False
        return orbit

    @property
    def path(self) -> Path:
        """The path being followed, as given."""
        return self._path

    @property
    def managed_path(self) -> Path:
        """The path actually followed: ``path`` with its corners filleted (no loiter)."""
        return managed_path(self._segs[:self._last_path + 1])

    def replace_path(self, path: Path, speeds_mps: Sequence[float] | None = None) -> None:
        """Follow ``path`` from now on (replanning); issues so far are kept.

        The new path should start near the aircraft: the follower starts at its first
        segment and moves on past whatever is already behind the aircraft.
        """
        self._set_path(path, speeds_mps)

    def loiter_orbit(self, direction: int = 1, radius_m: float | None = None) -> Orbit:
        """The orbit an aircraft at the end of the path rolls straight into.

        Parameters
        ----------
        direction : int
            +1 left (counter-clockwise), -1 right.
        radius_m : float, optional
            Default: the minimum turn radius.
        """
        last = self._segs[self._last_path]
        end = last.geometry.end_m
        return Orbit.tangent_to(end, last.course_at(last.length_m),
                                self.min_turn_radius_m if radius_m is None else radius_m,
                                direction)

    def loiter_follower(self, direction: int = 1, radius_m: float | None = None
                        ) -> "OrbitFollower":
        """Loiter mode: an :class:`OrbitFollower` on :meth:`loiter_orbit`, same gains.

        It carries on this follower's copy of the autopilot's integral, which the
        autopilot keeps through the switch.
        """
        o = OrbitFollower(self.loiter_orbit(direction, radius_m),
                          airspeed_mps=self._speeds[-1] if self._speeds else self.airspeed_mps,
                          min_turn_radius_m=self.min_turn_radius_m, k_orbit=self.k_orbit,
                          lead_s=self.lead_s, chi_inf_rad=self.chi_inf_rad,
                          course_ki_ratio_per_s=self.course_ki_ratio_per_s,
                          bank_limit_rad=self.bank_limit_rad)
        o._comp = self._comp
        return o

    def update(self, t_s: float, x_m: float, y_m: float, course_rad: float,
               groundspeed_mps: float) -> GuidanceCommand:
        """The command for the aircraft at ``(x_m, y_m)`` flying ``course_rad``.

        Parameters
        ----------
        t_s : float
            Simulated time, seconds (non-decreasing).
        x_m, y_m : float
            Position, metres east and north.
        course_rad : float
            Ground course, radians clockwise from north.
        groundspeed_mps : float
            Groundspeed, m/s.
        """
        if self._course_prev is not None and t_s > self._course_prev[0]:
            # The bank, from the course rate of a coordinated turn (the follower is given no
            # attitude): one guidance step late, which the roll-out term (quadratic in the
            # bank's excess over the path's) tolerates.
            t0, c0 = self._course_prev
            self._bank_est_rad = math.atan(max(groundspeed_mps, 0.0)
                                           * wrap_pi(course_rad - c0) / (t_s - t0) / G_MPS2)
        self._course_prev = (t_s, course_rad)
        self._t_s = t_s
        segs = self._segs
        last = len(segs) - 1
        i = self._i
        seg = segs[i]
        along, e = self._locate(seg, x_m, y_m)
        if not self._hold:
            entered_now = False
            while along >= seg.length_m or seg.length_m == 0.0:
                if abs(e) > self.miss_tol_m:
                    self._issue(seg, "overshoot",
                                f"passed the end of segment {seg.src_b} {abs(e):.1f} m off the "
                                f"path", (x_m, y_m))
                elif entered_now:
                    self._issue(seg, "skipped",
                                f"segment {seg.src_b} was behind the aircraft when it got there",
                                (x_m, y_m))
                if i >= self._last_path:
                    self._done = True  # the end of the path is behind
                if i == last:
                    self._hold = True
                    break
                i += 1
                seg = segs[i]
                self._enter(seg, x_m, y_m)
                along, e = self._locate(seg, x_m, y_m)
                entered_now = True
            self._i = i
            if not self._hold:
                self._check_stall(t_s, i, seg, along, x_m, y_m)

        s_local = min(max(along, 0.0), seg.length_m)
        if self._hold:
            chi_c = seg.course_at(seg.length_m)
            if not seg.is_arc:
                chi_c += self._line_correction(e)
        else:
            vg = max(groundspeed_mps, 0.0)
            # The current segment's own field: its tangent where the aircraft is (an arc's
            # tangent at the aircraft's angle, even beyond the arc's ends) plus the pull
            # towards it.
            if seg.is_arc:
                chi_c = seg.course_at(along) + _orbit_correction(e, seg.radius_m, self.k_orbit,
                                                                 self.chi_inf_rad)
            else:
                chi_c = seg.course_rad + self._line_correction(e)
            # Plus the lead: the course error the autopilot needs for the course rate the
            # path asks for a little ahead (the mean over a preview window of ground
            # travel). The rate is capped at what a minimum-radius turn gives, because the
            # aircraft cannot turn faster, and an uncapped lead round a corner tighter than
            # that would point the field away from the path.
            va = self._airspeed_at(seg, s_local)
            cap = vg / self.min_turn_radius_m
            path_rate = 0.0
            if self.lead_s > 0.0 and vg > 0.0:
                half = 0.5 * self.preview_window_s
                turn = self._turn_ahead(i, along + vg * (self.preview_s - half),
                                        along + vg * (self.preview_s + half))
                path_rate = turn / (2.0 * half)
            homing = False
            if (i == self._last_path and not seg.is_arc
                    and seg.length_m - along < vg * self.home_s):
                # The end of the path is usually a target. Close to it, a line that has not
                # been captured (a first leg that ignores the initial heading, say) would be
                # passed beside the target: steer straight at the end instead, unless it is
                # behind. On the line the two commands agree, so the switch is seamless; the
                # path's lead stays, for a loiter circle after the end.
                ex, ey = seg.geometry.end_m
                bearing = math.atan2(ex - x_m, ey - y_m)
                if abs(wrap_pi(bearing - seg.course_rad)) < _HALF_PI:
                    chi_c = bearing
                    homing = True
            rate = path_rate
            if self.field_lead > 0.0 and self.lead_s > 0.0 and vg > 0.0 and not homing:
                # Part of the field's own turn rate: closing on the path, the pull term
                # turns the field's course at (d pull / d e) * e_dot, which a proportional
                # loop follows only with a course error of that rate times its time
                # constant, so it crosses the line still turning in and overshoots (a
                # release 48 deg off a line crossed back over by 1.3 m). Leading a fraction of
                # it (FIELD_LEAD) removes most of that lag; leading all of it cancels the
                # field's damping (e_dot is measured) and rings. Not when homing: the
                # line's field is then not what is flown.
                rate += self.field_lead * self._field_rate_rps(seg, e, x_m, y_m, course_rad,
                                                               vg)
            rate = max(-cap, min(cap, rate))
            if self.lead_s > 0.0 and vg > 0.0:
                chi_c += _lead_rad(rate, vg, va, self.lead_s)
            if self.bank_rate_rps > 0.0 and vg > 0.0 and not homing:
                # Roll-out anticipation: the autopilot can change the bank only at its rate
                # limit, so the aircraft keeps turning while it rolls out of a bank steeper
                # than the path's. Taking that course off the command makes the roll-out
                # start early enough to end on the field's course instead of overshooting
                # it (the capture from a release 33-48 deg off the first leg overshot the
                # line by as much as it first deviated). Not when homing on a point: its
                # bearing swings into the turn as the aircraft closes, which the plain
                # pursuit's late roll-out matches (s4's misses grow from 0.6 to 2 m
                # otherwise).
                bank_ref = math.atan(vg * rate / G_MPS2)
                chi_c -= _rollout_course_rad(self._bank_est_rad, bank_ref, vg,
                                             self.bank_rate_rps)
        if self._comp is not None:
            chi_c = self._comp.command(t_s, course_rad, chi_c, self._airspeed_at(seg, s_local))
        chi_c = course_rad + wrap_pi(chi_c - course_rad)
        return GuidanceCommand(chi_c, self._airspeed_at(seg, s_local), e,
                               seg.src_s0_m + seg.src_scale * s_local, seg.src_index(s_local),
                               self._done)

    # --- internals -----------------------------------------------------------------------

    def _set_path(self, path: Path, speeds_mps: Sequence[float] | None) -> None:
        if not path.segments:
            raise ValueError("cannot follow an empty path")
        if speeds_mps is not None:
            speeds = tuple(float(v) for v in speeds_mps)
            if len(speeds) != len(path.segments):
                raise ValueError(f"speeds_mps has {len(speeds)} values for "
                                 f"{len(path.segments)} path segments")
            if not all(v > 0 for v in speeds):
                raise ValueError("speeds_mps must all be positive")
            self._speeds: tuple[float, ...] | None = speeds
        else:
            self._speeds = None
        self._path = path
        self._path_src_length_m = path.length_m
        self._segs, geometry_issues = manage(path, self.min_turn_radius_m, self._t_s)
        self._issues.extend(geometry_issues)
        self._starts_m = [0.0] * len(self._segs)
        for k in range(1, len(self._segs)):
            self._starts_m[k] = self._starts_m[k - 1] + self._segs[k - 1].length_m
        self._i = 0
        #: Index of the path's last managed segment (a loiter circle may follow it).
        self._last_path = len(self._segs) - 1
        #: The end of the path is behind (GuidanceCommand.done) ...
        self._done = False
        #: ... and nothing is left to follow (no loiter, or a stall): hold the last course.
        self._hold = False
        self._theta_prev = 0.0
        self._progress_rad = 0.0
        self._entered = False
        self._best_s_m = -math.inf
        self._t_best_s = 0.0

    def _enter(self, seg: ManagedSegment, x_m: float, y_m: float) -> None:
        """Start the angular bookkeeping of an arc (first step on it)."""
        self._entered = True
        if seg.is_arc:
            th = math.atan2(y_m - seg.y0_m, x_m - seg.x0_m)
            self._theta_prev = th
            self._progress_rad = wrap_pi(seg.direction * (th - seg.start_angle_rad))

    def _locate(self, seg: ManagedSegment, x_m: float, y_m: float) -> tuple[float, float]:
        """Along-segment distance (unclamped) and signed cross-track (right +), metres."""
        if not self._entered:
            self._enter(seg, x_m, y_m)
        dx = x_m - seg.x0_m
        dy = y_m - seg.y0_m
        if not seg.is_arc:
            return dx * seg.ux + dy * seg.uy, dx * seg.uy - dy * seg.ux
        th = math.atan2(dy, dx)
        self._progress_rad += wrap_pi(seg.direction * (th - self._theta_prev))
        self._theta_prev = th
        # Left turns have the centre on the left: outside the circle is right of the path.
        return (self._progress_rad * seg.radius_m,
                seg.direction * (math.hypot(dx, dy) - seg.radius_m))

    def _airspeed_at(self, seg: ManagedSegment, s_m: float) -> float:
        if self._speeds is None:
            return self.airspeed_mps
        return self._speeds[seg.src_index(s_m)]

    def _turn_ahead(self, i: int, a_m: float, b_m: float) -> float:
        """Course change of the path (rad, clockwise) between ``a_m`` and ``b_m`` metres past
        the start of managed segment ``i``: its curvature integrated, so that it is exact for
        any turn and zero across a sharp corner (which has no curvature to lead)."""
        segs = self._segs
        n = len(segs)
        turn = 0.0
        if a_m < 0.0:
            # Before the segment's start (the aircraft has not reached it): extend it.
            turn += segs[i].course_rate_per_m * (min(b_m, 0.0) - a_m)
            a_m = 0.0
        while i < n and b_m > a_m:
            L = segs[i].length_m
            if a_m < L:
                turn += segs[i].course_rate_per_m * (min(b_m, L) - a_m)
            a_m -= L
            b_m -= L
            a_m = max(a_m, 0.0)
            i += 1
        return turn

    def _field_rate_rps(self, seg: ManagedSegment, e_m: float, x_m: float, y_m: float,
                        course_rad: float, vg_mps: float) -> float:
        """The rate at which the field's pull term turns as the aircraft closes on the path,
        rad/s (clockwise +): its slope in the cross-track times the cross-track rate."""
        if seg.is_arc:
            dx, dy = x_m - seg.x0_m, y_m - seg.y0_m
            d = math.hypot(dx, dy)
            if d <= 0.0:
                return 0.0
            e_dot = seg.direction * vg_mps * (dx * math.sin(course_rad)
                                              + dy * math.cos(course_rad)) / d
            k = self.k_orbit / seg.radius_m
        else:
            e_dot = vg_mps * math.sin(course_rad - seg.course_rad)
            k = self.k_path_per_m
        return -self.chi_inf_rad * (2.0 / math.pi) * k / (1.0 + (k * e_m) ** 2) * e_dot

    def _line_correction(self, e_m: float) -> float:
        return -self.chi_inf_rad * (2.0 / math.pi) * math.atan(self.k_path_per_m * e_m)

    def _check_stall(self, t_s: float, i: int, seg: ManagedSegment, along: float,
                     x_m: float, y_m: float) -> None:
        s = self._starts_m[i] + min(max(along, 0.0), seg.length_m)
        if s > self._best_s_m + self.stall_progress_m or self._best_s_m == -math.inf:
            self._best_s_m = s
            self._t_best_s = t_s
        elif t_s - self._t_best_s > self.stall_s:
            self._issue(seg, "stall",
                        f"no progress along the path for {t_s - self._t_best_s:.1f} s "
                        f"(at {s:.1f} m of {self._path_length_m():.1f} m "
                        f"of the filleted path); giving up", (x_m, y_m))
            self._done = True
            self._hold = True

    def _path_length_m(self) -> float:
        k = self._last_path
        return self._starts_m[k] + self._segs[k].length_m

    def _issue(self, seg: ManagedSegment, kind: str, detail: str, where: Vec2) -> None:
        self._issues.append(GuidanceIssue(self._t_s, seg.src_b, kind, detail,
                                          (float(where[0]), float(where[1]))))


class OrbitFollower:
    """Loiter on a circle (after the last target): same ``update`` as :class:`PathFollower`.

    Parameters
    ----------
    orbit : Orbit
    airspeed_mps : float
    min_turn_radius_m : float
        The orbit must be at least this wide (else ``ValueError``): a loiter the aircraft
        cannot fly would never settle.
    k_orbit, lead_s, chi_inf_rad, course_ki_ratio_per_s, bank_limit_rad : float
        As for :class:`PathFollower`.

    Notes
    -----
    ``done`` is never true; ``s_m`` is the distance flown around the circle since the start
    (angular progress times the radius), ``segment`` is 0.
    """

    def __init__(self, orbit: Orbit, *, airspeed_mps: float, min_turn_radius_m: float,
                 k_orbit: float = K_ORBIT, lead_s: float = LEAD_S,
                 chi_inf_rad: float = CHI_INF_RAD,
                 course_ki_ratio_per_s: float = COURSE_KI_RATIO_PER_S,
                 bank_limit_rad: float = BANK_LIMIT_RAD) -> None:
        if orbit.radius_m < min_turn_radius_m * (1 - 1e-6):
            raise ValueError(f"orbit radius {orbit.radius_m:.2f} m is below the minimum turn "
                             f"radius {min_turn_radius_m:.2f} m")
        if not airspeed_mps > 0 or k_orbit <= 0 or lead_s < 0:
            raise ValueError("airspeed_mps and k_orbit must be positive and lead_s >= 0")
        self.orbit = orbit
        self.airspeed_mps = float(airspeed_mps)
        self.k_orbit = float(k_orbit)
        self.lead_s = float(lead_s)
        self.chi_inf_rad = float(chi_inf_rad)
        self._comp = _compensator(float(course_ki_ratio_per_s), float(bank_limit_rad),
                                  self.lead_s)
        self._theta_prev: float | None = None
        self._progress_rad = 0.0

    @property
    def issues(self) -> tuple[GuidanceIssue, ...]:
        return ()

    @property
    def done(self) -> bool:
        return False

    def update(self, t_s: float, x_m: float, y_m: float, course_rad: float,
               groundspeed_mps: float) -> GuidanceCommand:
        """The command for the aircraft at ``(x_m, y_m)``; as :meth:`PathFollower.update`."""
        o = self.orbit
        dx, dy = x_m - o.center_m[0], y_m - o.center_m[1]
        th = math.atan2(dy, dx)
        if self._theta_prev is not None:
            self._progress_rad += wrap_pi(o.direction * (th - self._theta_prev))
        self._theta_prev = th
        e = o.direction * (math.hypot(dx, dy) - o.radius_m)
        vg = max(groundspeed_mps, 0.0)
        chi_c = (_HALF_PI - th - o.direction * _HALF_PI
                 + _orbit_correction(e, o.radius_m, self.k_orbit, self.chi_inf_rad)
                 + _lead_rad(-o.direction * vg / o.radius_m, vg, self.airspeed_mps,
                             self.lead_s))
        if self._comp is not None:
            chi_c = self._comp.command(t_s, course_rad, chi_c, self.airspeed_mps)
        chi_c = course_rad + wrap_pi(chi_c - course_rad)
        return GuidanceCommand(chi_c, self.airspeed_mps, e, self._progress_rad * o.radius_m, 0,
                               False)


__all__ = ["GuidanceCommand", "GuidanceIssue", "Orbit", "OrbitFollower", "PathFollower",
           "autopilot_gains", "wrap_pi"]
