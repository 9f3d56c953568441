"""Return to base (thesis section 2.2: "UAVs that complete the mission ... return to the
origin of the battlefield"), planned like any other path: roadmap, Dijkstra, line of sight,
fillets.

From an aircraft's state mid-mission (the ``turn_in`` option, on by default) the path starts
with the roll and the minimum-radius turn of :mod:`.start`, from the aircraft's course and
bank: a turn under way goes on at once, a turn the other way first rolls through wings level.
The turn must end on a leg the aircraft can fly on from there: beside the task planner's
start (the turn onto the path from the aircraft's position, :func:`.context.refine_many`),
the path home is planned again from each turn's end and the turn aimed at that path's first
corner, until the corner stays (:data:`AIM_ROUNDS`); a leg that clears the inflated zones
only by less than the roll-out drift (:func:`.start.roll_out_drift_m`) is planned once more
around zones grown by it. Of the starts that fit, the shorter whole path is taken; where
none fits, the path starts along its first leg, and the release check of the
mission (:mod:`cosim.sim.release`) says whether any manoeuvre could have kept clear.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from cosim.errors import NoPlanError
from cosim.planners.decoupled.aircraft_data import bank_ahead_rad, flight_speed_mps, roll_time_s, turn_exit_delay_s
from cosim.planners.decoupled.context import Candidate, Context, make_context, refine_many, roadmap_paths
from cosim.planners.decoupled.heading import initial_direction
from cosim.planners.decoupled.obstacles import known_objects
from cosim.planners.decoupled.start import leads_many, roll_out_drift_m, side_lead
from cosim.planners.path import Path
from cosim.scenario.model import CircleZone, Scenario, Zone

#: Times a start's turn is aimed again at the first corner of the path from its end.
AIM_ROUNDS = 4
#: A first corner that moved less than this between two rounds has stayed, metres.
AIM_TOL_M = 1e-6


def home_candidates(ctx: Context, starts_m: np.ndarray, home_m: np.ndarray,
                    velocities_mps: list[tuple[float, float] | None] | None = None,
                    banks_rad: list[float] | None = None) -> list[Candidate]:
    """A path from each start to ``home_m`` in the snapshot ``ctx``.

    One Dijkstra from the base covers every start (edges are flown both ways); each roadmap
    path is reversed, then shortened and filleted from its start. ``velocities_mps`` and
    ``banks_rad`` (per start, or ``None``) give it the task planner's start with the
    ``turn_in`` option (:func:`.context.refine_many`); without, it starts along its first leg.
    """
    starts = np.asarray(starts_m, dtype=float).reshape(-1, 2)
    if len(starts) == 0:
        return []
    terminals = np.vstack([np.asarray(home_m, dtype=float).reshape(1, 2), starts])
    _, cost, raws = roadmap_paths(ctx, terminals, np.array([0]), 1 + np.arange(len(starts)))
    return refine_many(ctx, [raws[0][k][::-1] for k in range(len(starts))], [float(c) for c in cost[0]],
                       velocities_mps, banks_rad=banks_rad)


def plan_home(scenario: Scenario, start: str | tuple[float, float] | None = None,
              course_rad: float | None = None, *, uav_id: str | None = None,
              position_m: tuple[float, float] | None = None, known_at_s: float = 0.0,
              bank_rad: float = 0.0, roll_rate_rps: float = 0.0) -> Path:
    """The path from a UAV (or any point) to the scenario's base (``Scenario.home_m``).

    Parameters
    ----------
    scenario : Scenario
        The snapshot: its zones and threats are avoided, its UAVs and targets shape the roadmap.
    start : str or (float, float), optional
        A UAV id (plan from its position in ``scenario``) or a point, metres (e.g. a UAV's
        current position mid-mission). ``uav_id=`` and ``position_m=`` say the same by name.
    course_rad : float, optional
        Current course, radians clockwise from north. With the ``turn_in`` option the path
        starts with a turn from it (see the module docstring); otherwise, or without a
        course, along its first leg.
    known_at_s : float
        Objects with ``appears_s`` up to this time are known.
    bank_rad : float
        Current bank, radians, positive right wing down (turning right); 0: wings level.
    roll_rate_rps : float
        Current roll rate, rad/s, positive rolling right (:func:`.aircraft_data.bank_ahead_rad`).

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
    _check_ends(zones, start_m, home, who)
    pts = [u.position_m for u in scenario.uavs] + [t.position_m for t in scenario.targets
                                                   if t.appears_s <= known_at_s]
    box = np.array(pts + [tuple(start_m)], dtype=float).reshape(-1, 2)
    # The roll-in's length is speed x roll time: the speed flown (the aircraft's cruise, as in
    # the task plan's start), else the UAV's given speed or the fastest one's.
    speed = flight_speed_mps(scenario) or (scenario.uav(uav_id).speed_mps if uav_id
                                           else max((u.speed_mps for u in scenario.uavs), default=0.0))

    def context(zs: tuple[Zone, ...]) -> Context:
        return make_context(zs, threats, opts, box, np.vstack([start_m, home]), [who, "the base"],
                            roll_time_s(scenario), speed, turn_exit_delay_s(scenario))

    ctx = context(zones)
    cand = home_candidates(ctx, start_m[None, :], home)[0]
    if cand.path is None:
        raise NoPlanError(f"no flyable path home from {who}: " + "; ".join(cand.notes))
    if course_rad is None or not opts.turn_in or not speed > 0:
        return cand.path
    velocity = (speed * math.sin(course_rad), speed * math.cos(course_rad))
    bank_rad = bank_ahead_rad(scenario, bank_rad, roll_rate_rps)
    drift = roll_out_drift_m(speed, ctx.roll_s, opts.min_turn_radius_m)
    routes = [ctx] + ([context(_grown(zones, drift, opts.inflate))] if drift > 0 else [])
    # The task planner's start (the turn onto the path from the aircraft's position, that path
    # tightened again from the turn's end) beside the aimed turns; the shorter that starts
    # along the course wins.
    direct = home_candidates(ctx, start_m[None, :], home, [velocity], [bank_rad])[0].path
    fits = [p for p in (direct, _turned(ctx, routes, cand.shortened_m, home, velocity, bank_rad))
            if p is not None and _along(p, velocity)]
    return min(fits, key=lambda p: p.length_m) if fits else cand.path


def _along(path: Path, velocity_mps: tuple[float, float]) -> bool:
    """Whether ``path`` starts along ``velocity_mps`` (a start that fits, not the fallback
    along the first leg)."""
    d = initial_direction(path)
    return d is not None and bool(np.allclose(d, np.asarray(velocity_mps) / math.hypot(*velocity_mps), atol=1e-6))


def _check_ends(zones: tuple[Zone, ...], start_m: np.ndarray, home_m: np.ndarray, who: str) -> None:
    """Raise :class:`NoPlanError` when the start or the base lies in a zone."""
    for z in zones:
        if z.signed_distance_m(tuple(start_m)) <= 0.0:
            raise NoPlanError(f"{who} lies inside no-fly zone {z.id}: no path home")
        if z.signed_distance_m(tuple(home_m)) <= 0.0:
            raise NoPlanError(f"the base ({home_m[0]:g}, {home_m[1]:g}) lies inside no-fly zone {z.id}")


def _turned(ctx: Context, routes: list[Context], polyline_m: np.ndarray, home_m: np.ndarray,
            velocity_mps: tuple[float, float], bank_rad: float) -> Path | None:
    """The shorter of the paths that start with the turn to the left and to the right
    (:func:`_aimed`), each planned on in the first of ``routes`` that gives one that fits;
    ``None`` when neither side fits."""
    best = None
    for side in (1.0, -1.0):
        for route_ctx in routes:
            path = _aimed(ctx, route_ctx, polyline_m, home_m, velocity_mps, bank_rad, side)
            if path is not None:
                if best is None or path.length_m < best.length_m:
                    best = path
                break
    return best


def _aimed(ctx: Context, route_ctx: Context, polyline_m: np.ndarray, home_m: np.ndarray,
           velocity_mps: tuple[float, float], bank_rad: float, side: float) -> Path | None:
    """The path home that starts with the turn to ``side`` (+1 left, -1 right) from the
    aircraft's state (``polyline_m[0]``, ``velocity_mps``, ``bank_rad``), the rest planned
    in ``route_ctx`` from the turn's end, the turn aimed at its first corner; ``None`` when
    the corner does not stay within :data:`AIM_ROUNDS` or the turn (tested in ``ctx``: the
    roll and arc out of the true zones, the leg on out of the inflated ones grown by the
    roll-out drift) does not fit."""
    opts = ctx.opts
    poly = np.asarray(polyline_m, dtype=float)
    for _ in range(AIM_ROUNDS):
        lead = side_lead(poly, velocity_mps, opts.min_turn_radius_m, ctx.roll_s, side, bank_rad, ctx.exit_delay_s)
        if lead is None:
            return None
        rest = home_candidates(route_ctx, lead.rest_m[:1], home_m)[0]
        if rest.path is None:
            return None
        aimed = np.vstack([poly[:1], rest.shortened_m[1:]])
        if np.allclose(aimed[1], poly[1], rtol=0.0, atol=AIM_TOL_M):
            clear = leads_many([aimed], [velocity_mps], opts.min_turn_radius_m, ctx.roll_s, ctx.obst, [bank_rad],
                               ctx.exit_delay_s)[0]
            if any(np.allclose(ld.rest_m[0], lead.rest_m[0], rtol=0.0, atol=AIM_TOL_M) for ld in clear):
                return Path(lead.segments + rest.path.segments)
            return None
        poly = aimed
    return None


def _grown(zones: tuple[Zone, ...], margin_m: float, inflate: float) -> tuple[Zone, ...]:
    """The zones with each circle's inflated radius ``inflate * r`` grown by ``margin_m``
    (polygons as they are, as in the lead's own test, :func:`.start.leads_many`)."""
    return tuple(replace(z, radius_m=z.radius_m + margin_m / inflate) if isinstance(z, CircleZone) else z
                 for z in zones)
