"""The one bridge to JSBSim: feet, slugs, pounds and degrees stop here.

Everything else in :mod:`cosim.flight` speaks SI units (metres, m/s, radians, newtons). This
module wraps :class:`jsbsim.FGFDMExec`, hands out property nodes (a node read costs far less
than ``fdm['name']``), converts units and sets the wind.

JSBSim loads ``ROOT/aircraft/<name>/<name>.xml``; an aircraft folder of cosim is
self-contained: engines and propellers in ``<folder>/Engines/``, systems (the generated
autopilot) in ``<folder>/Systems/``, both of which JSBSim searches next to the model.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import jsbsim

from cosim.errors import FlightError

#: Metres per international foot.
M_PER_FT = 0.3048
#: Newtons per pound-force.
N_PER_LBF = 4.4482216152605
#: Kilograms per slug.
KG_PER_SLUG = 14.593902937

#: JSBSim's integrator properties; 0 selects "no integration" (state frozen).
INTEGRATORS = ("simulation/integrator/rate/rotational",
                "simulation/integrator/rate/translational",
                "simulation/integrator/position/rotational",
                "simulation/integrator/position/translational")

#: Turbulence models of JSBSim's atmosphere/turb-type: 3 = MIL-F-8785C (Dryden).
_TURB_MILSPEC = 3


class _QuietLogger(jsbsim.FGLogger):
    """Keeps JSBSim's console chatter out of cosim's stdout; remembers errors for messages."""

    def __init__(self) -> None:
        super().__init__()
        self.errors: list[str] = []
        self._level = jsbsim.LogLevel.INFO

    def set_level(self, level: jsbsim.LogLevel) -> None:
        self._level = level

    def file_location(self, filename: str, line: int) -> None:
        if self._level >= jsbsim.LogLevel.ERROR:
            self.errors.append(f"{filename}:{line}: ")

    def message(self, message: str) -> None:
        if self._level >= jsbsim.LogLevel.ERROR:
            self.errors.append(message)

    def format(self, format: jsbsim.LogFormat) -> None:  # noqa: A002 - JSBSim's signature
        pass

    def flush(self) -> None:
        pass


_LOGGER = _QuietLogger()


def _quiet() -> None:
    # The logger lives in thread-local storage, so each thread (e.g. a dask worker) sets it.
    jsbsim.set_logger(_LOGGER)


class Node:
    """A JSBSim property node with SI scaling: ``value = raw * scale``.

    Parameters
    ----------
    node : jsbsim.FGPropertyNode
        The raw property node.
    scale : float
        SI units per JSBSim unit (e.g. :data:`M_PER_FT` for a ``-ft`` property).
    """

    __slots__ = ("_node", "_scale", "get_raw", "set_raw")

    def __init__(self, node: jsbsim.FGPropertyNode, scale: float = 1.0) -> None:
        self._node = node
        self._scale = scale
        self.get_raw = node.get_double_value
        self.set_raw = node.set_double_value

    def get(self) -> float:
        """The value in SI units."""
        return self.get_raw() * self._scale

    def set(self, value: float) -> None:
        """Set the value from SI units."""
        self.set_raw(value / self._scale)


#: SI name -> (JSBSim property, SI units per JSBSim unit).
SI_PROPERTIES: dict[str, tuple[str, float]] = {
    "t_s": ("simulation/sim-time-sec", 1.0),
    "lat_rad": ("position/lat-geod-rad", 1.0),
    "lon_rad": ("position/long-gc-rad", 1.0),
    "h_sl_m": ("position/h-sl-meters", 1.0),
    "airspeed_mps": ("velocities/vt-fps", M_PER_FT),
    "v_north_mps": ("velocities/v-north-fps", M_PER_FT),
    "v_east_mps": ("velocities/v-east-fps", M_PER_FT),
    "v_down_mps": ("velocities/v-down-fps", M_PER_FT),
    "u_mps": ("velocities/u-fps", M_PER_FT),
    "v_mps": ("velocities/v-fps", M_PER_FT),
    "w_mps": ("velocities/w-fps", M_PER_FT),
    "udot_mps2": ("accelerations/udot-ft_sec2", M_PER_FT),
    "vdot_mps2": ("accelerations/vdot-ft_sec2", M_PER_FT),
    "wdot_mps2": ("accelerations/wdot-ft_sec2", M_PER_FT),
    "pdot_rps2": ("accelerations/pdot-rad_sec2", 1.0),
    "qdot_rps2": ("accelerations/qdot-rad_sec2", 1.0),
    "rdot_rps2": ("accelerations/rdot-rad_sec2", 1.0),
    "gravity_mps2": ("accelerations/gravity-ft_sec2", M_PER_FT),
    "course_rad": ("flight-path/psi-gt-rad", 1.0),
    "gamma_rad": ("flight-path/gamma-rad", 1.0),
    "heading_rad": ("attitude/psi-rad", 1.0),
    "phi_rad": ("attitude/phi-rad", 1.0),
    "theta_rad": ("attitude/theta-rad", 1.0),
    "alpha_rad": ("aero/alpha-rad", 1.0),
    "beta_rad": ("aero/beta-rad", 1.0),
    "p_rps": ("velocities/p-rad_sec", 1.0),
    "q_rps": ("velocities/q-rad_sec", 1.0),
    "r_rps": ("velocities/r-rad_sec", 1.0),
    "n_z": ("accelerations/Nz", 1.0),
    "qbar_pa": ("aero/qbar-psf", N_PER_LBF / M_PER_FT ** 2),
    "rho_kgm3": ("atmosphere/rho-slugs_ft3", KG_PER_SLUG / M_PER_FT ** 3),
    "mass_kg": ("inertia/mass-slugs", KG_PER_SLUG),
    "wing_area_m2": ("metrics/Sw-sqft", M_PER_FT ** 2),
    "span_m": ("metrics/bw-ft", M_PER_FT),
    "chord_m": ("metrics/cbarw-ft", M_PER_FT),
    "thrust_n": ("propulsion/engine/thrust-lbs", N_PER_LBF),
    "prop_rpm": ("propulsion/engine/propeller-rpm", 1.0),
    "motor_current_a": ("propulsion/engine/current-amperes", 1.0),
    "throttle_cmd": ("fcs/throttle-cmd-norm", 1.0),
    "throttle_pos": ("fcs/throttle-pos-norm", 1.0),
    "elevator_cmd": ("fcs/elevator-cmd-norm", 1.0),
    "aileron_cmd": ("fcs/aileron-cmd-norm", 1.0),
    "rudder_cmd": ("fcs/rudder-cmd-norm", 1.0),
    "elevator_rad": ("fcs/elevator-pos-rad", 1.0),
    "aileron_rad": ("fcs/aileron-pos-rad", 1.0),
    "rudder_rad": ("fcs/rudder-pos-rad", 1.0),
    "wind_north_mps": ("atmosphere/wind-north-fps", M_PER_FT),
    "wind_east_mps": ("atmosphere/wind-east-fps", M_PER_FT),
    "wind_down_mps": ("atmosphere/wind-down-fps", M_PER_FT),
    # Steady wind plus gust plus turbulence: the air the airframe flies in.
    "total_wind_north_mps": ("atmosphere/total-wind-north-fps", M_PER_FT),
    "total_wind_east_mps": ("atmosphere/total-wind-east-fps", M_PER_FT),
    "total_wind_down_mps": ("atmosphere/total-wind-down-fps", M_PER_FT),
}


def _body_to_ned(phi: float, theta: float, psi: float) -> list[list[float]]:
    """Direction cosines from body axes to north-east-down (3-2-1 Euler angles)."""
    cf, sf, ct, st, cp, sp = (math.cos(phi), math.sin(phi), math.cos(theta), math.sin(theta),
                              math.cos(psi), math.sin(psi))
    return [[ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
            [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
            [-st, sf * ct, cf * ct]]


class JSBSimAdapter:
    """One JSBSim aircraft, in SI units.

    Parameters
    ----------
    aircraft_dir : Path
        The folder ``.../aircraft/<name>`` holding ``<name>.xml``.
    dt_s : float
        Integration step, seconds.

    Raises
    ------
    FlightError
        If the folder or the model cannot be loaded.
    """

    def __init__(self, aircraft_dir: Path, dt_s: float) -> None:
        aircraft_dir = Path(aircraft_dir).resolve()
        name = aircraft_dir.name
        if not (aircraft_dir / f"{name}.xml").is_file():
            raise FlightError(f"{aircraft_dir}: no {name}.xml")
        _quiet()
        _LOGGER.errors.clear()
        root = aircraft_dir.parent.parent
        self.fdm = jsbsim.FGFDMExec(str(root))
        self.fdm.set_debug_level(0)
        # Before loading: JSBSim's components (servo lags, PID integrators) take their time
        # step from the executive when they are built, and keep it.
        self.fdm.set_dt(float(dt_s))
        try:
            ok = self.fdm.load_model_with_paths(
                name, str(aircraft_dir.parent), str(aircraft_dir / "Engines"),
                str(aircraft_dir / "Systems"))
        except jsbsim.BaseError as exc:
            raise FlightError(f"{aircraft_dir}: JSBSim cannot load the model: {_one_line(str(exc))}") from exc
        if not ok:
            detail = _one_line("".join(_LOGGER.errors)) or "load_model failed"
            raise FlightError(f"{aircraft_dir}: JSBSim cannot load the model: {detail}")
        self.name = name
        self.aircraft_dir = aircraft_dir
        self.dt_s = float(dt_s)
        self.fdm.set_dt(self.dt_s)
        self._pm = self.fdm.get_property_manager()
        self._nodes: dict[str, Node] = {}
        self._frozen: dict[str, float] = {}
        self._frozen_lon = 0.0
        self.run = self.fdm.run

    # -- properties ---------------------------------------------------------------------
    def node(self, si_name: str) -> Node:
        """A node by its SI name (a key of :data:`SI_PROPERTIES`)."""
        n = self._nodes.get(si_name)
        if n is None:
            prop, scale = SI_PROPERTIES[si_name]
            n = self.raw_node(prop, scale)
            self._nodes[si_name] = n
        return n

    def raw_node(self, prop: str, scale: float = 1.0, create: bool = False) -> Node:
        """A node by JSBSim property name; ``scale`` converts to SI (SI = raw * scale)."""
        raw = self._pm.get_node(prop, create)
        if raw is None:
            raise FlightError(f"{self.aircraft_dir}: JSBSim has no property {prop}")
        return Node(raw, scale)

    def get(self, si_name: str) -> float:
        """Read one value in SI units (slow path: for set-up and tests)."""
        return self.node(si_name).get()

    def set(self, si_name: str, value: float) -> None:
        """Write one value in SI units (slow path: for set-up and tests)."""
        self.node(si_name).set(value)

    def set_property(self, prop: str, value: float) -> None:
        """Write an existing dimensionless or already-SI JSBSim property (e.g. ``ap/...``).

        Raises
        ------
        FlightError
            If the property does not exist (JSBSim would silently create it).
        """
        self.raw_node(prop).set_raw(float(value))

    def get_property(self, prop: str) -> float:
        """Read a dimensionless or already-SI JSBSim property."""
        return float(self.fdm.get_property_value(prop))

    # -- initial conditions -------------------------------------------------------------
    def initialise(self, *, lat_deg: float, lon_deg: float, h_sl_m: float, heading_rad: float,
                   airspeed_mps: float, alpha_rad: float = 0.0, beta_rad: float = 0.0,
                   phi_rad: float = 0.0, theta_rad: float | None = None,
                   gamma_rad: float = 0.0,
                   pqr_rps: tuple[float, float, float] = (0.0, 0.0, 0.0),
                   terrain_m: float = 0.0) -> None:
        """Set the initial conditions from SI values and run JSBSim's IC (no trim).

        The air-relative velocity is ``airspeed_mps`` at ``alpha_rad``/``beta_rad``; the wind
        already set (:meth:`set_wind`) is added to it, so the aircraft starts at that
        airspeed whatever the wind. ``theta_rad`` defaults to ``gamma + alpha*cos(phi)``
        (exact wings level, a close first guess when banked).
        """
        f = self.fdm
        theta = gamma_rad + alpha_rad * math.cos(phi_rad) if theta_rad is None else theta_rad
        ua = airspeed_mps * math.cos(alpha_rad) * math.cos(beta_rad)
        va = airspeed_mps * math.sin(beta_rad)
        wa = airspeed_mps * math.sin(alpha_rad) * math.cos(beta_rad)
        wind = (self.get("wind_north_mps"), self.get("wind_east_mps"), self.get("wind_down_mps"))
        if any(wind):
            dcm = _body_to_ned(phi_rad, theta, heading_rad)
            air_ned = [sum(dcm[i][j] * (ua, va, wa)[j] for j in range(3)) for i in range(3)]
            gnd_ned = [air_ned[i] + wind[i] for i in range(3)]
            ua, va, wa = (sum(dcm[j][i] * gnd_ned[j] for j in range(3)) for i in range(3))
        f["ic/terrain-elevation-ft"] = terrain_m / M_PER_FT
        f["ic/lat-geod-deg"] = lat_deg
        f["ic/long-gc-deg"] = lon_deg
        f["ic/h-sl-ft"] = h_sl_m / M_PER_FT
        f["ic/psi-true-rad"] = heading_rad
        f["ic/phi-rad"] = phi_rad
        f["ic/theta-rad"] = theta
        f["ic/u-fps"] = ua / M_PER_FT
        f["ic/v-fps"] = va / M_PER_FT
        f["ic/w-fps"] = wa / M_PER_FT
        f["ic/p-rad_sec"] = pqr_rps[0]
        f["ic/q-rad_sec"] = pqr_rps[1]
        f["ic/r-rad_sec"] = pqr_rps[2]
        if not f.run_ic():
            raise FlightError(f"{self.aircraft_dir}: JSBSim rejected the initial conditions")
        # run_ic() replaces the atmosphere's wind with the IC's (which has no settable down
        # component): put ours back. Air-relative values follow at the next run().
        self.set("wind_north_mps", wind[0])
        self.set("wind_east_mps", wind[1])
        self.set("wind_down_mps", wind[2])
        f["propulsion/set-running"] = -1

    def freeze(self, frozen: bool) -> None:
        """Stop (or restart) integrating the airframe's state while the FCS and motor run.

        Used to spin the propeller up to speed, or to read steady accelerations at a fixed
        state, without the aircraft moving. JSBSim's frozen position is inertial, so the Earth
        turns beneath it (about 4.9e-5 rad of longitude per 0.67 s); unfreezing puts the
        aircraft back above the point where it was frozen.
        """
        if frozen and not self._frozen:
            self._frozen = {p: self.fdm[p] for p in INTEGRATORS}
            self._frozen_lon = self.fdm["position/long-gc-rad"]
            for p in INTEGRATORS:
                self.fdm[p] = 0
        elif not frozen and self._frozen:
            for p, v in self._frozen.items():
                self.fdm[p] = v
            self.fdm["position/long-gc-rad"] = self._frozen_lon
            self._frozen = {}

    # -- wind ---------------------------------------------------------------------------
    def set_wind(self, east_mps: float, north_mps: float, down_mps: float = 0.0,
                 turbulence_mps: float = 0.0, seed: int | None = None) -> None:
        """Steady wind (m/s, the direction the air moves to) and Dryden turbulence.

        Parameters
        ----------
        turbulence_mps : float
            Wind speed at 6 m (20 ft) of the MIL-F-8785C turbulence model, m/s; 0 for none.
        seed : int or None
            Seed of JSBSim's random generator for repeatable turbulence.
        """
        # Checked nodes, not fdm[...] = ...: a misspelt name would silently create a new
        # property and leave the air still.
        self.set("wind_north_mps", north_mps)
        self.set("wind_east_mps", east_mps)
        self.set("wind_down_mps", down_mps)
        turb = self.raw_node("atmosphere/turb-type")
        if turbulence_mps > 0.0:
            if seed is not None:
                self.raw_node("simulation/randomseed").set_raw(int(seed))
            turb.set_raw(_TURB_MILSPEC)
            self.raw_node("atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps",
                          M_PER_FT).set(turbulence_mps)
            # Above 2000 ft the MIL spec uses a probability of exceedance instead of the wind
            # at 20 ft: 1 (light), 3 (moderate) or 6 (severe), matched to the same intensity.
            severity = 1 if turbulence_mps <= 7.72 else 3 if turbulence_mps <= 15.43 else 6
            self.raw_node("atmosphere/turbulence/milspec/severity").set_raw(severity)
        else:
            turb.set_raw(0)

    def start_gust(self, east_mps: float, north_mps: float, down_mps: float, *, rise_s: float,
                   hold_s: float, fall_s: float) -> None:
        """Start a "1 - cos" gust now (JSBSim's ``atmosphere/cosine-gust``, in the local frame).

        Parameters
        ----------
        east_mps, north_mps, down_mps : float
            Full gust velocity, m/s (the direction the air moves to).
        rise_s, hold_s, fall_s : float
            Durations of the rise, the steady part and the fall, s.
        """
        speed = math.sqrt(east_mps ** 2 + north_mps ** 2 + down_mps ** 2)
        if speed == 0.0:
            return
        g = "atmosphere/cosine-gust/"
        # Frame 3 is JSBSim's local north-east-down frame; X, Y, Z are a direction (any length).
        for prop, value in (("frame", 3), ("X-velocity-ft_sec", north_mps), ("Y-velocity-ft_sec", east_mps),
                            ("Z-velocity-ft_sec", down_mps), ("magnitude-ft_sec", speed / M_PER_FT),
                            ("startup-duration-sec", rise_s), ("steady-duration-sec", hold_s),
                            ("end-duration-sec", fall_s), ("start", 1)):
            self.raw_node(g + prop).set_raw(value)

    def close(self) -> None:
        """Drop the JSBSim instance."""
        self._nodes.clear()
        self.fdm = None  # type: ignore[assignment]
        self.run = None  # type: ignore[assignment]


def _one_line(text: str) -> str:
    """JSBSim's messages (several lines, colour codes) as one line: an error is one line."""
    lines = (re.sub(r"\x1b\[[0-9;]*m", "", ln).strip() for ln in text.splitlines())
    return "; ".join(ln for ln in lines if ln)
