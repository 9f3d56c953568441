"""Can a UAV stay out of the no-fly zones from the state it is released in?

A fixed-wing aircraft released wings level cannot change course at once: it first rolls, at
no more than the autopilot's bank-rate limit, up to its bank limit, and only then turns at its
minimum radius. Released close to a zone and pointing at it, it may be committed to entering
the zone whatever any planner or guidance does. This module answers that question before the
flight, so that an incursion that physics makes unavoidable is reported as such and not
blamed on the plan.

The model is an ideal coordinated turn at constant speed (course rate ``g tan(phi) / V``)
with the bank ramped at the rate limit from zero to the limit, an instantaneous roll loop and
no wind: it is optimistic, so its depth is a lower bound of what a real aircraft flies. Three
extremal manoeuvres are tried (straight on, hardest left, hardest right) over the roll-in time
plus half a turn at the limit, after which a turning aircraft has reversed its course; the best
of them is the escape. These bang-bang turns are the escape manoeuvres of a convex zone ahead;
the check does not search for cleverer ones between several zones.

The same question is asked in the dynamic mission when a zone pops up, from the aircraft's
bank, course and ground speed at that moment (the loop, applying the pop-up event).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable

import numpy as np

from cosim.physics import G_MPS2
from cosim.scenario.model import Zone
from cosim.sim.metrics import signed_distances_m

#: Integration step of the manoeuvres, s (about 7 cm of travel at the thesis's 13.41 m/s).
DT_S = 0.005
#: The manoeuvres tried, in the order reported on ties.
MANOEUVRES = ("straight", "left", "right")
_WORDS = {"straight": "flying straight on", "left": "the hardest left turn",
          "right": "the hardest right turn"}


@dataclass(frozen=True)
class Escape:
    """The best escape of a UAV from its release state.

    Attributes
    ----------
    manoeuvre : str
        One of :data:`MANOEUVRES`: the manoeuvre that goes least deep (or stays clear).
    depth_m : float
        Deepest point of that manoeuvre inside a true zone, metres (0 when it stays clear).
    zone_id : str or None
        The zone it enters, ``None`` when it stays clear.
    depths_m : dict
        Deepest point of every manoeuvre, metres (0 when clear).
    bank_limit_deg, bank_rate_dps, speed_mps : float
        The limits the manoeuvres were flown at.
    """

    manoeuvre: str
    depth_m: float
    zone_id: str | None
    depths_m: dict[str, float]
    bank_limit_deg: float
    bank_rate_dps: float
    speed_mps: float

    @property
    def unavoidable(self) -> bool:
        """True when every manoeuvre enters a zone."""
        return self.zone_id is not None

    def describe(self, situation: str = "released where") -> str:
        """One line for a summary, e.g. ``released where no turn keeps it out of nfz1 ...``."""
        limits = (f"{self.bank_limit_deg:.0f} deg bank reached at {self.bank_rate_dps:.0f} deg/s, "
                  f"{self.speed_mps:.2f} m/s")
        how = _WORDS[self.manoeuvre]
        if not self.unavoidable:
            return f"released clear: {how} keeps out of every zone ({limits})"
        return (f"{situation} no turn keeps it out of {self.zone_id}: even {how} goes "
                f"{self.depth_m:.2f} m inside ({limits})")

    def to_json(self) -> dict:
        return {"unavoidable_nfz": self.zone_id, "depth_m": round(self.depth_m, 3),
                "best": self.manoeuvre, "depths_m": {k: round(v, 3) for k, v in self.depths_m.items()}}


def manoeuvre_track(position_m: tuple[float, float], course_rad: float, turn: int, *,
                    speed_mps: float, bank_limit_rad: float, bank_rate_rps: float,
                    bank0_rad: float = 0.0, horizon_s: float | None = None,
                    dt_s: float = DT_S) -> np.ndarray:
    """Ground track of one extremal manoeuvre: roll at the rate limit from ``bank0_rad`` to
    wings level (straight on) or to the bank limit (turns), then hold it.

    Parameters
    ----------
    position_m : (float, float)
        Release point, x east and y north, m.
    course_rad : float
        Release course, radians clockwise from north.
    turn : int
        ``0`` straight on, ``-1`` hardest left, ``+1`` hardest right.
    speed_mps : float
        Constant ground speed, m/s.
    bank_limit_rad, bank_rate_rps : float
        Bank limit, rad, and the rate it is reached at, rad/s.
    bank0_rad : float
        Bank at the start, rad, positive right wing down (0: released wings level).
    horizon_s : float, optional
        How long to fly; default :func:`release_horizon_s` plus the roll from ``bank0_rad``.
    dt_s : float
        Integration step, s.

    Returns
    -------
    ndarray, shape (n, 2)
        Positions from the release point on, m.
    """
    if turn not in (-1, 0, 1):
        raise ValueError(f"turn must be -1, 0 or 1, got {turn!r}")
    if not (speed_mps > 0 and 0 < bank_limit_rad < math.pi / 2 and bank_rate_rps > 0 and dt_s > 0):
        raise ValueError("speed_mps, bank_rate_rps and dt_s must be > 0 and bank_limit_rad in (0, pi/2)")
    if not abs(bank0_rad) <= bank_limit_rad:
        raise ValueError(f"bank0_rad {bank0_rad} beyond the bank limit {bank_limit_rad}")
    t_end = horizon_s if horizon_s is not None else release_horizon_s(
        speed_mps=speed_mps, bank_limit_rad=bank_limit_rad, bank_rate_rps=bank_rate_rps) \
        + abs(bank0_rad) / bank_rate_rps
    n = int(math.ceil(t_end / dt_s)) + 1
    t = np.arange(n) * dt_s
    goal = turn * bank_limit_rad
    bank = goal + np.sign(bank0_rad - goal) * np.maximum(abs(bank0_rad - goal) - bank_rate_rps * t, 0.0)
    rate = G_MPS2 * np.tan(bank) / speed_mps
    # Trapezoidal integration of the course rate, then of the velocity.
    course = course_rad + np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * dt_s)])
    vx, vy = speed_mps * np.sin(course), speed_mps * np.cos(course)
    x = position_m[0] + np.concatenate([[0.0], np.cumsum(0.5 * (vx[1:] + vx[:-1]) * dt_s)])
    y = position_m[1] + np.concatenate([[0.0], np.cumsum(0.5 * (vy[1:] + vy[:-1]) * dt_s)])
    return np.column_stack([x, y])


def release_horizon_s(*, speed_mps: float, bank_limit_rad: float, bank_rate_rps: float) -> float:
    """Roll-in time plus half a turn at the bank limit, s: by then a turning aircraft flies
    away from where it was heading."""
    radius_m = speed_mps ** 2 / (G_MPS2 * math.tan(bank_limit_rad))
    return bank_limit_rad / bank_rate_rps + math.pi * radius_m / speed_mps


def best_escape(position_m: tuple[float, float], course_rad: float, zones: Iterable[Zone], *,
                speed_mps: float, bank_limit_rad: float, bank_rate_rps: float,
                bank0_rad: float = 0.0, dt_s: float = DT_S) -> Escape:
    """The manoeuvre of :data:`MANOEUVRES` that goes least deep into the zones.

    Parameters
    ----------
    position_m, course_rad
        The release state: x east, y north, m; course clockwise from north, rad.
    zones : iterable of Zone
        The true no-fly zones known at release.
    speed_mps : float
        Speed of the manoeuvres, m/s (the aircraft's cruise).
    bank_limit_rad, bank_rate_rps : float
        The autopilot's bank limit, rad, and bank-rate limit, rad/s.
    bank0_rad : float
        Bank at the start, rad, positive right wing down (clipped to the limit).
    dt_s : float
        Integration step, s.

    Returns
    -------
    Escape
    """
    zones = list(zones)
    depths: dict[str, float] = {}
    worst: dict[str, str | None] = {}
    for name, turn in zip(MANOEUVRES, (0, -1, 1), strict=True):
        track = manoeuvre_track(position_m, course_rad, turn, speed_mps=speed_mps,
                                bank_limit_rad=bank_limit_rad, bank_rate_rps=bank_rate_rps,
                                bank0_rad=max(-bank_limit_rad, min(bank_limit_rad, bank0_rad)), dt_s=dt_s)
        d, zid = 0.0, None
        for z in zones:
            dz = max(0.0, -float(signed_distances_m(z, track).min()))
            if dz > d:
                d, zid = dz, z.id
        depths[name], worst[name] = d, zid
    best = min(MANOEUVRES, key=lambda k: depths[k])
    return Escape(manoeuvre=best, depth_m=depths[best], zone_id=worst[best], depths_m=depths,
                  bank_limit_deg=math.degrees(bank_limit_rad), bank_rate_dps=math.degrees(bank_rate_rps),
                  speed_mps=speed_mps)
