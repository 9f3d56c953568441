"""Autopilot design by successive loop closure, from the aircraft model itself.

``cosim design <aircraft>`` (:mod:`cosim.cli.design`) trims the JSBSim model at cruise
(:mod:`cosim.flight.trim`), linearises it by finite differences (:mod:`cosim.flight.
linearise`), designs every loop with python-control (Beard & McLain ch. 6: roll, course,
sideslip, pitch, altitude, airspeed), checks each loop's gain and phase margins on the
discrete-time loop at the step rate (plant ``c2d(..., 'zoh')``, PI controllers
``c2d(..., 'backward_diff')``, which is what JSBSim's ``<pid>`` with rectangular integration
computes), writes ``autopilot.yaml`` and the autopilot system, and prints the margins.

Design inputs (bandwidths, ratios, limits) are per aircraft in ``design_spec.yaml`` of its
folder; they are choices, not results, and say so there.
"""

from __future__ import annotations

import cmath
import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path

import control as ct
import numpy as np
import yaml

from cosim.errors import FlightError
from cosim.flight.autopilot import Gains, write_system
from cosim.flight.jsbsim_adapter import JSBSimAdapter
from cosim.flight.linearise import LinearModel, linearise
from cosim.flight.trim import Evaluator, TrimPoint, trim

SPEC_FILE = "design_spec.yaml"


@dataclass(frozen=True)
class DesignSpec:
    """Design choices of one aircraft (``design_spec.yaml``).

    Attributes
    ----------
    rate_hz : float
        JSBSim step rate the loops run at.
    cruise_mps, altitude_m : float
        Design airspeed and altitude above sea level.
    roll_rate_wc_rps, roll_wc_rps : float
        Crossovers of the roll-rate loop (the D gain) and the bank loop (the P gain).
    beta_wc_rps : float
        Crossover of the sideslip loop.
    max_yaw_kd : float
        Largest yaw-damper gain searched, rad of rudder per rad/s of yaw rate.
    course_wc_rps, course_zero_ratio : float
        Course-loop crossover (well below the bank loop's) and crossover over its PI zero.
    pitch_rate_wc_rps, pitch_wc_rps : float
        Crossovers of the pitch-rate and pitch loops.
    alt_wc_rps, speed_wc_rps : float
        Altitude (pitch command) and airspeed (throttle) loop crossovers.
    pi_zero_ratio : float
        Crossover over PI zero for the sideslip, altitude and airspeed loops.
    bank_rate_dps : float
        Rate limit of the bank command, deg/s: a softer roll-in gives the pitch loop time to
        build the turn's angle of attack.
    max_bank_deg : float
        Upper bound of the bank limit; the trim table may lower it.
    alpha_margin : float
        Largest trimmed angle of attack in a turn, as a fraction of the stall angle.
    pitch_limit_deg, alt_err_limit_m : float
        Pitch command limit and altitude error saturation.
    stall_alpha_rad : float
        Angle of attack of maximum lift of the model.
    """

    rate_hz: float
    cruise_mps: float
    altitude_m: float
    roll_rate_wc_rps: float
    roll_wc_rps: float
    beta_wc_rps: float
    max_yaw_kd: float
    course_wc_rps: float
    course_zero_ratio: float
    pitch_rate_wc_rps: float
    pitch_wc_rps: float
    alt_wc_rps: float
    speed_wc_rps: float
    pi_zero_ratio: float
    bank_rate_dps: float
    max_bank_deg: float
    alpha_margin: float
    pitch_limit_deg: float
    alt_err_limit_m: float
    stall_alpha_rad: float


def load_spec(aircraft_dir: Path) -> DesignSpec:
    """Read ``design_spec.yaml`` (every field of :class:`DesignSpec`, nothing else)."""
    path = Path(aircraft_dir) / SPEC_FILE
    if not path.is_file():
        raise FlightError(f"{path}: missing")
    doc = yaml.safe_load(path.read_text()) or {}
    names = {f.name for f in dataclasses.fields(DesignSpec)}
    if set(doc) != names:
        raise FlightError(f"{path}: expected exactly the keys {sorted(names)}, "
                          f"got {sorted(doc)}")
    return DesignSpec(**{k: float(v) for k, v in doc.items()})


@dataclass(frozen=True)
class LoopReport:
    """Margins of one loop (broken at its controller output), discrete time."""

    name: str
    gm_db: float
    pm_deg: float
    wc_rps: float
    bandwidth_rps: float
    stable: bool
    rise_s: float = math.nan
    overshoot_pct: float = math.nan

    def as_dict(self) -> dict:
        return {"gm_db": _finite(self.gm_db), "pm_deg": _finite(self.pm_deg),
                "crossover_rps": _finite(self.wc_rps),
                "bandwidth_rps": _finite(self.bandwidth_rps), "stable": self.stable,
                "step_rise_s": _finite(self.rise_s),
                "step_overshoot_pct": _finite(self.overshoot_pct)}


def _finite(x: float) -> float | str:
    return round(float(x), 3) if math.isfinite(x) else "inf"


@dataclass
class Design:
    """Everything one design produced: gains, the linear loops and their margins."""

    gains: Gains
    trim: TrimPoint
    model: LinearModel
    loops: dict[str, LoopReport]
    turn_trims: list[TrimPoint]

    def report(self) -> dict:
        return {"trim": {"airspeed_mps": self.trim.airspeed_mps,
                         "alpha_deg": round(math.degrees(self.trim.alpha_rad), 3),
                         "elevator_deg": round(math.degrees(self.trim.elevator_rad), 3),
                         "throttle": round(self.trim.throttle, 4)},
                "loops": {k: v.as_dict() for k, v in self.loops.items()},
                "trimmed_turns": [{"bank_deg": round(math.degrees(t.bank_rad), 2),
                                   "radius_m": round(t.airspeed_mps / t.turn_rate_rps, 3),
                                   "alpha_deg": round(math.degrees(t.alpha_rad), 2),
                                   "throttle": round(t.throttle, 3)} for t in self.turn_trims]}


# ---------------------------------------------------------------------------------------
def loop_margins(name: str, L: ct.LTI, reference: ct.LTI | None = None,
                 regulator: bool = False) -> LoopReport:
    """Margins of the negative-feedback loop ``L`` (discrete or continuous).

    The gain margin is the upper one (the factor by which the gain may grow); for loops that
    are stable only above some gain (an unstable open loop) the lower one is not reported.
    ``bandwidth_rps`` (where the command response falls 3 dB below its DC gain) and the step
    rise time and overshoot are those of ``reference``, the command-to-output closed loop
    (default ``L/(1+L)``, right for unity-feedback loops); a ``regulator`` (the yaw damper)
    has no command and reports neither.
    """
    dt = L.dt if L.isdtime() else None
    wmax = math.pi / dt * 0.999 if dt else 1e4
    w = np.logspace(-3, math.log10(wmax), 20000)
    resp = np.asarray(ct.frequency_response(L, w).complex).reshape(-1)
    mag = np.abs(resp)
    ph = np.unwrap(np.angle(resp))
    pm = math.inf
    wc = math.nan
    for i in np.nonzero(np.diff(np.sign(mag - 1.0)))[0]:
        margin = (math.degrees(ph[i]) + 360.0) % 360.0 - 180.0  # phase above -180 deg
        if abs(margin) < abs(pm) or math.isinf(pm):
            pm, wc = margin, float(w[i])
    gm = math.inf
    k = np.floor((ph + math.pi) / (2 * math.pi))
    for i in np.nonzero(np.diff(k))[0]:
        if mag[i] < 1.0:
            gm = min(gm, -20 * math.log10(mag[i]))
    T = ct.feedback(L, 1)
    poles = T.poles()
    stable = bool(np.all(np.abs(poles) < 1.0)) if dt else bool(np.all(poles.real < 0))
    bw = rise = over = math.nan
    if stable and not regulator:
        R = T if reference is None else reference
        Tm = np.abs(np.asarray(ct.frequency_response(R, w).complex).reshape(-1))
        below = np.nonzero(Tm < Tm[0] / math.sqrt(2.0))[0]
        bw = float(w[below[0]]) if len(below) else math.nan
        # Step metrics over 30 time constants of the bandwidth, against the value reached
        # then: loops that leave the altitude free settle their DC gain only over hours.
        horizon_s = 30.0 / bw if math.isfinite(bw) else 30.0 / wc
        t = np.arange(0.0, horizon_s, dt) if dt else np.linspace(0.0, horizon_s, 3000)
        y = np.asarray(ct.step_response(R, t).outputs).reshape(-1)
        info = ct.step_info(y, T=t, yfinal=float(y[-1]))
        rise, over = float(info["RiseTime"]), float(info["Overshoot"])
    return LoopReport(name, gm, pm, wc, bw, stable, rise, over)


def _gain_for_crossover(P: ct.LTI, wc: float, zero_ratio: float | None = None
                        ) -> tuple[float, float]:
    """Gain ``k`` (and ``ki = k*wi`` for a PI, ``wi = wc/zero_ratio``) putting the crossover
    of ``C P`` at ``wc``; the sign makes the phase there lie in (-180, 0) degrees."""
    wi = 0.0 if zero_ratio is None else wc / zero_ratio
    pj = complex(np.asarray(ct.frequency_response(P, [wc]).complex).reshape(-1)[0])
    pj *= 1 + wi / (1j * wc)
    k = 1.0 / abs(pj)
    if not (-math.pi < cmath.phase(pj) < 0.0):
        k = -k
    return k, k * wi


def _resonant_pi(P: ct.LTI, wc: float) -> tuple[float, float]:
    """PI for a plant with a lightly damped resonance (sideslip and the Dutch roll).

    The proportional gain keeps the loop at most 0.5 (6 dB below 1) across the resonance,
    so that it never crosses there; the integral gain then puts the crossover at ``wc``.
    """
    w = np.logspace(-2, 3, 4000)
    resp = np.asarray(ct.frequency_response(P, w).complex).reshape(-1)
    pj = complex(np.asarray(ct.frequency_response(P, [wc]).complex).reshape(-1)[0])
    sign = 1.0 if abs(cmath.phase(complex(resp[0]))) < math.pi / 2 else -1.0
    kp = 0.5 / float(np.max(np.abs(resp)))
    # |kp + ki/(j wc)| |P(j wc)| = 1, solved for ki > 0.
    need = 1.0 / abs(pj)
    ki = wc * math.sqrt(max(need ** 2 - kp ** 2, 0.0))
    return sign * kp, sign * ki


def _yaw_damper(A: np.ndarray, b: np.ndarray, c: np.ndarray, k_max: float) -> float:
    """Rate-feedback gain ``k`` (``u = -k c x``) maximising the smallest damping ratio of the
    oscillatory closed-loop poles, searched over ``|k| <= k_max``."""
    best_k, best_z = 0.0, -math.inf
    for k in np.concatenate([-np.logspace(-4, 0, 200), np.logspace(-4, 0, 200)]) * k_max:
        poles = np.linalg.eigvals(A - k * np.outer(b, c))
        if np.any(poles.real >= 0.1):      # the slow spiral mode may stay mildly unstable
            continue
        osc = poles[np.abs(poles.imag) > 1e-6]
        z = float(np.min(-osc.real / np.abs(osc))) if len(osc) else 1.0
        if z > best_z:
            best_k, best_z = float(k), z
    return best_k


def _ss(A: np.ndarray, b: np.ndarray, c) -> ct.StateSpace:
    c = np.atleast_2d(np.asarray(c, dtype=float))
    return ct.ss(A, np.asarray(b, dtype=float).reshape(-1, 1), c, np.zeros((c.shape[0], 1)))


def _pi_d(kp: float, ki: float, dt: float) -> ct.TransferFunction:
    return ct.c2d(ct.tf([kp, ki], [1, 0]), dt, method="backward_diff")


def _attitude_pd(A: np.ndarray, b: np.ndarray, i_att: int, i_rate: int, rate_wc: float,
                 att_wc: float) -> tuple[float, float]:
    """PD ``u = kp (att_c - att) - kd rate`` designed as a rate loop then an attitude loop."""
    n = A.shape[0]
    e_rate = np.eye(n)[i_rate]
    e_att = np.eye(n)[i_att]
    kd, _ = _gain_for_crossover(_ss(A, b, e_rate), rate_wc)
    Ar = A - kd * np.outer(b, e_rate)
    k_att, _ = _gain_for_crossover(_ss(Ar, kd * b, e_att), att_wc)
    return k_att * kd, kd


def design(aircraft_dir: Path, spec: DesignSpec | None = None) -> Design:
    """Design the autopilot of one aircraft.

    Writes only the generated autopilot system (the model cannot load without it); the gains
    are returned, for :func:`cosim.flight.autopilot.dump_gains` to write.
    """
    aircraft_dir = Path(aircraft_dir)
    spec = spec or load_spec(aircraft_dir)
    write_system(aircraft_dir)
    dt = 1.0 / spec.rate_hz
    fdm = JSBSimAdapter(aircraft_dir, dt)
    try:
        with Evaluator(fdm, spec.altitude_m) as ev:
            tp = trim(ev, spec.cruise_mps)
            lm = linearise(ev, tp)
            max_rad = dict(ev.max_rad)
            has_rudder = ev.has_rudder
            turns = _turn_trims(ev, spec, tp)
            dv = 1.5
            slow = trim(ev, spec.cruise_mps - dv, guess=tp)
            fast = trim(ev, spec.cruise_mps + dv, guess=tp)
    finally:
        fdm.close()
    V = tp.airspeed_mps
    zoh = lambda sys: ct.c2d(sys, dt, "zoh")  # noqa: E731
    loops: dict[str, LoopReport] = {}

    # --- lateral: x = [v, p, r, phi], inputs aileron, rudder ---------------------------
    Al, Bl = lm.lateral()
    ba, br = Bl[:, 0], Bl[:, 1]
    roll_kp, roll_kd = _attitude_pd(Al, ba, 3, 1, spec.roll_rate_wc_rps, spec.roll_wc_rps)
    Kr = np.array([0.0, roll_kd, 0.0, roll_kp])               # d_a = roll_kp phi_c - Kr x
    Acl_r = Al - np.outer(ba, Kr)
    loops["roll"] = loop_margins("roll", zoh(_ss(Al, ba, Kr)),
                                 reference=zoh(_ss(Acl_r, ba * roll_kp, np.eye(4)[3])))

    Cb = np.array([1.0 / V, 0.0, 0.0, 0.0])
    n = 4
    if has_rudder:
        # Yaw damper: d_r = -yaw_kd r, the gain that best damps the Dutch roll (roll loop
        # closed); then the sideslip PI on top of it.
        er = np.array([0.0, 0.0, 1.0, 0.0])
        yaw_kd = _yaw_damper(Acl_r, br, er, spec.max_yaw_kd)
        loops["yaw damper"] = loop_margins("yaw damper", zoh(_ss(Acl_r, br, yaw_kd * er)),
                                           regulator=True)
        Acl_r = Acl_r - yaw_kd * np.outer(br, er)
        # Sideslip beta = v/V to the rudder, PI on -beta.
        P_beta = _ss(Acl_r, br, Cb)
        beta_kp, beta_ki = _resonant_pi(P_beta, spec.beta_wc_rps)
        loops["sideslip"] = loop_margins("sideslip", ct.series(zoh(P_beta),
                                                                _pi_d(beta_kp, beta_ki, dt)))
        # Lateral state with the sideslip integrator z' = -beta: [v, p, r, phi, z].
        Alat = np.zeros((n + 1, n + 1))
        Alat[:n, :n] = Acl_r - np.outer(br, beta_kp * Cb)
        Alat[:n, n] = br * beta_ki
        Alat[n, :n] = -Cb
    else:
        # A flying wing: no rudder, so no yaw damper or sideslip loop.
        yaw_kd = beta_kp = beta_ki = 0.0
        Alat = Acl_r
    # Course chi = psi + beta with psi' = r, the inner loops closed.
    k = Alat.shape[0]
    Acl = np.zeros((k + 1, k + 1))
    Acl[:k, :k] = Alat
    Acl[k, 2] = 1.0
    Bphi = np.zeros(k + 1)
    Bphi[:n] = ba * roll_kp
    Cchi = np.zeros(k + 1)
    Cchi[:n] = Cb
    Cchi[k] = 1.0
    P_course = _ss(Acl, Bphi, Cchi)
    course_kp, course_ki = _gain_for_crossover(P_course, spec.course_wc_rps,
                                               spec.course_zero_ratio)
    loops["course"] = loop_margins("course", ct.series(zoh(P_course),
                                                        _pi_d(course_kp, course_ki, dt)))

    # --- longitudinal: x = [u, w, q, theta, h], inputs elevator, throttle ---------------
    Ao, Bo = lm.longitudinal()
    be, bt = Bo[:, 0], Bo[:, 1]
    pitch_kp, pitch_kd = _attitude_pd(Ao, be, 3, 2, spec.pitch_rate_wc_rps, spec.pitch_wc_rps)
    Kp = np.array([0.0, 0.0, pitch_kd, pitch_kp, 0.0])
    iq_ = 2
    Acl_p = Ao - np.outer(be, Kp)
    loops["pitch"] = loop_margins("pitch", zoh(_ss(Ao, be, Kp)),
                                  reference=zoh(_ss(Acl_p, be * pitch_kp, np.eye(5)[3])))

    # Altitude: theta_c -> h with the pitch loop closed.
    Ch = np.array([0.0, 0.0, 0.0, 0.0, 1.0])
    P_alt = _ss(Acl_p, be * pitch_kp, Ch)
    alt_kp, alt_ki = _gain_for_crossover(P_alt, spec.alt_wc_rps, spec.pi_zero_ratio)
    loops["altitude"] = loop_margins("altitude", ct.series(zoh(P_alt),
                                                            _pi_d(alt_kp, alt_ki, dt)))

    # Airspeed: throttle -> V with pitch and altitude loops closed; state [..., z_h].
    m = 5
    Acl_h = np.zeros((m + 1, m + 1))
    Acl_h[:m, :m] = Acl_p - np.outer(be * pitch_kp, alt_kp * Ch)
    Acl_h[:m, m] = be * pitch_kp * alt_ki
    Acl_h[m, :m] = -Ch
    Cv = np.zeros(m + 1)
    Cv[0], Cv[1] = math.cos(tp.alpha_rad), math.sin(tp.alpha_rad)
    P_speed = _ss(Acl_h, np.append(bt, 0.0), Cv)
    speed_kp, speed_ki = _gain_for_crossover(P_speed, spec.speed_wc_rps, spec.pi_zero_ratio)
    loops["airspeed"] = loop_margins("airspeed", ct.series(zoh(P_speed),
                                                            _pi_d(speed_kp, speed_ki, dt)))

    bank_limit = _bank_limit(spec, turns)
    ff_e, ff_t, ff_th = _turn_feedforward(
        [t for t in turns if t.bank_rad <= bank_limit + 1e-9], tp)
    gains = Gains(
        roll_kp=roll_kp, roll_kd=roll_kd, course_kp=course_kp, course_ki=course_ki,
        beta_kp=beta_kp, beta_ki=beta_ki, yaw_kd=yaw_kd, pitch_kp=pitch_kp, pitch_kd=pitch_kd,
        alt_kp=alt_kp, alt_ki=alt_ki, speed_kp=speed_kp, speed_ki=speed_ki,
        bank_limit_rad=bank_limit, pitch_limit_rad=math.radians(spec.pitch_limit_deg),
        alt_err_limit_m=spec.alt_err_limit_m, aileron_max_rad=max_rad["aileron"],
        elevator_max_rad=max_rad["elevator"], rudder_max_rad=max_rad["rudder"],
        elevator_trim_rad=tp.elevator_rad, throttle_trim=tp.throttle,
        theta_trim_rad=tp.theta_rad, alpha_trim_rad=tp.alpha_rad,
        elevator_turn_rad=ff_e, throttle_turn=ff_t, theta_turn_rad=ff_th,
        bank_rate_rps=math.radians(spec.bank_rate_dps),
        alpha_limit_rad=spec.alpha_margin * spec.stall_alpha_rad,
        # Stall protection: a nose-down elevator twice the moment of the excess incidence.
        alpha_kp=2.0 * abs(Ao[iq_, 1] * V / be[iq_]),
        throttle_per_mps=(fast.throttle - slow.throttle) / (2 * dv),
        elevator_per_mps=(fast.elevator_rad - slow.elevator_rad) / (2 * dv),
        theta_per_mps=(fast.theta_rad - slow.theta_rad) / (2 * dv),
        # Lift ~ V^2 (alpha - alpha_0): alpha_0 from the trims either side of cruise.
        alpha_zero_lift_rad=_zero_lift_alpha(slow, fast), trim_airspeed_mps=V,
        rate_hz=spec.rate_hz)
    gains = Gains(**{k: float(v) for k, v in dataclasses.asdict(gains).items()})
    return Design(gains=gains, trim=tp, model=lm, loops=loops, turn_trims=turns)


def _zero_lift_alpha(a: TrimPoint, b: TrimPoint) -> float:
    """alpha_0 with a.V^2 (a.alpha - alpha_0) = b.V^2 (b.alpha - alpha_0)."""
    qa, qb = a.airspeed_mps ** 2, b.airspeed_mps ** 2
    return (qa * a.alpha_rad - qb * b.alpha_rad) / (qa - qb)


def _turn_trims(ev: Evaluator, spec: DesignSpec, tp: TrimPoint) -> list[TrimPoint]:
    """Trimmed level turns at cruise, every 5 degrees (and 1 degree near the top)."""
    banks = list(range(10, 66, 5)) + list(range(66, int(spec.max_bank_deg) + 1))
    out = []
    guess = tp
    for b in banks:
        try:
            t = trim(ev, spec.cruise_mps, math.radians(b), guess)
        except FlightError:
            break
        out.append(t)
        guess = t
    return out


def _bank_limit(spec: DesignSpec, turns: list[TrimPoint]) -> float:
    """Largest trimmed bank with alpha within the stall margin and throttle below 0.9."""
    best = 0.0
    for t in turns:
        if t.alpha_rad <= spec.alpha_margin * spec.stall_alpha_rad and t.throttle <= 0.9:
            best = max(best, t.bank_rad)
    if best <= 0.0:
        raise FlightError("no trimmed turn within the stall margin")
    return min(best, math.radians(spec.max_bank_deg))


def _turn_feedforward(turns: list[TrimPoint], tp: TrimPoint) -> tuple[float, float, float]:
    """Least-squares slopes of trim elevator, throttle and pitch against 1/cos(bank) - 1."""
    x = np.array([1.0 / math.cos(t.bank_rad) - 1.0 for t in turns])
    de = np.array([t.elevator_rad - tp.elevator_rad for t in turns])
    dt_ = np.array([t.throttle - tp.throttle for t in turns])
    dth = np.array([t.theta_rad - tp.theta_rad for t in turns])
    return float(x @ de / (x @ x)), float(x @ dt_ / (x @ x)), float(x @ dth / (x @ x))
