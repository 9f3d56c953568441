"""Return to base (thesis section 2.2: "UAVs that complete the mission ... return to the
origin of the battlefield"), planned like any other path: roadmap, Dijkstra, line of sight,
fillets."""

from __future__ import annotations

import math

import numpy as np

from cosim.errors import NoPlanError
from cosim.planners.decoupled.context import Candidate, Context, make_context, refine_many, roadmap_paths
from cosim.planners.decoupled.obstacles import known_objects
from cosim.planners.decoupled.start import roll_time_s
from cosim.planners.path import Path
from cosim.scenario.model import Scenario


def home_candidates(ctx: Context, starts_m: np.ndarray, home_m: np.ndarray,
                    velocities_mps: list[tuple[float, float] | None] | None = None) -> list[Candidate]:
    """A path from each start to ``home_m`` in the snapshot ``ctx``.

    One Dijkstra from the base covers every start (edges are flown both ways); each roadmap
    path is reversed, then shortened and filleted from its start. ``velocities_mps`` (a
    direction per start, or ``None``) serve the ``turn_in`` option.
    """
    starts = np.asarray(starts_m, dtype=float).reshape(-1, 2)
    if len(starts) == 0:
        return []
    terminals = np.vstack([np.asarray(home_m, dtype=float).reshape(1, 2), starts])
    _, cost, raws = roadmap_paths(ctx, terminals, np.array([0]), 1 + np.arange(len(starts)))
    return refine_many(ctx, [raws[0][k][::-1] for k in range(len(starts))], [float(c) for c in cost[0]],
                       velocities_mps)


def plan_home(scenario: Scenario, start: str | tuple[float, float] | None = None,
              course_rad: float | None = None, *, uav_id: str | None = None,
              position_m: tuple[float, float] | None = None, known_at_s: float = 0.0) -> Path:
    """The path from a UAV (or any point) to the scenario's base (``Scenario.home_m``).

    Parameters
    ----------
    scenario : Scenario
        The snapshot: its zones and threats are avoided, its UAVs and targets shape the roadmap.
    start : str or (float, float), optional
        A UAV id (plan from its position in ``scenario``) or a point, metres (e.g. a UAV's
        current position mid-mission). ``uav_id=`` and ``position_m=`` say the same by name.
    course_rad : float, optional
        Current course, radians clockwise from north. Used for a turn-in arc when the
        ``turn_in`` option is set; otherwise the path starts along its first leg.
    known_at_s : float
        Objects with ``appears_s`` up to this time are known.

    Raises
    ------
    NoPlanError
        The start or the base lies in a no-fly zone, or no flyable path joins them.
    """
    if isinstance(start, str):
        uav_id = start
    elif start is not None:
        position_m = (float(start[0]), float(start[1]))
    if position_m is None:
        if uav_id is None:
            raise ValueError("give a UAV id or a start position")
        position_m = scenario.uav(uav_id).position_m
    who = uav_id or f"({position_m[0]:g}, {position_m[1]:g})"
    opts = scenario.planner.decoupled
    zones, threats = known_objects(scenario, known_at_s)
    home = np.array(scenario.home_m, dtype=float)
    start_m = np.array(position_m, dtype=float)
    for z in zones:
        if z.signed_distance_m(tuple(start_m)) <= 0.0:
            raise NoPlanError(f"{who} lies inside no-fly zone {z.id}: no path home")
        if z.signed_distance_m(tuple(home)) <= 0.0:
            raise NoPlanError(f"the base ({home[0]:g}, {home[1]:g}) lies inside no-fly zone {z.id}")
    pts = [u.position_m for u in scenario.uavs] + [t.position_m for t in scenario.targets
                                                   if t.appears_s <= known_at_s]
    box = np.array(pts + [tuple(start_m)], dtype=float).reshape(-1, 2)
    ctx = make_context(zones, threats, opts, box, np.vstack([start_m, home]), [who, "the base"],
                       roll_time_s(scenario), max((u.speed_mps for u in scenario.uavs), default=0.0))
    vel = None
    if course_rad is not None:
        # The roll-in's length is speed x roll time: the UAV's speed, or the fastest one's.
        speed = scenario.uav(uav_id).speed_mps if uav_id else max((u.speed_mps for u in scenario.uavs), default=0.0)
        vel = (speed * math.sin(course_rad), speed * math.cos(course_rad))
    cand = home_candidates(ctx, start_m[None, :], home, [vel])[0]
    if cand.path is None:
        raise NoPlanError(f"no flyable path home from {who}: " + "; ".join(cand.notes))
    return cand.path
