"""The partially decoupled planner (thesis Chapter 2, ``path_planning.m``).

Roadmap, cheapest paths, line of sight, fillets and updated costs for every UAV-target pair,
then the allocation, then a path home for every UAV. Everything computed on the way is kept
in ``Plan.details`` as plain lists (see :mod:`cosim.planners.decoupled.details`).
"""

from __future__ import annotations

import sys
import time
from array import array
from collections.abc import Callable
from itertools import pairwise

import numpy as np

from cosim.errors import NoPlanError
from cosim.planners.decoupled.aircraft_data import bank_ahead_rad, flight_velocities, roll_time_s, turn_exit_delay_s
from cosim.planners.decoupled.allocation import Slots, assign_multi, assign_one_per_uav, make_slots
from cosim.planners.decoupled.context import Candidate, Context, make_context, refine_many, roadmap_graph
from cosim.planners.decoupled.details import build_details
from cosim.planners.decoupled.heading import course_note, junction_note
from cosim.planners.decoupled.home import home_candidates
from cosim.planners.decoupled.obstacles import known_objects
from cosim.planners.decoupled.paths import ALTERNATIVES, Graph, routes_from
from cosim.planners.path import Path
from cosim.planners.plan import Plan, UavPlan
from cosim.scenario.model import DecoupledOptions, Scenario, Target, Uav, Zone

#: Plans taking longer than this report their progress, seconds.
PROGRESS_AFTER_S = 2.0
#: Candidate paths refined together (at least one source's).
REFINE_CHUNK = 250
#: Up to this many UAV-target (and target-target) pairs, every candidate path is kept for the
#: plan's details; above it, only each pair's cost until the allocation, and the chosen ones.
RECORDED_CANDIDATES = 2500


def _stderr(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def check_terminals(uavs: tuple[Uav, ...], targets: tuple[Target, ...], zones: tuple[Zone, ...]) -> None:
    """No plan can start or end inside a true no-fly zone."""
    for kind, objs in (("UAV", uavs), ("target", targets)):
        for o in objs:
            for z in zones:
                if z.signed_distance_m(o.position_m) <= 0.0:
                    raise NoPlanError(f"{kind} {o.id} at ({o.position_m[0]:g}, {o.position_m[1]:g}) "
                                      f"lies inside no-fly zone {z.id}")


def _infeasible_reason(cost: np.ndarray, uav_ids: list[str], target_ids: list[str]) -> None:
    """Name the target no UAV reaches, or the UAV that reaches no target."""
    if np.isfinite(cost).all():
        return
    for j, tid in enumerate(target_ids):
        if not np.isfinite(cost[:, j]).any():
            raise NoPlanError(f"no flyable path reaches target {tid} (enclosed by no-fly zones, "
                              "or every roadmap path crosses one)")
    for i, uid in enumerate(uav_ids):
        if not np.isfinite(cost[i]).any():
            raise NoPlanError(f"UAV {uid} is boxed in: no flyable path to any target")


def _allocate(opts: DecoupledOptions, uavs: tuple[Uav, ...], ptargets: list[Target], planned: list[int],
              slots: Slots | None, pair_cost: np.ndarray, cost: np.ndarray) -> list[tuple[int, ...]]:
    """Target sequence per UAV (indices into ``ptargets``); ``pair_cost`` has a row per source
    (the UAVs, then for ``multi`` the targets), ``cost`` the UAVs' rows."""
    nu, npt = cost.shape
    if npt == 0:
        return [() for _ in uavs]
    # A snapshot may carry a UAV at (near) zero speed: keep the completion times finite.
    speed = np.maximum(np.array([u.speed_mps for u in uavs], dtype=float), 1e-6)
    if opts.allocation != "multi":
        _infeasible_reason(cost, [u.id for u in uavs], [t.id for t in ptargets])
        col = [planned.index(k) for k in slots.slots]  # type: ignore[union-attr]
        cs = cost[:, col]
        choice = assign_one_per_uav(cs, cs / speed[:, None], opts.objective)
        return [(col[int(s)],) for s in choice]
    for j, t in enumerate(ptargets):
        if not np.isfinite(cost[:, j]).any():
            raise NoPlanError(f"no flyable path reaches target {t.id} (enclosed by no-fly zones, "
                              "or every roadmap path crosses one)")
    legs = pair_cost[nu:]
    return assign_multi(cost, legs, speed, opts.max_tasks_per_uav, opts.objective)


def _chunk_routes(ctx: Context, graph: Graph, sources: np.ndarray, goals: np.ndarray, chunk: list[tuple[int, int]]
                  ) -> tuple[list[np.ndarray], list[float], list[list[np.ndarray]] | None]:
    """Roadmap route, its cost and (Voronoi) its alternatives for each pair (source row, goal
    column) of ``chunk``. They are found a source at a time (to every goal: its alternatives
    depend on all its routes) and only the chunk's are kept, so that no route of every pair
    is held at once."""
    wanted: dict[int, list[int]] = {}
    for i, j in chunk:
        wanted.setdefault(i, []).append(j)
    found: dict[tuple[int, int], tuple[np.ndarray, float, list[np.ndarray]]] = {}
    voronoi = ctx.opts.roadmap == "voronoi"
    for i, js in wanted.items():
        rcost, routes = routes_from(graph, int(sources[i]), goals, ALTERNATIVES if voronoi else 0)
        costs = rcost.tolist()
        found.update(((i, j), (routes[j][0], costs[j], routes[j][1:])) for j in js)
    got = [found[q] for q in chunk]
    return [r for r, _, _ in got], [c for _, c, _ in got], [a for _, _, a in got] if voronoi else None


class _KeptRoutes:
    """Each pair's chosen roadmap route (as node indices, 4 bytes a node) and its roadmap
    cost, so that a chosen leg is refined again from its route alone.

    :func:`.context.refine_many` with the chosen route and no alternatives gives the same
    candidate as with them: each route is shortened and tightened on its own, and the chosen
    one's results are what the comparison computed.
    """

    def __init__(self, graph: Graph, shape: tuple[int, int]) -> None:
        self.nodes_m = graph.nodes_m
        # Any node at a route point's position gives that position back: the nodes by
        # position (as complex numbers, which sort natively), found by bisection.
        z = graph.nodes_m[:, 0] + 1j * graph.nodes_m[:, 1]
        self._order = np.argsort(z, kind="stable")
        self._sorted = z[self._order]
        self._nodes = array("i")
        self._start = np.zeros(shape, dtype=np.int64)
        self._stop = np.zeros(shape, dtype=np.int64)
        self._cost = np.full(shape, np.inf)

    def add(self, pairs: list[tuple[int, int]], cands: list[Candidate]) -> None:
        """Keep each candidate's route and roadmap cost for its pair (source row, goal column)."""
        if not pairs:
            return
        n = np.array([len(c.raw_m) for c in cands], dtype=np.int64)
        pts = np.concatenate([np.asarray(c.raw_m, dtype=float).reshape(-1, 2) for c in cands])
        at = self._order[np.searchsorted(self._sorted, pts[:, 0] + 1j * pts[:, 1])] if len(pts) else pts[:, 0]
        rows, cols = np.array(pairs, dtype=np.int64).T
        self._start[rows, cols] = len(self._nodes) + np.cumsum(n) - n
        self._stop[rows, cols] = len(self._nodes) + np.cumsum(n)
        self._cost[rows, cols] = [c.roadmap_cost for c in cands]
        self._nodes.extend(at.astype(np.int32).tolist())

    def get(self, pairs: list[tuple[int, int]]) -> tuple[list[np.ndarray], list[float]]:
        """The kept routes' node positions and roadmap costs of ``pairs``."""
        nodes = np.frombuffer(self._nodes, dtype=np.int32) if len(self._nodes) else np.zeros(0, dtype=np.int32)
        return ([self.nodes_m[nodes[self._start[q]:self._stop[q]]] for q in pairs],
                [float(self._cost[q]) for q in pairs])


def _uav_route(u: Uav, target_ids: list[str], chain: list[Candidate], back: Candidate | None,
               home: np.ndarray, end: np.ndarray, turn_in: bool
               ) -> tuple[Path, tuple[float, ...], list[str]]:
    """One UAV's path (its legs joined, or its path home when it has no target), the distance
    along it to each target and its notes."""
    notes: list[str] = []
    if target_ids:
        path = Path(tuple(s for c in chain for s in c.path.segments))  # type: ignore[union-attr]
        s_m = tuple(np.cumsum([c.length_m for c in chain]).tolist())
        for k, c in enumerate(chain):
            where = u.id if k == 0 else target_ids[k - 1]
            notes.extend(f"{where} -> {target_ids[k]}: {n}" for n in c.notes)
            if k > 0:
                jn = junction_note(chain[k - 1].path, c.path, target_ids[k - 1])  # type: ignore[arg-type]
                if jn:
                    notes.append(jn)
    else:
        s_m = ()
        notes.append("no target assigned: the path leads home")
        if back is not None and back.path is not None:
            path = back.path
        else:
            path = Path.polyline([u.position_m])
            notes.append(f"no flyable path home to ({home[0]:g}, {home[1]:g}) from "
                         f"({end[0]:.1f}, {end[1]:.1f}): it stays at its start")
    if not turn_in:
        cn = course_note(path, u.velocity_mps)
        if cn:
            notes.append(cn)
    return path, s_m, notes


def plan_decoupled(scenario: Scenario, *, known_at_s: float = 0.0,
                   progress: Callable[[str], None] | None = None) -> Plan:
    """Plan ``scenario`` with the partially decoupled method.

    Parameters
    ----------
    scenario : Scenario
        The snapshot to plan (positions, remaining targets, known zones and threats).
    known_at_s : float
        Objects with ``appears_s`` up to this time are known; later pop-ups are not.
    progress : callable, optional
        Receives a line after each chunk of :data:`REFINE_CHUNK` refined paths once planning
        has taken longer than :data:`PROGRESS_AFTER_S` (default: standard error).

    Returns
    -------
    Plan
        ``cost_m`` is the thesis's mission cost (Table 3): path lengths to the last target.

    Raises
    ------
    NoPlanError
        A UAV or target inside a zone, a target no UAV can reach, a UAV boxed in.
    """
    t0 = time.perf_counter()
    opts = scenario.planner.decoupled
    zones, threats = known_objects(scenario, known_at_s)
    targets = tuple(t for t in scenario.targets if t.appears_s <= known_at_s)
    uavs = scenario.uavs
    check_terminals(uavs, targets, zones)
    nu = len(uavs)
    multi = opts.allocation == "multi"
    slots = None if multi else make_slots(targets, nu)
    planned = list(range(len(targets))) if multi else sorted(set(slots.slots))  # type: ignore[union-attr]
    ptargets = [targets[k] for k in planned]
    npt = len(ptargets)
    uav_xy = np.array([u.position_m for u in uavs], dtype=float).reshape(-1, 2)
    tgt_xy = np.array([t.position_m for t in ptargets], dtype=float).reshape(-1, 2)
    home = np.array(scenario.home_m, dtype=float)
    terminals = np.concatenate([uav_xy, tgt_xy])
    names = [u.id for u in uavs] + [t.id for t in ptargets]
    # The turn-in is planned at the speed flown (the aircraft's cruise), not the given one.
    flown = flight_velocities(scenario)
    banks = [bank_ahead_rad(scenario, u.bank_rad, u.roll_rate_rps) for u in uavs]
    ctx = make_context(zones, threats, opts, terminals, np.concatenate([terminals, home[None, :]]),
                       names + ["the base"], roll_time_s(scenario),
                       max((float(np.hypot(*v)) for v in flown), default=0.0), turn_exit_delay_s(scenario))

    sources = np.arange(nu + npt) if multi else np.arange(nu)
    goals = nu + np.arange(npt)
    graph = roadmap_graph(ctx, terminals)
    pairs = [(i, j) for i in range(len(sources)) for j in range(npt) if i != nu + j]

    def refined(chunk: list[tuple[int, int]],
                routes: tuple[list[np.ndarray], list[float], list[list[np.ndarray]] | None] | None = None
                ) -> list[Candidate]:
        """The candidates of ``chunk``'s pairs (``routes``: from :func:`_chunk_routes` if not given)."""
        raws, rcost, alts = routes or _chunk_routes(ctx, graph, sources, goals, chunk)
        return refine_many(ctx, raws, rcost, [flown[i] if i < nu else None for i, _ in chunk], alts,
                           [banks[i] if i < nu else 0.0 for i, _ in chunk])

    keep_all = len(pairs) <= RECORDED_CANDIDATES
    pair_cost = np.full((len(sources), npt), np.inf)
    kept = _KeptRoutes(graph, pair_cost.shape)
    cands: dict[tuple[int, int], Candidate] = {}
    # In chunks of whole sources: each path is refined on its own, so the chunks change
    # nothing but the memory held at once and how often a long plan reports.
    per_source = max(1, REFINE_CHUNK // max(npt, 1))
    done = 0
    for s0 in range(0, len(sources), per_source):
        chunk = [(i, j) for i in range(s0, min(s0 + per_source, len(sources))) for j in range(npt) if i != nu + j]
        done += len(chunk)
        got = refined(chunk)
        for (i, j), c in zip(chunk, got, strict=True):
            pair_cost[i, j] = c.cost
        # Every candidate while they are few; above that, only each chosen route.
        if keep_all:
            cands.update(zip(chunk, got, strict=True))
        else:
            kept.add(chunk, got)
        if time.perf_counter() - t0 > PROGRESS_AFTER_S:
            (progress or _stderr)(f"decoupled planner: {done} of {len(pairs)} paths refined, "
                                  f"{time.perf_counter() - t0:.1f} s")

    cost = pair_cost[:nu].copy()
    sequences = _allocate(opts, uavs, ptargets, planned, slots, pair_cost, cost)
    chosen = [[(i, seq[0])] + [(nu + a, b) for a, b in pairwise(seq)] if seq else [] for i, seq in enumerate(sequences)]
    # Above RECORDED_CANDIDATES pairs only the costs and routes were kept: the chosen legs
    # are refined again from their chosen routes (the same result, each path being refined
    # on its own).
    missing = [q for legs in chosen for q in legs if q not in cands]
    if missing:
        cands.update(zip(missing, refined(missing, (*kept.get(missing), None)), strict=True))
    chains = [[cands[q] for q in legs] for legs in chosen]
    ends = np.array([tgt_xy[seq[-1]] if seq else uav_xy[i] for i, seq in enumerate(sequences)]).reshape(-1, 2)
    # Paths home only for UAVs with nothing to do: the others get theirs from plan_home when
    # the mission layer knows where they finished (a replan may change it before then).
    idle = [i for i in range(nu) if not sequences[i]]
    home_c: list[Candidate | None] = [None] * nu
    for i, c in zip(idle, home_candidates(ctx, ends[idle], home), strict=True):
        home_c[i] = c
    routes = [_uav_route(u, [ptargets[k].id for k in sequences[i]], chains[i], home_c[i], home, ends[i],
                         opts.turn_in) for i, u in enumerate(uavs)]
    uav_plans = {u.id: UavPlan(uav_id=u.id, targets=tuple(ptargets[k].id for k in sequences[i]), path=path,
                               waypoints_m=path.waypoints(), target_s_m=s_m,
                               return_path=home_c[i].path if home_c[i] is not None else None,  # type: ignore[union-attr]
                               notes=tuple(notes))
                 for i, (u, (path, s_m, notes)) in enumerate(zip(uavs, routes, strict=True))}

    plan_notes = list(ctx.obst.notes)
    details = build_details(ctx, graph, uavs, ptargets, cands, cost, sequences, slots, targets, home_c, len(pairs))
    if slots is not None and slots.hidden:
        plan_notes.append("hidden until a visible target is done: "
                          + ", ".join(targets[k].id for k in slots.hidden))
    if slots is not None and len(slots.slots) > len(set(slots.slots)):
        plan_notes.append("more UAVs than targets: duplicated "
                          + ", ".join(targets[k].id for k in slots.slots[len(targets):]))
    solve_s = time.perf_counter() - t0
    return Plan(scenario=scenario.name, planner="decoupled", status="optimal", solve_s=solve_s,
                uavs=uav_plans, objective=None, notes=tuple(plan_notes), details=details)
