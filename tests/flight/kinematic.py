"""A kinematic coordinated-turn aircraft for fast guidance tests (no JSBSim).

Constant airspeed; a proportional course-hold loop commands bank
``phi_c = (V * k_course / g) * course_error``, clipped at the bank limit, like the project's
autopilot (B&M's course loop; in gentle turns ``course_rate = k_course * course_error``); the
bank follows its command with a first-order lag; the heading turns at ``g * tan(phi) / V``
and the ground velocity is the air velocity plus the wind. The course rate is therefore
limited to ``g * tan(bank_max) / V``. The loop closes on the *ground* course, as the
guidance expects.

The default numbers mimic the mav85 and its autopilot design (``aircraft/mav85/
design_spec.yaml``): 13.41 m/s, the autopilot's 75 deg bank limit (a 5.0 m circle at this
speed, so 6.5 m turns leave about 30 % margin in turn rate), a 0.05 s bank lag (the bank
loop's 20 rad/s) and a 1.6 1/s course loop (its crossover). The autopilot's course
integrator is off by default (``k_course_i_per_s2`` turns it on, with the autopilot's
conditional-integration anti-windup): it is what the guidance's integral compensation is
tested against.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

G_MPS2 = 9.80665

#: Guidance gains for this aircraft (the lead and approach angle are the defaults, which
#: match its course loop). The defaults of :mod:`cosim.flight.guidance` are tuned in JSBSim,
#: whose autopilot also has a course integrator (compensated by default; this loop has
#: none) and a roll-rate limit: they start turns earlier and pull harder towards lines
#: (1.2 m here). A pure proportional loop does best with a short preview and a soft line
#: field (0.2 m). The soft field converges at V * k_path * chi_inf * 2/pi = 0.72 rad/s,
#: well inside the 1.6 1/s course loop, so there is little of its turn rate to lead: the
#: field lead (``field_lead``, for the stiff JSBSim field) is off here, where it only
#: delays the capture on the square (to 33.9 m, past the first fillet's start at 33.5 m).
GAINS = {"preview_s": 0.05, "preview_window_s": 0.2, "k_path_per_m": 0.08, "k_orbit": 3.0,
         "course_ki_ratio_per_s": 0.0, "field_lead": 0.0}


@dataclass
class KinematicUav:
    """State and parameters; ``heading_rad`` and courses clockwise from north."""

    x_m: float
    y_m: float
    heading_rad: float
    airspeed_mps: float = 13.41
    bank_max_rad: float = math.radians(75.0)
    tau_bank_s: float = 0.05
    k_course_per_s: float = 1.6
    wind_mps: tuple[float, float] = (0.0, 0.0)
    k_course_i_per_s2: float = 0.0
    bank_rad: float = 0.0
    t_s: float = 0.0
    course_integral_rad_s: float = 0.0

    @property
    def velocity_mps(self) -> tuple[float, float]:
        v = self.airspeed_mps
        return (v * math.sin(self.heading_rad) + self.wind_mps[0],
                v * math.cos(self.heading_rad) + self.wind_mps[1])

    @property
    def course_rad(self) -> float:
        vx, vy = self.velocity_mps
        return math.atan2(vx, vy)

    @property
    def groundspeed_mps(self) -> float:
        return math.hypot(*self.velocity_mps)

    @property
    def min_turn_radius_m(self) -> float:
        """Still-air radius at the bank limit, metres."""
        return self.airspeed_mps ** 2 / (G_MPS2 * math.tan(self.bank_max_rad))

    def step(self, course_cmd_rad: float, dt_s: float, airspeed_cmd_mps: float | None = None
             ) -> None:
        """Advance ``dt_s`` seconds holding ``course_cmd_rad`` (and the airspeed, if given)."""
        if airspeed_cmd_mps is not None:
            self.airspeed_mps = airspeed_cmd_mps
        v = self.airspeed_mps
        err = (course_cmd_rad - self.course_rad + math.pi) % (2 * math.pi) - math.pi
        kp = v * self.k_course_per_s / G_MPS2
        raw = kp * err + v * self.k_course_i_per_s2 / G_MPS2 * self.course_integral_rad_s
        # Conditional integration, as the autopilot's: not while the bank command is on its
        # limit and the error pushes it further.
        if not (abs(raw) >= self.bank_max_rad and raw * err > 0):
            self.course_integral_rad_s += err * dt_s
        bank_cmd = max(-self.bank_max_rad, min(self.bank_max_rad, raw))
        # Exact first-order response over the step.
        self.bank_rad = bank_cmd + (self.bank_rad - bank_cmd) * math.exp(-dt_s / self.tau_bank_s)
        self.heading_rad += G_MPS2 * math.tan(self.bank_rad) / v * dt_s
        vx, vy = self.velocity_mps
        self.x_m += vx * dt_s
        self.y_m += vy * dt_s
        self.t_s += dt_s


@dataclass(frozen=True)
class TrackPoint:
    """One guidance step of a kinematic flight (position after the step's command)."""

    t_s: float
    x_m: float
    y_m: float
    course_rad: float
    course_cmd_rad: float
    airspeed_cmd_mps: float
    xtrack_m: float
    s_m: float
    segment: int


def fly(follower, uav: KinematicUav, *, t_max_s: float, guidance_hz: float = 50.0,
        substeps: int = 4) -> tuple[list[TrackPoint], object]:
    """Fly ``uav`` with ``follower`` until ``done`` or ``t_max_s``.

    The aircraft integrates ``substeps`` times per guidance step (200 Hz by default), the
    way the co-simulation runs JSBSim faster than the guidance. Returns the track and the
    last command.
    """
    dt = 1.0 / guidance_hz
    track: list[TrackPoint] = []
    cmd = None
    while uav.t_s < t_max_s:
        cmd = follower.update(uav.t_s, uav.x_m, uav.y_m, uav.course_rad, uav.groundspeed_mps)
        if cmd.done:
            break
        for _ in range(substeps):
            uav.step(cmd.course_cmd_rad, dt / substeps, cmd.airspeed_cmd_mps)
        track.append(TrackPoint(uav.t_s, uav.x_m, uav.y_m, uav.course_rad, cmd.course_cmd_rad,
                                cmd.airspeed_cmd_mps, cmd.xtrack_m, cmd.s_m, cmd.segment))
    return track, cmd


def xtrack_after_capture(points, path, capture_m: float = 0.2,
                         capture_course_rad: float = math.radians(10.0)) -> tuple[float, int]:
    """Max distance of flown ``points`` (x, y, course) from ``path`` after capture.

    Capture is the first point within ``capture_m`` of the path with its course within
    ``capture_course_rad`` of the path's there: crossing the path at an angle is not being on
    it. Distances are to the path as a shapely line, independent of any follower.

    Returns
    -------
    max_m : float
    index : int
        Index of the capture point.
    """
    from shapely.geometry import Point

    line = path.linestring(0.05)
    d = [line.distance(Point(x, y)) for x, y, _ in points]
    for k, (x, y, chi) in enumerate(points):
        if d[k] < capture_m:
            s = line.project(Point(x, y))
            a = line.interpolate(max(s - 0.05, 0.0))
            b = line.interpolate(min(s + 0.05, line.length))
            path_course = math.atan2(b.x - a.x, b.y - a.y)
            if abs((chi - path_course + math.pi) % (2 * math.pi) - math.pi) < capture_course_rad:
                return max(d[k:]), k
    raise AssertionError("never captured the path")
