"""The wind of a scenario or a run: a steady vector, discrete gusts and Dryden turbulence.

One record for the scenario's ``wind:`` section, the ``cosim fly --wind/--turbulence/--gust``
options and the flight model: :class:`cosim.flight.vehicle.Vehicle` builds JSBSim's wind,
turbulence and cosine gusts from it. The checks (turbulence levels, gusts one after another)
live here once; the loader reports their failures with the field that caused them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

#: MIL-F-8785C low-altitude turbulence: wind speed at 6 m (20 ft) for each intensity, m/s
#: (15, 30 and 45 knots).
TURBULENCE_W20_MPS = {"light": 7.72, "moderate": 15.43, "severe": 23.15}
#: The named intensities, mildest first.
TURBULENCE_LEVELS = tuple(TURBULENCE_W20_MPS)


@dataclass(frozen=True)
class Gust:
    """A discrete gust of the "1 - cos" shape (MIL-F-8785C), flown by JSBSim's cosine gust.

    The gust velocity rises from zero to its full value over ``rise_s`` as
    ``(1 - cos(pi t / rise_s)) / 2``, holds for ``hold_s`` and falls back over ``fall_s``;
    it adds to the steady wind and the turbulence. The flight model starts it at the step
    nearest ``start_s``.

    Attributes
    ----------
    start_s : float
        Simulated time the gust starts, s after release.
    east_mps, north_mps, down_mps : float
        Full gust velocity (the direction the air moves to), m/s.
    rise_s, hold_s, fall_s : float
        Durations of the rise, the steady part and the fall, s.
    """

    start_s: float
    east_mps: float = 0.0
    north_mps: float = 0.0
    down_mps: float = 0.0
    rise_s: float = 1.0
    hold_s: float = 1.0
    fall_s: float = 1.0

    def __post_init__(self) -> None:
        values = (self.start_s, self.east_mps, self.north_mps, self.down_mps, self.rise_s,
                  self.hold_s, self.fall_s)
        if not all(math.isfinite(v) for v in values):
            raise ValueError("gust values must be finite")
        if self.start_s < 0:
            raise ValueError(f"gust start_s must be >= 0 s, got {self.start_s}")
        # JSBSim divides by the rise and fall times; a zero hold is a plain 1 - cos pulse.
        if not (self.rise_s > 0 and self.fall_s > 0 and self.hold_s >= 0):
            raise ValueError("gust rise_s and fall_s must be > 0 s and hold_s >= 0 s")

    @property
    def end_s(self) -> float:
        """When the gust has died away, s."""
        return self.start_s + self.rise_s + self.hold_s + self.fall_s

    @property
    def speed_mps(self) -> float:
        """Full gust speed, m/s."""
        return math.sqrt(self.east_mps ** 2 + self.north_mps ** 2 + self.down_mps ** 2)

    def velocity_mps(self, t_s: float) -> tuple[float, float, float]:
        """The gust's (east, north, down) velocity at simulated time ``t_s``, m/s."""
        t = t_s - self.start_s
        if t <= 0 or t >= self.rise_s + self.hold_s + self.fall_s:
            f = 0.0
        elif t < self.rise_s:
            f = 0.5 * (1.0 - math.cos(math.pi * t / self.rise_s))
        elif t <= self.rise_s + self.hold_s:
            f = 1.0
        else:
            f = 0.5 * (1.0 + math.cos(math.pi * (t - self.rise_s - self.hold_s) / self.fall_s))
        return (f * self.east_mps, f * self.north_mps, f * self.down_mps)


@dataclass(frozen=True)
class Wind:
    """Steady wind, discrete gusts and turbulence.

    Attributes
    ----------
    east_mps, north_mps, down_mps : float
        Velocity of the air over the ground (the direction it blows *to*), m/s.
    turbulence : str, float or None
        ``"light"``, ``"moderate"`` or ``"severe"`` (MIL-F-8785C), or the wind speed at 6 m
        of the Dryden model in m/s; ``None`` or 0 for none.
    seed : int or None
        Seed of JSBSim's random generator, for repeatable turbulence.
    gusts : tuple of Gust
        Discrete gusts, in time order and one at a time (JSBSim flies one cosine gust at
        a time: a second one would restart the first).
    """

    east_mps: float = 0.0
    north_mps: float = 0.0
    down_mps: float = 0.0
    turbulence: str | float | None = None
    seed: int | None = None
    gusts: tuple[Gust, ...] = ()

    def __post_init__(self) -> None:
        i = overlapping_gust(self.gusts)
        if i is not None:
            raise ValueError(f"gusts[{i}]: {gust_overlap_text(self.gusts, i)}")
        t = self.turbulence
        if isinstance(t, str) and t not in TURBULENCE_W20_MPS:
            raise ValueError(f"turbulence must be one of {', '.join(TURBULENCE_LEVELS)} or m/s, "
                             f"not {t!r}")
        if isinstance(t, (int, float)) and not isinstance(t, bool) and t < 0:
            raise ValueError("turbulence intensity must be >= 0 m/s")

    @property
    def turbulence_w20_mps(self) -> float:
        """Dryden wind speed at 6 m, m/s (0 without turbulence)."""
        t = self.turbulence
        if t is None:
            return 0.0
        if isinstance(t, str):
            return TURBULENCE_W20_MPS[t]
        return float(t)

    def velocity_mps(self, t_s: float) -> tuple[float, float, float]:
        """Steady wind plus the gusts at ``t_s`` (no turbulence), (east, north, down) m/s."""
        e, n, d = self.east_mps, self.north_mps, self.down_mps
        for g in self.gusts:
            ge, gn, gd = g.velocity_mps(t_s)
            e, n, d = e + ge, n + gn, d + gd
        return (e, n, d)



def overlapping_gust(gusts: Sequence[Gust]) -> int | None:
    """Index of the first gust that starts before the previous one ends, or ``None``.

    JSBSim flies one cosine gust at a time: a second one would restart the first.
    """
    for i in range(1, len(gusts)):
        if gusts[i].start_s < gusts[i - 1].end_s:
            return i
    return None


def gust_overlap_text(gusts: Sequence[Gust], i: int) -> str:
    """Why gust ``i`` (see :func:`overlapping_gust`) is refused."""
    return (f"starts at {gusts[i].start_s:g} s, before gust {i - 1} ends at {gusts[i - 1].end_s:g} s "
            "(gusts come one after another)")
