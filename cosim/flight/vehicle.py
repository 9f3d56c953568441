"""One UAV flown in JSBSim under the cosim autopilot: the sim loop's view of an aircraft.

The autopilot's loops run inside JSBSim (:mod:`cosim.flight.autopilot`), so
:meth:`Vehicle.step` only writes three command nodes and calls ``FGFDMExec.run()`` ``n``
times. The aircraft starts without JSBSim's trim: from the cruise trim of ``autopilot.yaml``
(angle of attack, elevator, throttle), its airframe frozen while the propeller spins up, then
released with the autopilot engaged.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import NamedTuple

from cosim.errors import FlightError
from cosim.flight.autopilot import Gains, load_gains
from cosim.flight.envelope import Envelope, load_envelope
from cosim.flight.jsbsim_adapter import M_PER_FT, JSBSimAdapter
from cosim.flight.trim import SETTLE_STEPS
from cosim.geo import LocalFrame
from cosim.scenario.model import Origin
from cosim.scenario.wind import Wind

_TWO_PI = 2.0 * math.pi
_new_tuple = tuple.__new__

#: Divergence limits: bank, pitch, altitude error (m) and airspeed as a fraction of the
#: envelope's slowest steady speed (which is flown at 75 % of the stall incidence, so 0.8 of
#: it is about the 1 g stall speed).
DIVERGE_BANK_RAD = math.radians(85.0)
DIVERGE_PITCH_RAD = math.radians(60.0)
DIVERGE_ALT_ERR_M = 30.0
DIVERGE_SPEED_FRACTION = 0.8


class FlightDiverged(FlightError):
    """The flight model left its envelope (NaN, stall, overbank, altitude lost).

    Attributes
    ----------
    reason : str
        What happened, for the sim loop's ``diverged`` status.
    """

    def __init__(self, reason: str) -> None:
        self.reason = reason
        super().__init__(reason)


class AircraftState(NamedTuple):
    """The aircraft at one instant (SI units, local frame x east, y north).

    ``altitude_m`` is above ``origin.ground_m``; ``vx_mps``/``vy_mps`` are the ground velocity
    east/north; ``course_rad`` and ``heading_rad`` are clockwise from north in [0, 2*pi).

    An immutable named tuple rather than a frozen dataclass: one is built per UAV per tick,
    and a frozen dataclass of 16 fields costs about four times as much to build (each field
    set through ``object.__setattr__``), a tenth of the loop's Python time.
    """

    t_s: float
    x_m: float
    y_m: float
    altitude_m: float
    lat_deg: float
    lon_deg: float
    airspeed_mps: float
    groundspeed_mps: float
    vx_mps: float
    vy_mps: float
    course_rad: float
    heading_rad: float
    bank_rad: float
    pitch_rad: float
    load_factor: float
    throttle: float


class Vehicle:
    """A UAV in JSBSim with its autopilot engaged.

    Parameters
    ----------
    aircraft_dir : Path
        The model folder ``aircraft/<name>`` (with ``autopilot.yaml`` and ``envelope.yaml``).
    origin : Origin
        Geodetic anchor of the local frame.
    position_m : tuple of float
        Start position (x east, y north), metres.
    altitude_m : float
        Start altitude above ``origin.ground_m``, metres.
    course_rad : float
        Start ground course, radians clockwise from north.
    airspeed_mps : float
        Start airspeed, m/s.
    rate_hz : float, optional
        JSBSim step rate; default the rate the autopilot was designed for.
    wind : Wind, optional
        Steady wind, gusts (started at their times) and turbulence.
    gains : Gains, optional
        Autopilot gains; default ``autopilot.yaml`` of the folder.
    envelope : Envelope, optional
        Flight envelope; default ``envelope.yaml`` of the folder. The bank limit of the
        autopilot is the envelope's.

    Raises
    ------
    FlightError
        If the model, its gains or its envelope cannot be loaded.
    """

    def __init__(self, aircraft_dir: Path, *, origin: Origin, position_m: tuple,
                 altitude_m: float, course_rad: float, airspeed_mps: float,
                 rate_hz: float | None = None, wind: Wind | None = None,
                 gains: Gains | None = None, envelope: Envelope | None = None) -> None:
        aircraft_dir = Path(aircraft_dir)
        self.gains: Gains = gains if gains is not None else load_gains(aircraft_dir)
        self.envelope: Envelope = envelope if envelope is not None else load_envelope(aircraft_dir)
        rate = float(rate_hz if rate_hz is not None else self.envelope.rate_hz)
        if not rate > 0:
            raise FlightError(f"rate_hz must be > 0, got {rate_hz}")
        self.dt_s = 1.0 / rate
        self.origin = origin
        self.wind = wind
        self._frame = LocalFrame(origin.lat_deg, origin.lon_deg, origin.ground_m)
        self._to_east_north = self._frame.to_east_north
        self._fdm = fdm = JSBSimAdapter(aircraft_dir, self.dt_s)
        fdm.set_property("ap/enabled", 0.0)
        g = self.gains
        for prop, value in g.properties().items():
            fdm.set_property(prop, value)
        fdm.set_property("ap/bank_limit_rad", self.envelope.bank_limit_rad)
        if wind is not None:
            fdm.set_wind(wind.east_mps, wind.north_mps, wind.down_mps,
                         wind.turbulence_w20_mps, wind.seed)

        x, y = float(position_m[0]), float(position_m[1])
        lat, lon, _ = self._frame.to_geodetic(x, y, altitude_m)
        h_sl = origin.ground_m + altitude_m
        heading = _heading_for_course(course_rad, airspeed_mps, wind)
        alpha = _trim_alpha(g, airspeed_mps)
        fdm.initialise(lat_deg=lat, lon_deg=lon, h_sl_m=h_sl, heading_rad=heading,
                       airspeed_mps=airspeed_mps, alpha_rad=alpha, terrain_m=origin.ground_m)
        # Spin the propeller up at the trim throttle with the airframe held still, so the
        # release does not start with a sag in thrust.
        dv = airspeed_mps - g.trim_airspeed_mps
        fdm.set("elevator_cmd", (g.elevator_trim_rad + g.elevator_per_mps * dv)
                / g.elevator_max_rad)
        fdm.set("throttle_cmd", _trim_throttle(g, airspeed_mps))
        fdm.freeze(True)
        for _ in range(SETTLE_STEPS - 1):
            fdm.run()
        self._course_cmd = fdm.raw_node("ap/course-cmd-rad").set_raw
        self._speed_cmd = fdm.raw_node("ap/airspeed-cmd-mps").set_raw
        self._h_cmd = fdm.raw_node("ap/h-cmd-m").set_raw
        self._course_cmd(course_rad)
        self._speed_cmd(airspeed_mps)
        self._h_cmd(h_sl)
        fdm.set_property("ap/enabled", 1.0)
        # One frame with the autopilot engaged on the current state while still frozen:
        # JSBSim's actuators take their first input as their output, so engaging on the first
        # real command would let the bank jump past its rate limit at release.
        fdm.run()
        fdm.freeze(False)

        self._t0 = fdm.get("t_s")
        self._run = fdm.fdm.run
        n = fdm.node
        self._t = n("t_s").get_raw
        self._lat = n("lat_rad").get_raw
        self._lon = n("lon_rad").get_raw
        self._h = n("h_sl_m").get_raw
        # Raw getters (feet per second): one multiplication here instead of a call per read.
        self._vt = n("airspeed_mps").get_raw
        self._vn = n("v_north_mps").get_raw
        self._ve = n("v_east_mps").get_raw
        self._psi = n("heading_rad").get_raw
        self._phi = n("phi_rad").get_raw
        self._theta = n("theta_rad").get_raw
        self._nz = n("n_z").get_raw
        self._thr = n("throttle_pos").get_raw
        self._min_speed = DIVERGE_SPEED_FRACTION * self.envelope.min_speed_mps
        # Plain floats for the per-step arithmetic (no attribute chains in the hot path).
        self._v_min = self.envelope.min_speed_mps
        self._v_max = self.envelope.max_speed_mps
        self._ground_m = origin.ground_m
        # Altitude divergence is judged against the smallest error since the command last
        # changed, so that a commanded climb is not mistaken for a loss of altitude.
        self._h_cmd_last = h_sl
        self._v_cmd_last = float(airspeed_mps)
        self._h_err_ref = 0.0
        self._closed = False
        #: Gusts still to start, in time order.
        self._gusts = list(wind.gusts) if wind is not None else []
        self._state = self._read()

    # ---------------------------------------------------------------------------------
    def step(self, course_cmd_rad: float, airspeed_cmd_mps: float, altitude_cmd_m: float,
             n: int = 1) -> None:
        """Advance ``n`` JSBSim steps holding the commands.

        Parameters
        ----------
        course_cmd_rad : float
            Ground course command, radians clockwise from north.
        airspeed_cmd_mps : float
            Airspeed command, m/s (clipped to the envelope's speed range).
        altitude_cmd_m : float
            Altitude command above ``origin.ground_m``, metres.
        n : int
            Number of steps of :attr:`dt_s`.

        Raises
        ------
        FlightDiverged
            On NaN, airspeed below 80 % of the slowest steady speed (about the stall), bank
            beyond 85 deg, pitch beyond 60 deg, or an altitude error 30 m larger than the
            smallest since the altitude command last changed.
        """
        if self._closed:
            raise FlightError("step() on a closed Vehicle")
        self._course_cmd(course_cmd_rad)
        v = self._v_min if self._v_min > airspeed_cmd_mps else airspeed_cmd_mps
        v = self._v_max if self._v_max < v else v  # min(max()) without the builtins
        if v != self._v_cmd_last:  # (JSBSim keeps a command until it is set again)
            self._v_cmd_last = v
            self._speed_cmd(v)
        h_cmd = self._ground_m + altitude_cmd_m
        if h_cmd != self._h_cmd_last:
            self._h_cmd_last = h_cmd
            self._h_err_ref = abs(self._h() - h_cmd)
            self._h_cmd(h_cmd)
        run = self._run
        gusts = self._gusts
        if gusts and gusts[0].start_s < self._t() - self._t0 + (n + 0.5) * self.dt_s:
            # A gust starts within these steps: start it at its own step, not at the tick's.
            for _ in range(n):
                while gusts and gusts[0].start_s <= self._t() - self._t0 + 0.5 * self.dt_s:
                    g = gusts.pop(0)
                    self._fdm.start_gust(g.east_mps, g.north_mps, g.down_mps, rise_s=g.rise_s,
                                         hold_s=g.hold_s, fall_s=g.fall_s)
                run()
        else:
            for _ in range(n):
                run()
        # The state is read once per step() (the divergence checks and the next tick's
        # guidance both use it), not once for the checks and again for state().
        self._state = st = self._read()
        self._check(st, h_cmd)

    def _check(self, st: AircraftState, h_cmd: float) -> None:
        vt, phi, theta = st.airspeed_mps, st.bank_rad, st.pitch_rad
        h = st.altitude_m + self._ground_m
        # A finite sum means every term is finite (a NaN or an infinity makes the sum so).
        if not math.isfinite(vt + phi + theta + h):
            raise FlightDiverged("NaN in the flight model state")
        if vt < self._min_speed:
            raise FlightDiverged(f"airspeed {vt:.1f} m/s below the stall margin "
                                 f"({self._min_speed:.1f} m/s)")
        if abs(phi) > DIVERGE_BANK_RAD:
            raise FlightDiverged(f"bank {math.degrees(phi):.0f} deg beyond 85 deg")
        if abs(theta) > DIVERGE_PITCH_RAD:
            raise FlightDiverged(f"pitch {math.degrees(theta):.0f} deg beyond 60 deg")
        err = abs(h - h_cmd)
        if err < self._h_err_ref:
            self._h_err_ref = err
        elif err > self._h_err_ref + DIVERGE_ALT_ERR_M:
            raise FlightDiverged(f"altitude {h - h_cmd:+.1f} m from the command")

    def state(self) -> AircraftState:
        """The state after the last :meth:`step` (or at release); never NaN once
        :meth:`step` returned, as it raises first."""
        return self._state

    def _read(self) -> AircraftState:
        """Read the state from JSBSim: each property once."""
        lat = self._lat()
        lon = self._lon()
        h = self._h()
        x, y = self._to_east_north(lat, lon, h)
        vn = self._vn() * M_PER_FT
        ve = self._ve() * M_PER_FT
        # tuple.__new__ directly: the named tuple's generated __new__ is one more Python call.
        return _new_tuple(AircraftState, (
            self._t() - self._t0, x, y, h - self._ground_m, math.degrees(lat), math.degrees(lon),
            self._vt() * M_PER_FT, math.hypot(vn, ve), ve, vn, math.atan2(ve, vn) % _TWO_PI,
            self._psi() % _TWO_PI, self._phi(), self._theta(), self._nz(), self._thr()))

    @property
    def adapter(self) -> JSBSimAdapter:
        """The JSBSim adapter (for tests and tools that read extra properties)."""
        return self._fdm

    def close(self) -> None:
        """Release JSBSim."""
        if not self._closed:
            self._closed = True
            self._fdm.close()


def _heading_for_course(course_rad: float, airspeed_mps: float, wind: Wind | None) -> float:
    """Heading whose air velocity plus the wind points along ``course_rad``."""
    if wind is None or airspeed_mps <= 0:
        return course_rad % _TWO_PI
    # Crosswind: wind component to the right of the course.
    cross = wind.east_mps * math.cos(course_rad) - wind.north_mps * math.sin(course_rad)
    s = max(-1.0, min(1.0, -cross / airspeed_mps))
    return (course_rad + math.asin(s)) % _TWO_PI


def _trim_alpha(g: Gains, airspeed_mps: float) -> float:
    # Lift ~ V^2 (alpha - alpha_0) at constant weight.
    a0 = g.alpha_zero_lift_rad
    return a0 + (g.alpha_trim_rad - a0) * (g.trim_airspeed_mps / airspeed_mps) ** 2


def _trim_throttle(g: Gains, airspeed_mps: float) -> float:
    return min(1.0, max(0.0, g.throttle_trim
                        + g.throttle_per_mps * (airspeed_mps - g.trim_airspeed_mps)))
