"""The time schedule of a plan with time steps (the combined MILP): what the follower is
told to fly when, and where the plan says the aircraft should be at a time.

The MILP fixes a position at every time step; the leg between two steps is flown at its
length over the step's duration. Those speeds are clamped to the aircraft's level-flight
envelope (each clamp is reported before the flight by :mod:`cosim.testing.checks`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cosim.planners.path import Path


@dataclass(frozen=True)
class SpeedClamp:
    """A planned leg speed outside the envelope, and what is flown instead (m/s)."""

    step: int
    planned_mps: float
    flown_mps: float


def leg_speeds_mps(path: Path, times_s: np.ndarray) -> np.ndarray:
    """Speed of each leg of ``path`` between its time steps, m/s.

    Raises
    ------
    ValueError
        If there is not one time per leg end, or the times do not increase.
    """
    t = np.asarray(times_s, dtype=float)
    if len(t) != len(path.segments) + 1:
        raise ValueError(f"{len(t)} times for {len(path.segments)} legs")
    dt = np.diff(t)
    if not np.all(dt > 0):
        raise ValueError("time steps must increase")
    return np.array([seg.length_m for seg in path.segments]) / dt


def clamped_speeds(speeds_mps: np.ndarray, min_mps: float, max_mps: float
                   ) -> tuple[np.ndarray, list[SpeedClamp]]:
    """The speeds clamped to ``[min_mps, max_mps]`` and every clamp made."""
    flown = np.clip(speeds_mps, min_mps, max_mps)
    clamps = [SpeedClamp(i, float(v), float(f))
              for i, (v, f) in enumerate(zip(speeds_mps, flown, strict=True)) if v != f]
    return flown, clamps


def planned_time_s(path: Path, times_s: np.ndarray, s_m: float) -> float:
    """Planned time at distance ``s_m`` along ``path``, s (the arc length mapped through the
    steps' times)."""
    ends = np.concatenate([[0.0], np.cumsum([seg.length_m for seg in path.segments])])
    return float(np.interp(s_m, ends, times_s))


@dataclass(frozen=True)
class Schedule:
    """A planned path with its time steps, flown from ``t0_s`` (the plan's hand-over).

    Attributes
    ----------
    t0_s : float
        Simulated time the path was handed over, s.
    path : Path
        The planned path (one leg per step).
    waypoints_m : ndarray, shape (N, 2)
        The planned positions at the steps, metres.
    times_s : ndarray, shape (N,)
        The steps' times from the hand-over, s.
    """

    t0_s: float
    path: Path
    waypoints_m: np.ndarray
    times_s: np.ndarray

    def position_m(self, t_s: float) -> tuple[float, float]:
        """Planned position at simulated time ``t_s``, metres."""
        t = t_s - self.t0_s
        return (float(np.interp(t, self.times_s, self.waypoints_m[:, 0])),
                float(np.interp(t, self.times_s, self.waypoints_m[:, 1])))
