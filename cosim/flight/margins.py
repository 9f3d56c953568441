"""Stability margins and step figures of discrete loops.

Margins are read on the discrete loop's frequency response on a grid that ends at the
Nyquist frequency itself, where a discrete loop is real (a grid stopping short of it misses
the phase crossing there and reads an infinite gain margin). The upper gain margin is the
smallest gain factor above 1 at which the closed loop actually loses stability (checked on
its poles), so that conditionally stable loops report the margin a gain increase meets.
The phase margin is the smallest phase change (either way) that takes a gain crossover to
-180 degrees; the delay margin is the smallest pure delay that does, ``lag / w_c`` over the
gain crossovers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control as ct
import numpy as np


@dataclass(frozen=True)
class StepFigures:
    """Unit-step response of a command-to-output loop (s, %)."""

    rise_s: float = math.nan
    overshoot_pct: float = math.nan
    settle_5pct_s: float = math.nan
    settle_2pct_s: float = math.nan


@dataclass(frozen=True)
class LoopReport:
    """Margins of one loop broken at its controller output, and its step figures."""

    name: str
    gm_db: float
    pm_deg: float
    wc_rps: float
    delay_margin_s: float
    dt_s: float
    stable: bool
    w180_rps: float = math.nan
    step: StepFigures = StepFigures()
    #: Closed-loop -3 dB bandwidth of command to output, rad/s (command loops only).
    bandwidth_rps: float = math.nan

    @property
    def delay_margin_frames(self) -> float:
        return self.delay_margin_s / self.dt_s

    def as_dict(self) -> dict:
        s = self.step
        return {"gm_db": _finite(self.gm_db), "pm_deg": _finite(self.pm_deg),
                "crossover_rps": _finite(self.wc_rps),
                "phase_crossover_rps": _finite(self.w180_rps),
                "delay_margin_ms": _finite(1e3 * self.delay_margin_s),
                "delay_margin_frames": _finite(self.delay_margin_frames),
                "stable": self.stable, "step_rise_s": _finite(s.rise_s),
                "step_overshoot_pct": _finite(s.overshoot_pct),
                "step_settle_5pct_s": _finite(s.settle_5pct_s),
                "step_settle_2pct_s": _finite(s.settle_2pct_s),
                "bandwidth_rps": _finite(self.bandwidth_rps)}


def _finite(x: float) -> float | str:
    if math.isnan(x):
        return "none"
    return round(float(x), 3) if math.isfinite(x) else "inf"


def is_stable(sys: ct.LTI) -> bool:
    """All poles strictly inside the unit circle (discrete) or the left half plane."""
    p = sys.poles()
    return bool(np.all(np.abs(p) < 1.0)) if sys.isdtime() else bool(np.all(p.real < 0.0))


#: Lowest frequency of the margin grid, rad/s: below every crossover of the loops here, above
#: the neutral heading and altitude modes whose near-cancelled poles sit at z = 1.
W_MIN_RPS = 1e-2


def frequency_grid(dt: float, n: int = 20000) -> np.ndarray:
    """Log grid from :data:`W_MIN_RPS` to the Nyquist frequency ``pi/dt`` itself."""
    w = np.logspace(math.log10(W_MIN_RPS), math.log10(math.pi / dt), n)
    w[-1] = math.pi / dt
    return w


def _response(L: ct.LTI, w: np.ndarray) -> np.ndarray:
    return np.asarray(L(np.exp(1j * w * float(L.dt)))).reshape(-1)


def upper_gain_margin(L: ct.LTI) -> tuple[float, float]:
    """Smallest factor ``K > 1`` with ``1 + K L`` unstable (``inf`` if none), as a ratio,
    and the frequency (rad/s) at which the loop then oscillates.

    Candidates are ``-1/L`` where ``L`` crosses the negative real axis on the unit circle,
    Nyquist included (a discrete loop is real there); each is checked on the poles.
    """
    w = frequency_grid(float(L.dt))
    resp = _response(L, w)
    im = resp.imag
    idx = np.nonzero(np.diff(np.sign(im)))[0]
    cands = []
    for i in idx:
        f = im[i] / (im[i] - im[i + 1])            # linear interpolation of the crossing
        re = resp[i].real + f * (resp[i + 1].real - resp[i].real)
        if re < 0.0:
            cands.append((-1.0 / re, float(w[i])))
    # The ends: Nyquist, where a discrete loop is real, and DC (a real pole crossing z = 1).
    for z, wz in ((-1.0, float(w[-1])), (1.0, 0.0)):
        # At z = 1 a loop with an integrator has a pole: its value there is not finite and is
        # left out just below (python-control's warn_infinite says so, without the warning).
        lz = complex(np.asarray(L(z + 0j, warn_infinite=False)).reshape(-1)[0])
        if np.isfinite(lz) and lz.real < 0.0:
            cands.append((-1.0 / lz.real, wz))
    for k, wk in sorted(c for c in cands if c[0] > 1.0):
        if not is_stable(ct.feedback(L * (k * 1.002), 1)):
            return k, wk
    return math.inf, math.nan


def loop_report(name: str, L: ct.LTI) -> LoopReport:
    """Margins of the negative-feedback loop ``L`` (discrete)."""
    dt = float(L.dt)
    w = frequency_grid(dt)
    resp = _response(L, w)
    mag = np.abs(resp)
    pm = wc = dm = math.inf
    for i in np.nonzero(np.diff(np.sign(mag - 1.0)))[0]:
        f = (1.0 - mag[i]) / (mag[i + 1] - mag[i])
        wi = float(w[i] + f * (w[i + 1] - w[i]))
        li = complex(_response(L, np.array([wi]))[0])
        phase = math.degrees(np.angle(li))             # in (-180, 180]
        p = 180.0 - abs(phase)                         # phase change either way to -180
        if p < pm:
            pm, wc = p, wi
        # A delay only adds lag: the lag that takes this crossing to -180 deg.
        dm = min(dm, math.radians((phase + 180.0) % 360.0) / wi)
    gm, wpc = upper_gain_margin(L)
    return LoopReport(name, 20.0 * math.log10(gm) if math.isfinite(gm) else math.inf,
                      pm, wc, dm, dt, is_stable(ct.feedback(L, 1)), wpc)


def closed_loop_bandwidth_rps(T: ct.LTI) -> float:
    """Lowest frequency at which the discrete closed loop ``T`` falls 3 dB below its DC gain,
    rad/s (``nan`` if it never does below Nyquist).

    The gain at :data:`W_MIN_RPS` stands for the DC gain: the neutral heading and altitude
    modes put near-cancelled poles at ``z = 1``, where the response is singular.
    """
    w = frequency_grid(float(T.dt))
    mag = np.abs(_response(T, w))
    dc = float(mag[0])
    below = np.nonzero(mag < dc / math.sqrt(2.0))[0]
    if not np.isfinite(dc) or dc == 0.0 or len(below) == 0:
        return math.nan
    i = int(below[0])
    if i == 0:
        return float(w[0])
    # Interpolate the crossing of the -3 dB level between the grid points either side.
    lvl = dc / math.sqrt(2.0)
    f = (mag[i - 1] - lvl) / (mag[i - 1] - mag[i])
    return float(w[i - 1] + f * (w[i] - w[i - 1]))


def step_figures(T: ct.LTI, horizon_s: float) -> StepFigures:
    """Rise (10-90 %), overshoot and settling to 5 % and 2 % of a unit step, judged against
    the value reached at ``horizon_s``."""
    t = np.arange(0.0, horizon_s, float(T.dt))
    y = np.asarray(ct.step_response(T, t).outputs).reshape(-1)
    yf = float(y[-1])
    i5 = ct.step_info(y, T=t, yfinal=yf, SettlingTimeThreshold=0.05)
    i2 = ct.step_info(y, T=t, yfinal=yf, SettlingTimeThreshold=0.02)
    return StepFigures(float(i5["RiseTime"]), float(i5["Overshoot"]),
                       float(i5["SettlingTime"]), float(i2["SettlingTime"]))
