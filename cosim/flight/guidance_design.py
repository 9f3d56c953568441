"""Design the L1 follower's gains of an aircraft with python-control: ``guidance.yaml``.

``cosim design <aircraft>`` (:mod:`cosim.cli.design`) runs it right after the autopilot
design: it reads the autopilot that the follower flies through (``autopilot.yaml``: the roll
loop's closed-loop bandwidth with the servo model, the bank-rate limit) and the envelope
(cruise speed, bank limit), and the result is written to ``guidance.yaml``.

The cross-track loop, linearised about a straight line at cruise ``V``: the cross-track
``y`` has ``y'' = g * phi``; the bank follows its command through the roll loop, a first-order
lag at the roll loop's closed-loop bandwidth; the guidance samples at ``GUIDANCE_HZ`` (a
delay of one period: half for the hold, half for the one-tick-old course the command is
built on, Pade-approximated). The L1 law linearises to
``phi_c = (K V / (g L1)) * (y' + (V / L1) * y)`` with ``K = 4 zeta**2``. With ``zeta`` fixed
at Park's 0.707, the period is the shortest that leaves ``PHASE_MARGIN_DEG`` of phase margin
with the lag and delay (a shorter period is a shorter L1: stiffer, until the roll loop's lag
makes it ring).

The curvature preview is centred ahead by the delay of the aircraft's turn behind the turn
the follower commands, measured in JSBSim (:func:`turn_rate_delays_s`): the turn the plans
fly (the bank of ``design_spec.yaml``'s ``plan_turn_radius_m`` at cruise, within the bank
limit), commanded as the preview commands it (``tan(bank)`` ramped in and out over the preview
window), and the time shift that best aligns the flown course rate with the commanded
coordinated-turn rate, over the entry and over the exit apart. It holds the roll loop's lag,
the bank-rate limit clipping the steep start (entry) or end (exit) of a ``tan``-linear ramp,
and the lift's build-up and decay, which the linear model above leaves out. The two differ
(mav85 with its servos, at the 70.5 deg of its 6.5 m plans: 0.229 s in, 0.155 s out; at
its 74 deg bank limit 0.253 s and 0.134 s, and designed there the preview rolled out of the
plans' arcs early; one delay fitted over both, measured with
an earlier turn feed-forward, rolled out of every arc early and left the aircraft outside
the exit line: :mod:`cosim.flight.preview`).

A second flight gives the held turn's gain: the course rate flown over the commanded
``g tan(bank) / V`` while the turn is held, through the longest turn the plans fly (a
reversal: half a circle at ``plan_turn_radius_m``). It is not 1. Rolling in, the lift lags
the bank (mav85 on the guidance bench's 180 deg fillet: load factor times cos(bank) down to
0.85) and the aircraft sinks; the autopilot's pitch and altitude loops then pull more lift
than level flight needs while they win the height back (that product up to 1.19), and at
70 deg of bank the excess turns the aircraft 2.7 times as much as it lifts it. mav85 turns
1.147 times the commanded rate through a reversal (1.21 times early in the hold, 1.09 at
its end; its trimmed, level turn at 70 deg is only 2.3 % tighter than ``g tan(bank) / V``:
the rest is the altitude loop winning back the sink); zagi, at 48 deg, 1.012. Over the
entry and exit ramps the delays account for the turn (the course turned there, flown over
commanded, is 0.999 and 1.001 for mav85). The preview divides the turn it feeds forward
into a held turn by the gain (:class:`cosim.flight.preview.PathPreview`): without it the L1
follower flew 0.40 m inside the guidance bench's 180 deg fillet, turning 7-20 % more than
the bank it commanded, the feedback too slow for that; the bank 3 deg short of the 70.5 deg
a 6.5 m circle needs, in the fillet's second half, was the feedback doing what it could.
"""

from __future__ import annotations

import math
from pathlib import Path

import control
import numpy as np
from scipy.optimize import brentq, minimize_scalar

from cosim.errors import FlightError
from cosim.flight.autopilot import load_gains
from cosim.flight.course_loop import G_MPS2, CourseLoop, IntegralCompensator, bank_to_course_cmd
from cosim.flight.design import load_spec
from cosim.flight.envelope import load_envelope
from cosim.flight.guidance_gains import L1Gains
from cosim.flight.vehicle import Vehicle
from cosim.scenario.model import Origin

#: Park, Deyst & How's damping (K = 2).
DAMPING = 1.0 / math.sqrt(2.0)
#: Phase margin of the linearised cross-track loop, deg: the usual 45 deg plus margin for the
#: bank-rate limit, which the linear model leaves out.
PHASE_MARGIN_DEG = 50.0
#: The co-simulation's guidance rate, Hz (``FlyOptions.guidance_hz``'s default).
GUIDANCE_HZ = 40.0


def roll_lag_s(aircraft_dir: Path) -> float:
    """Time constant of the roll loop as a first-order lag, s: 1 / its closed-loop bandwidth
    (bank command to bank, servo and frame delays included), as the autopilot design wrote
    it to ``autopilot.yaml``."""
    return load_gains(aircraft_dir).roll_lag_s


def _preview_fraction(t_s: float, turn_s: float, window_s: float) -> float:
    """The follower's curvature preview of an arc ``turn_s`` long seen through a window
    ``window_s`` wide, as a fraction of the arc's ``tan(bank)``: a trapezoid in time."""
    if not 0.0 < t_s < turn_s + window_s:
        return 0.0
    return min(t_s, turn_s + window_s - t_s, window_s, turn_s) / window_s


def _fly_preview_turn(aircraft_dir: Path, bank_rad: float, hold_s: float, window_s: float,
                      turn_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Fly a turn at ``bank_rad`` of ``turn_s`` as the follower's curvature preview commands
    it (``tan(bank)`` ramping in over the window ``window_s``, held, ramping out), each
    command held ``hold_s``: the middle of each command interval (s from the start), the
    coordinated-turn rate commanded over it and the course rate flown (rad/s)."""
    env = load_envelope(aircraft_dir)
    v = Vehicle(aircraft_dir, origin=Origin(0.0, 0.0, 300.0), position_m=(0.0, 0.0),
                altitude_m=50.0, course_rad=0.0, airspeed_mps=env.cruise_mps)
    try:
        g = v.gains
        loop = CourseLoop(g.course_kp, g.course_ki, env.bank_limit_rad, g.bank_rate_rps)
        comp = IntegralCompensator(loop)
        n = max(1, round(hold_s / v.dt_s))
        t0 = v.state().t_s
        ts: list[float] = []
        courses: list[float] = []
        wanted: list[float] = []
        while not ts or ts[-1] < turn_s + window_s + 2.0:
            st = v.state()
            ts.append(st.t_s - t0)
            courses.append(st.course_rad)
            tan_bank = _preview_fraction(ts[-1], turn_s, window_s) * math.tan(bank_rad)
            wanted.append(G_MPS2 * tan_bank / env.cruise_mps)
            cmd = bank_to_course_cmd(loop, st.course_rad, math.atan(tan_bank),
                                     st.groundspeed_mps, hold_s)
            v.step(comp.command(st.t_s, st.course_rad, cmd), env.cruise_mps, 50.0, n=n)
    finally:
        v.close()
    t = np.asarray(ts)
    flown = np.diff(np.unwrap(np.asarray(courses))) / np.diff(t)
    # The commanded rate of each interval is the one held over it (its start's).
    return 0.5 * (t[1:] + t[:-1]), np.asarray(wanted[:-1]), flown


def turn_rate_delays_s(aircraft_dir: Path, bank_rad: float, hold_s: float,
                       window_s: float) -> tuple[float, float]:
    """Delays of the aircraft's turn behind the turn the follower commands, s: ``(entry,
    exit)`` (see the module).

    A turn at ``bank_rad`` twice as long as the preview window ``window_s`` is flown as the
    preview commands it (:func:`_fly_preview_turn`). Each delay is the time shift that best
    aligns, in least squares, the course rate flown with the coordinated-turn rate
    commanded, over the entry (up to the middle of the held turn) or the exit (from there):
    it holds the roll loop's lag, the bank-rate limit clipping the steep start (entry) or end
    (exit) of the ramp, and the lift's build-up and decay.
    """
    turn_s = 2.0 * window_s
    mid, commanded, flown = _fly_preview_turn(aircraft_dir, bank_rad, hold_s, window_s, turn_s)
    entry = mid < 0.5 * (turn_s + window_s)
    # The grid of the fit: half a JSBSim step (the flight steps at the envelope's rate).
    grid_s = 0.5 * hold_s / max(1, round(hold_s * load_envelope(aircraft_dir).rate_hz))
    return (_best_shift_s(mid, commanded, flown, entry, grid_s, hold_s),
            _best_shift_s(mid, commanded, flown, ~entry, grid_s, hold_s))


def held_turn_gain(aircraft_dir: Path, bank_rad: float, hold_s: float, window_s: float,
                   turn_s: float, delays_s: tuple[float, float]) -> float:
    """Course rate flown over the commanded ``g tan(bank) / V`` through a turn of ``turn_s``
    at ``bank_rad`` flown as the preview commands it, averaged while it is held: from the
    end of the entry ramp to the start of the exit ramp, each its delay (``delays_s``,
    entry and exit) late (see the module)."""
    mid, _, flown = _fly_preview_turn(aircraft_dir, bank_rad, hold_s, window_s, turn_s)
    held = (mid >= window_s + delays_s[0]) & (mid <= turn_s + delays_s[1])
    if not np.any(held):
        raise FlightError(f"{aircraft_dir}: a turn of {turn_s:.3f} s is never held (window "
                          f"{window_s:.3f} s, delays {delays_s[0]:.3f} s, {delays_s[1]:.3f} s)")
    env = load_envelope(aircraft_dir)
    return float(np.mean(flown[held])) / (G_MPS2 * math.tan(bank_rad) / env.cruise_mps)


def _best_shift_s(t: np.ndarray, commanded: np.ndarray, flown: np.ndarray, sel: np.ndarray,
                  grid_s: float, span_s: float) -> float:
    """The delay of ``flown`` behind ``commanded`` (least squares over ``sel``), s: the best
    of a ``grid_s`` grid, refined within ``span_s`` of it."""
    def misfit(delay_s: float) -> float:
        return float(np.sum(((np.interp(t - delay_s, t, commanded) - flown) ** 2)[sel]))

    shifts = np.arange(0.0, 1.0, grid_s)
    coarse = float(shifts[int(np.argmin([misfit(d) for d in shifts]))])
    res = minimize_scalar(misfit, bounds=(max(coarse - span_s, 0.0), coarse + span_s),
                          method="bounded", options={"xatol": 1e-5})
    return float(res.x)


def cross_track_loop(period_s: float, damping: float, speed_mps: float, lag_s: float,
                     delay_s: float) -> control.TransferFunction:
    """Open loop of the linearised L1 cross-track loop (broken at the bank command)."""
    k = 4.0 * damping ** 2
    l1 = period_s * damping * speed_mps / math.pi
    ctrl = control.tf([k * speed_mps / (G_MPS2 * l1), k * speed_mps ** 2 / (G_MPS2 * l1 ** 2)],
                      [1.0])
    plant = control.tf([G_MPS2], [1.0, 0.0, 0.0])
    lag = control.tf([1.0], [lag_s, 1.0])
    num, den = control.pade(delay_s, 2)
    return ctrl * lag * control.tf(num, den) * plant


def phase_margin_deg(period_s: float, damping: float, speed_mps: float, lag_s: float,
                     delay_s: float) -> float:
    _, pm, _, _ = control.margin(cross_track_loop(period_s, damping, speed_mps, lag_s, delay_s))
    return float(pm)


def design(aircraft_dir: Path) -> tuple[L1Gains, dict]:
    """The L1 gains of an aircraft and the design report."""
    ap = load_gains(aircraft_dir)
    env = load_envelope(aircraft_dir)
    v = env.cruise_mps
    lag = roll_lag_s(aircraft_dir)
    delay = 1.0 / GUIDANCE_HZ

    def excess(p: float) -> float:
        return phase_margin_deg(p, DAMPING, v, lag, delay) - PHASE_MARGIN_DEG

    period = float(brentq(excess, 0.2, 30.0, xtol=1e-4))
    loop = cross_track_loop(period, DAMPING, v, lag, delay)
    gm, pm, _, wc = control.margin(loop)
    closed = control.feedback(loop, 1)
    poles = control.poles(closed)
    # The turn the plans fly (the design radius at cruise, within the bank limit), rolled in
    # at the rate limit: the turn's delays grow with its bank (mav85 at its 74 deg limit:
    # 0.253 s in, 0.134 s out; at the 70.5 deg of its 6.5 m plans: 0.229 s, 0.155 s), and
    # designed at the limit the preview rolled out of the plans' arcs early.
    radius = load_spec(aircraft_dir).plan_turn_radius_m
    bank = min(math.atan(v * v / (G_MPS2 * radius)), env.bank_limit_rad)
    window = bank / ap.bank_rate_rps
    entry_delay, exit_delay = turn_rate_delays_s(aircraft_dir, bank, delay, window)
    # Over the longest turn the plans fly: a reversal, half a circle at their radius.
    hold_gain = held_turn_gain(aircraft_dir, bank, delay, window, math.pi * radius / v,
                               (entry_delay, exit_delay))
    gains = L1Gains(period_s=period, damping=DAMPING, preview_ahead_s=entry_delay,
                    preview_exit_s=exit_delay, preview_window_s=window,
                    preview_hold_gain=hold_gain)
    report = {
        "cruise_mps": round(v, 3), "l1_at_cruise_m": round(period * DAMPING * v / math.pi, 3),
        "roll_lag_s": round(lag, 4), "turn_entry_delay_s": round(entry_delay, 4),
        "turn_exit_delay_s": round(exit_delay, 4), "turn_hold_gain": round(hold_gain, 4),
        "delay_s": round(delay, 4), "guidance_hz": GUIDANCE_HZ,
        "phase_margin_deg": round(float(pm), 2),
        "gain_margin_db": round(float(20 * np.log10(gm)), 2) if np.isfinite(gm) else None,
        "crossover_rps": round(float(wc), 3),
        "stable": bool(np.all(np.real(poles) < 0)),
        "plan_turn_radius_m": radius, "roll_in_bank_deg": round(math.degrees(bank), 2),
    }
    return gains, report
