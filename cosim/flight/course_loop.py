"""What the followers know of the autopilot's course loop, and how they command it.

The autopilot (:mod:`cosim.flight.autopilot`) banks ``phi_c = kp * e + ki * int(e)`` on the
course error ``e = chi_c - chi`` (clipped at the bank limit, then rate limited). Its only
lateral input is the course command ``chi_c``. A follower that wants a bank ``phi`` at once
commands ``chi_c = chi + phi / kp`` (the bank fed forward through the loop's proportional
path); between guidance ticks the loop, closed at the JSBSim rate on the measured course,
corrects against that command. The integral would wind up on every such offset and bank the
aircraft off the next line, so :class:`IntegralCompensator` keeps a copy of it and takes it
off the commanded error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from cosim.physics import G_MPS2  # the followers import it from here

_PI = math.pi
_TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class CourseLoop:
    """The autopilot's course loop, as the followers see it.

    Attributes
    ----------
    course_kp : float
        Bank command per course error, rad/rad.
    course_ki : float
        Bank command per integrated course error, rad/(rad s).
    bank_limit_rad : float
        Bank limit, radians.
    bank_rate_rps : float
        Bank-command rate limit, rad/s.
    """

    course_kp: float
    course_ki: float
    bank_limit_rad: float
    bank_rate_rps: float

    def __post_init__(self) -> None:
        if not self.course_kp > 0 or self.course_ki < 0:
            raise ValueError(f"course_kp must be positive and course_ki >= 0, got "
                             f"{self.course_kp!r}, {self.course_ki!r}")
        if not 0 < self.bank_limit_rad < 0.5 * math.pi or self.bank_rate_rps < 0:
            raise ValueError("bank_limit_rad must be in (0, pi/2) and bank_rate_rps >= 0")


class IntegralCompensator:
    """A copy of the autopilot's course-error integral, taken off the commanded error.

    The autopilot banks ``kp * e + ki * int(e)``; commanding ``e = e_wanted - (ki/kp) * I``
    with ``I`` this copy of ``int(e)`` leaves it banking ``kp * e_wanted``. Its anti-windup is
    copied too (no integration while the bank command sits on the limit and the error pushes
    it further).
    """

    __slots__ = ("loop", "integral_rad_s", "last", "_z")

    def __init__(self, loop: CourseLoop) -> None:
        self.loop = loop
        self._z = loop.course_ki / loop.course_kp
        self.integral_rad_s = 0.0
        #: The last command: time, course command, course error commanded.
        self.last: tuple[float, float, float] | None = None

    def command(self, t_s: float, course_rad: float, chi_c: float) -> float:
        """``chi_c`` less the autopilot's integral term, as a course command (rad), within pi
        of ``course_rad``."""
        # (wrap_pi written out, ``(a + pi) % tau - pi``: this runs per UAV per guidance tick.)
        z = self._z
        last = self.last
        if z > 0.0 and last is not None:
            t0, cmd0, e0 = last
            # The autopilot held cmd0 since t0 and integrated its error at every step: the
            # mean of the error then and now is close to what it added.
            e_mid = 0.5 * (e0 + ((cmd0 - course_rad + _PI) % _TWO_PI - _PI))
            loop = self.loop
            bank = loop.course_kp * (e_mid + z * self.integral_rad_s)
            if not (abs(bank) >= 0.999 * loop.bank_limit_rad and bank * e_mid > 0.0):
                dt = t_s - t0
                self.integral_rad_s += e_mid * (0.0 if 0.0 > dt else dt)
        e_cmd = ((chi_c - course_rad + _PI) % _TWO_PI - _PI) - z * self.integral_rad_s
        cmd = course_rad + ((e_cmd + _PI) % _TWO_PI - _PI)
        self.last = (t_s, cmd, e_cmd)
        return cmd


def bank_to_course_cmd(loop: CourseLoop, course_rad: float, bank_rad: float,
                       groundspeed_mps: float, hold_s: float) -> float:
    """The course command whose proportional path banks ``bank_rad`` on average over the
    ``hold_s`` it is held, radians.

    The loop closes on the measured course at the JSBSim rate, so while the command is held
    the aircraft turns and the loop's error shrinks: at 70 deg of bank the mav85 turns
    0.06 rad in a 25 ms guidance period, 8 deg of bank by its end. The command therefore
    leads by the course the commanded bank turns in half the period.
    """
    rate = G_MPS2 * math.tan(bank_rad) / (1.0 if 1.0 > groundspeed_mps else groundspeed_mps)
    return course_rad + bank_rad / loop.course_kp + 0.5 * rate * hold_s


def _log_sec(phi_rad: float) -> float:
    """``L(phi) = -ln(cos(phi))``, the integral of ``tan`` from 0 to ``phi`` (bank capped at
    85 deg)."""
    a = abs(phi_rad)
    return -math.log(math.cos(1.48 if 1.48 < a else a))


def rollout_course_rad(bank_rad: float, bank_ref_rad: float, vg_mps: float,
                       bank_rate_rps: float) -> float:
    """Course the aircraft still turns, beyond the path's, while it rolls to the path's bank
    ``bank_ref_rad`` from ``bank_rad`` at the rate limit ``bank_rate_rps``, radians (signed
    like ``bank - bank_ref``; zero when the bank is the path's)."""
    if bank_rate_rps <= 0.0 or vg_mps <= 0.0:
        return 0.0
    b = bank_rad if bank_rad < 1.48 else 1.48  # (clamp written out: per UAV per tick)
    b = b if b > -1.48 else -1.48
    r = bank_ref_rad if bank_ref_rad < 1.48 else 1.48
    r = r if r > -1.48 else -1.48
    # L is convex with slope tan: the gap below its tangent at the path's bank is the
    # integral of the excess course rate over the roll, times the rate limit. (On a leg the
    # path's bank is 0, where L and its slope are 0: the gap is L(b), the same float; b is
    # already within 1.48, so L(b) is -ln(cos(b)).)
    gap = -math.log(math.cos(b if b >= 0.0 else -b))
    if r != 0.0:
        gap = gap - _log_sec(r) - math.tan(r) * (b - r)
    return G_MPS2 / (vg_mps * bank_rate_rps) * math.copysign(gap, b - r)
