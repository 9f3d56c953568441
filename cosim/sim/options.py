"""Options of a co-simulation run."""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

from cosim.flight.autopilot import Gains
from cosim.flight.guidance import GUIDANCE_LAWS
from cosim.scenario.wind import Wind

NFZ_POLICIES = ("crash", "fly-through")
AFTER_CHOICES = ("stop", "loiter", "return")


@dataclass(frozen=True)
class FlyOptions:
    """How a plan is flown.

    Attributes
    ----------
    rate_hz : float or None
        JSBSim step rate; ``None`` takes the aircraft's recommended rate (120 Hz for mav85).
    guidance_hz : float
        Rate of the guidance, the online checks and the metrics track.
    pose_rate_hz : float
        Rate of the recorded poses and states in the MCAP log.
    time_limit_s : float or None
        Simulated-time limit; ``None`` derives it from the plan (twice the planned time
        at cruise plus 30 s).
    nfz_policy : str
        ``"crash"``: a UAV entering a true no-fly zone is lost (the thesis);
        ``"fly-through"``: it flies on and the incursion is only measured.
    after : str or None
        After the last target: ``"stop"`` (the flight ends, the thesis's comparison),
        ``"loiter"`` (orbit the last target for ``loiter_s``) or ``"return"`` (fly home);
        ``None`` takes the scenario's ``mission.after``.
    loiter_s : float
        Loiter time after the last target with ``after="loiter"``, s.
    wind : Wind or None
        Steady wind and turbulence.
    seed : int
        Seed of every random draw (turbulence, mission events).
    gains : Gains or None
        Autopilot gains of every UAV; ``None`` reads ``autopilot.yaml`` of the aircraft
        folder. For what-if and regression runs (e.g. a deliberately detuned autopilot).
    guidance : str
        The path follower: ``"l1"`` (default; gains from the aircraft's ``guidance.yaml``)
        or ``"vector-field"``.
    """

    rate_hz: float | None = None
    guidance_hz: float = 40.0
    pose_rate_hz: float = 20.0
    time_limit_s: float | None = None
    nfz_policy: str = "crash"
    after: str | None = None
    loiter_s: float = 10.0
    wind: Wind | None = None
    seed: int = 0
    gains: Gains | None = None
    guidance: str = "l1"

    def __post_init__(self) -> None:
        if self.nfz_policy not in NFZ_POLICIES:
            raise ValueError(f"nfz_policy must be one of {NFZ_POLICIES}, got {self.nfz_policy!r}")
        if self.after is not None and self.after not in AFTER_CHOICES:
            raise ValueError(f"after must be one of {AFTER_CHOICES}, got {self.after!r}")
        if self.guidance not in GUIDANCE_LAWS:
            raise ValueError(f"guidance must be one of {GUIDANCE_LAWS}, got {self.guidance!r}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, numbers.Integral) or self.seed < 0:
            # numpy's generators take no negative seed; refused here, not at the first draw mid-run
            raise ValueError(f"seed must be a whole number of at least 0, got {self.seed!r}")
        self._check_numbers()
        # Records of the wrong type failed mid-run (an AttributeError, after the log was made).
        for name, kind in (("wind", Wind), ("gains", Gains)):
            value = getattr(self, name)
            if value is not None and not isinstance(value, kind):
                raise ValueError(f"{name} must be a {kind.__module__}.{kind.__name__} or None, "
                                 f"got {type(value).__name__}")

    def _check_numbers(self) -> None:
        """Rates and times are numbers (their ranges are checked by :mod:`cosim.sim.inputs`)."""
        for name in ("rate_hz", "guidance_hz", "pose_rate_hz", "time_limit_s", "loiter_s"):
            value = getattr(self, name)
            if value is None and name in ("rate_hz", "time_limit_s"):
                continue
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise ValueError(f"{name} must be a number, got {type(value).__name__} {value!r}")
        for name in ("guidance_hz", "pose_rate_hz"):
            if getattr(self, name) <= 0:
                raise ValueError(f"{name} must be positive")
        if not (math.isfinite(self.loiter_s) and self.loiter_s >= 0):
            raise ValueError(f"loiter_s must be a finite number of at least 0 s, got {self.loiter_s!r}")
