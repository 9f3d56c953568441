"""Wind for the flight model: a steady vector plus optional Dryden turbulence."""

from __future__ import annotations

from dataclasses import dataclass

#: MIL-F-8785C low-altitude turbulence: wind speed at 6 m (20 ft) for each intensity, m/s
#: (15, 30 and 45 knots).
TURBULENCE_W20_MPS = {"light": 7.72, "moderate": 15.43, "severe": 23.15}


@dataclass(frozen=True)
class Wind:
    """Steady wind and turbulence.

    Attributes
    ----------
    east_mps, north_mps, down_mps : float
        Velocity of the air over the ground (the direction it blows *to*), m/s.
    turbulence : str, float or None
        ``"light"``, ``"moderate"`` or ``"severe"`` (MIL-F-8785C), or the wind speed at 6 m
        of the Dryden model in m/s; ``None`` or 0 for none.
    seed : int or None
        Seed of JSBSim's random generator, for repeatable turbulence.
    """

    east_mps: float = 0.0
    north_mps: float = 0.0
    down_mps: float = 0.0
    turbulence: str | float | None = None
    seed: int | None = None

    def __post_init__(self) -> None:
        t = self.turbulence
        if isinstance(t, str) and t not in TURBULENCE_W20_MPS:
            raise ValueError(f"turbulence must be one of {sorted(TURBULENCE_W20_MPS)} or m/s, "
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
