"""The combined MILP solved lexicographically, so that the plan is one well-defined optimum.

A single objective with a small path-length term does not decide among equal optima: the
term is weaker than HiGHS's gap, and which of many equally good plans HiGHS returns then
depends on its version, seed and presolve. Instead three problems are solved in turn:

1. **Primary**: the formulation's own objective (completion steps, value order, threat
   cost), with ``mip_rel_gap = 0`` and an absolute gap of :data:`PRIMARY_ABS_GAP` in units
   of ``epsilon`` (the objective is scaled by ``1 / epsilon`` for HiGHS, so its smallest
   meaningful difference, ``epsilon`` times a value weight, is far above the solver's
   tolerances). Primary values closer than :data:`PRIMARY_TOL` epsilon count as equal.
   Where the objective is ``tbar`` plus smaller terms (:func:`_time_split`), ``tbar`` is
   decided first: at its lower bound when a plan exists there (found by the rest's solve
   with ``tbar`` fixed, :func:`_primary`), else by a time stage of its own.
2. **Length**: with the primary held at its optimum (a row ``primary <= z1 + PRIMARY_TOL``),
   minimise the planned path length, each step's displacement measured by the
   :data:`LENGTH_SIDES`-gon norm (within 2 % of the Euclidean length, and with far fewer exact
   ties than the 1-norm, whose "staircases" are all equally long). Absolute gap
   :data:`LENGTH_ABS_GAP_M`, relative gap 0.
3. **Effort**: every integer column fixed to the length stage's values, the path length
   held (``length <= L2 + LENGTH_TOL_M``), minimise the force 1-norm with distinct fixed
   weights (:mod:`.effort`): its optimal forces, and with them every state, are unique.
   Each UAV's piece is taken from its LP relaxation when that optimum has integer
   witnesses, else solved as a MILP.

The result is the optimum of the lexicographic problem (primary, length, effort) up to the
stated tolerances, whichever equal optimum HiGHS meets first. The length stage is skipped
when ``tie_break`` is 0 (the plan is then HiGHS's pick among the primary's optima).

The solution's ``run_s`` and ``cpu_s`` are the sum over every HiGHS run of all stages
(the time stage, a failed try at ``tbar``'s bound and each effort piece included; building
the stages' models excluded): the plan's ``details["highs_s"]``.

Limits: ``time_limit_s`` is one deadline for all stages, ``max_nodes`` bounds each MILP
stage. A stage that stops at a limit leaves the plan at the best one found so far (status
``time_limit``/``feasible``; the later stages still run on it), so a plan bounded by the
node limit is deterministic for one HiGHS version but, unlike a proven one, may differ
between versions.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from cosim.planners.combined import solve as _solve
from cosim.planners.combined.effort import effort_stage
from cosim.planners.combined.model import INF, Milp
from cosim.planners.combined.rowlib import polygon_coefficients

#: Absolute MIP gap of the primary stage, in units of ``epsilon``.
PRIMARY_ABS_GAP = 1e-4
#: Primary values within this many ``epsilon`` of the optimum count as optimal (stage 2).
PRIMARY_TOL = 1e-3
#: Sides of the polygon whose norm measures each step's displacement (length stage).
LENGTH_SIDES = 16
#: Absolute MIP gap of the length stage, metres.
LENGTH_ABS_GAP_M = 1e-3
#: Lengths within this of the shortest count as shortest (effort stage), metres.
LENGTH_TOL_M = 1e-2
#: Node limit of the try at ``tbar``'s lower bound (:func:`_primary`): the root node.
PROBE_NODES = 1
#: Smallest time (s) a later stage is given when the deadline has already passed: the
#: stage then returns the start it was given.
MIN_STAGE_S = 0.05


@dataclass(frozen=True)
class Stages:
    """The lexicographic solve's answer.

    Attributes
    ----------
    solution : Solution
        The primary stage's solution record, with ``x`` replaced by the final plan's
        columns (of the original model) and ``status`` the weakest of the stages'.
    primary : float or None
        The primary objective of the plan, in the model's units (steps).
    length_m : float or None
        The polygon-norm path length of the plan (all steps), metres.
    stages : dict
        Per stage: status, HiGHS run time (s), nodes.
    """

    solution: _solve.Solution
    primary: float | None
    length_m: float | None
    stages: dict[str, dict[str, object]]


def _extend(milp: Milp, ncols: int, lo: np.ndarray, hi: np.ndarray, a_new: sp.csr_matrix,
            rlo: np.ndarray, rhi: np.ndarray, cost: np.ndarray) -> Milp:
    """``milp`` with ``ncols`` continuous columns and the rows ``a_new`` appended; ``cost``
    replaces the objective (over all columns)."""
    n = milp.columns
    a_old = sp.hstack((milp.a, sp.csr_matrix((milp.rows, ncols))), format="csr")
    a = sp.vstack((a_old, a_new), format="csr")
    return dataclasses.replace(
        milp, cost=cost, col_lo=np.r_[milp.col_lo, lo], col_hi=np.r_[milp.col_hi, hi],
        integrality=np.r_[milp.integrality, np.zeros(ncols, np.int32)],
        is_binary=np.r_[milp.is_binary, np.zeros(ncols, bool)], a=a,
        row_lo=np.r_[milp.row_lo, rlo], row_hi=np.r_[milp.row_hi, rhi],
        blocks={**milp.blocks, "step_len": np.arange(n, n + ncols)}, offset=0.0)


def length_model(milp: Milp, primary_cost: np.ndarray, primary_max: float) -> Milp:
    """The length stage: ``milp`` plus one length column per UAV and step, minimised,
    and the row ``primary_cost . x <= primary_max``.

    Each length column ``l >= u_k . (p[t+1] - p[t])`` for the polygon's unit normals
    ``u_k``, so at the optimum ``l`` is the step's polygon-norm length.
    """
    pos = milp.blocks["s"][:, :, 0:2]
    nv, nt1, _ = pos.shape
    nt = nt1 - 1
    n, nl = milp.columns, nv * nt
    u = polygon_coefficients(LENGTH_SIDES)                                  # (K, 2)
    k = u.shape[0]
    nxt = pos[:, 1:].reshape(nl, 2)
    cur = pos[:, :-1].reshape(nl, 2)
    # Row (step j, face k): u_k . nxt - u_k . cur - l_j <= 0.
    cols = np.concatenate((np.repeat(nxt[:, None, :], k, axis=1), np.repeat(cur[:, None, :], k, axis=1),
                           np.broadcast_to((n + np.arange(nl))[:, None, None], (nl, k, 1))), axis=-1)
    vals = np.concatenate((np.broadcast_to(u, (nl, k, 2)), -np.broadcast_to(u, (nl, k, 2)),
                           -np.ones((nl, k, 1))), axis=-1)
    nr = nl * k
    a_len = sp.csr_matrix((vals.ravel(), cols.ravel(), np.arange(0, 5 * nr + 1, 5)), shape=(nr, n + nl))
    prim = sp.csr_matrix(np.r_[primary_cost, np.zeros(nl)][None, :])
    a_new = sp.vstack((a_len, prim), format="csr")
    rlo = np.r_[np.full(nr, -INF), -INF]
    rhi = np.r_[np.zeros(nr), primary_max]
    cost = np.r_[np.zeros(n), np.ones(nl)]
    return _extend(milp, nl, np.zeros(nl), np.full(nl, INF), a_new, rlo, rhi, cost)


def step_lengths(milp: Milp, x: np.ndarray) -> np.ndarray:
    """Polygon-norm length of every step of ``x`` (original model's columns), shape (Nv*Nt,)."""
    pos = x[milp.blocks["s"][:, :, 0:2]]
    d = np.diff(pos, axis=1).reshape(-1, 2)
    return np.max(d @ polygon_coefficients(LENGTH_SIDES).T, axis=1)


def _rank(status: str) -> int:
    return {"optimal": 0, "feasible": 1, "time_limit": 2}.get(status, 3)


def solve_lexicographic(milp: Milp, *, epsilon: float, time_limit_s: float, max_nodes: int | None,
                        length_stage: bool, start: tuple[np.ndarray, np.ndarray] | None = None,
                        deadline: float | None = None) -> Stages:
    """Solve ``milp`` lexicographically (see the module docstring).

    Parameters
    ----------
    milp : Milp
        The formulation's model; its cost is the primary objective.
    epsilon : float
        The formulation's epsilon: the unit of the primary's gap and tolerance.
    time_limit_s : float
        Wall-clock budget of all stages together, seconds (ending at ``deadline`` when
        given, a ``time.perf_counter()`` value, else ``time_limit_s`` from now).
    max_nodes : int or None
        Node limit of each MILP stage.
    length_stage : bool
        Run the length and effort stages.
    start : (index, value), optional
        A MIP start (integer columns) for the primary stage.
    """
    end = deadline if deadline is not None else time.perf_counter() + time_limit_s
    unit = epsilon if epsilon > 0.0 else 1.0
    stages: dict[str, dict[str, object]] = {}
    sol1, base = _primary(milp, unit, end, max_nodes, start, stages)
    if sol1.x is None or sol1.objective is None:
        return Stages(sol1, None, None, stages)
    sol, length = sol1, None
    if length_stage and end - time.perf_counter() <= MIN_STAGE_S:
        # The primary used the whole budget: its best plan stands (a stage with no time
        # would only return its start), but it is HiGHS's pick among the primary's optima,
        # not the decided plan: "feasible", as when the effort stage is not solved.
        stages["length"] = {"status": "skipped: time_limit_s reached"}
        if sol1.status == "optimal":
            sol = dataclasses.replace(sol1, status="feasible")
    elif length_stage:
        sol = _shortest(base, sol1, unit, end, max_nodes, stages)
    x = sol.x
    assert x is not None
    if "length" in stages and "effort" in stages:
        length = float(step_lengths(milp, x).sum())
    objective = float(milp.cost @ x + milp.offset)
    gap = sol1.gap
    if sol1.bound is not None and objective != 0.0:
        gap = max(objective - sol1.bound, 0.0) / abs(objective)
    return Stages(dataclasses.replace(sol, objective=objective, gap=gap), objective, length, stages)


def _time_split(milp: Milp) -> int | None:
    """The ``tbar`` column when the primary objective is ``tbar`` plus terms that together
    vary by less than ``tbar``'s cost (one step), else None. Then minimising ``tbar`` first
    and the rest with ``tbar`` fixed is the same problem, and each part's objective has a
    coarse, exactly provable granularity (whole steps; the epsilon terms)."""
    if "tbar" not in milp.blocks:
        return None
    tb = int(milp.blocks["tbar"])
    rest = milp.cost.copy()
    rest[tb] = 0.0
    on = rest != 0.0
    lo, hi = milp.col_lo[on], milp.col_hi[on]
    if not (np.isfinite(lo).all() and np.isfinite(hi).all()):
        return None
    c = rest[on]
    spread = float(np.maximum(c * lo, c * hi).sum() - np.minimum(c * lo, c * hi).sum())
    return tb if milp.cost[tb] > 0.0 and spread < milp.cost[tb] else None


def _primary(milp: Milp, unit: float, end: float, max_nodes: int | None,
             start: tuple[np.ndarray, np.ndarray] | None, stages: dict[str, dict[str, object]]
             ) -> tuple[_solve.Solution, Milp]:
    """The primary stage: ``tbar`` first where :func:`_time_split` allows, then the rest.

    ``tbar``'s lower bound (the model's, valid for every plan) is tried first, by solving
    the rest with ``tbar`` fixed there: a plan found proves that bound optimal, with no
    separate time stage (s1-s5 and the improved rows of the benchmark: always; on the
    2-UAV 30-step case this replaced a 2.4 s time stage by a 0.24 s solve). The start goes
    in only when it does not end later. When the bound is infeasible it is raised by one
    step and the time stage minimises ``tbar`` on its own, as before.

    Returns the solution (``bound`` in the model's units) and the model the later stages
    start from (``tbar`` fixed at its optimum when it was proved)."""
    tb = _time_split(milp)
    if tb is None:
        return _rest(milp, None, 0.0, unit, end, max_nodes, start, stages), milp
    t_lo = float(milp.col_lo[tb])
    base = _fixed(milp, tb, t_lo)
    fits = start is not None and _start_value(start, tb) in (None, t_lo)
    # The root node and half the time left only: a bound not reached there is left to the
    # time stage, whose objective and start prove a later tbar sooner (4 UAVs, 6 steps:
    # the probe needed 77 nodes, 5.2 s, to prove its bound infeasible; the time stage 1).
    probe_nodes = PROBE_NODES if max_nodes is None else min(PROBE_NODES, max_nodes)
    now = time.perf_counter()
    probe = _rest(base, tb, milp.cost[tb] * t_lo, unit, now + 0.5 * (end - now), probe_nodes,
                  start if fits else None, {})
    if probe.x is not None:
        stages["time"] = {"status": "optimal", "run_s": 0.0, "nodes": 0, "proof": "lower bound reached"}
        if probe.status != "optimal" and end - time.perf_counter() > MIN_STAGE_S:
            # Stopped by the probe's limits: tbar is proved, and the rest continues from
            # the probe's plan with the full limits.
            rest = _rest(base, tb, milp.cost[tb] * t_lo, unit, end, max_nodes, (np.arange(base.columns), probe.x),
                         stages)
            return _plus(rest, probe), base
        stages["primary"] = _stage_info(probe)
        return probe, base
    if probe.status == "infeasible":
        if t_lo + 1.0 > milp.col_hi[tb]:
            stages["primary"] = _stage_info(probe)
            return probe, milp
        lo = milp.col_lo.copy()
        lo[tb] = t_lo + 1.0
        milp = dataclasses.replace(milp, col_lo=lo)
    sol, base = _time_first(milp, tb, unit, end, max_nodes, start, stages)
    return _plus(sol, probe), base


def _plus(sol: _solve.Solution, other: _solve.Solution) -> _solve.Solution:
    """``sol`` with ``other``'s HiGHS run time, CPU time and nodes added (it is HiGHS work
    that led to ``sol``)."""
    return dataclasses.replace(sol, run_s=sol.run_s + other.run_s, cpu_s=sol.cpu_s + other.cpu_s,
                               nodes=sol.nodes + max(other.nodes, 0))


def _start_value(start: tuple[np.ndarray, np.ndarray], col: int) -> float | None:
    """The start's value of column ``col``, or None when the start leaves it free."""
    hit = np.flatnonzero(np.asarray(start[0]) == col)
    return float(np.asarray(start[1])[hit[0]]) if hit.size else None


def _fixed(milp: Milp, col: int, value: float) -> Milp:
    lo, hi = milp.col_lo.copy(), milp.col_hi.copy()
    lo[col] = hi[col] = value
    return dataclasses.replace(milp, col_lo=lo, col_hi=hi)


def _time_first(milp: Milp, tb: int, unit: float, end: float, max_nodes: int | None,
                start: tuple[np.ndarray, np.ndarray] | None, stages: dict[str, dict[str, object]]
                ) -> tuple[_solve.Solution, Milp]:
    """The time stage (``tbar`` alone, whole steps), then the rest with ``tbar`` fixed."""
    cost = np.zeros(milp.columns)
    cost[tb] = 1.0
    # Whole steps: an absolute gap below one step proves the optimum exactly.
    h = _solve.load(dataclasses.replace(milp, cost=cost, offset=0.0), time_limit_s=_left(end),
                    max_nodes=max_nodes, rel_gap=0.0, abs_gap=0.5)
    if start is not None:
        _solve.set_start(h, start[0], start[1])
    sol_t = _solve.run(h)
    stages["time"] = _stage_info(sol_t)
    if sol_t.status != "optimal" or sol_t.x is None:
        return _as_primary(milp, sol_t), milp
    t_star = float(np.round(sol_t.x[tb]))
    base = _fixed(milp, tb, t_star)
    x0 = (np.arange(base.columns), sol_t.x)
    return _plus(_rest(base, tb, milp.cost[tb] * t_star, unit, end, max_nodes, x0, stages), sol_t), base


def _left(end: float) -> float:
    return max(end - time.perf_counter(), MIN_STAGE_S)


def _rest(base: Milp, tb: int | None, bound0: float, unit: float, end: float, max_nodes: int | None,
          start: tuple[np.ndarray, np.ndarray] | None, stages: dict[str, dict[str, object]]) -> _solve.Solution:
    """The primary objective on ``base`` (``tbar`` fixed when ``tb`` is given, its part of
    the objective ``bound0``), scaled by ``1 / unit``; records the ``primary`` stage."""
    scaled = dataclasses.replace(base, cost=base.cost / unit, offset=base.offset / unit)
    if tb is not None:
        scaled.cost[tb] = 0.0  # fixed: its constant is bound0
    h = _solve.load(scaled, time_limit_s=_left(end), max_nodes=max_nodes, rel_gap=0.0, abs_gap=PRIMARY_ABS_GAP)
    if start is not None:
        _solve.set_start(h, start[0], start[1])
    sol1 = _solve.run(h)
    stages["primary"] = _stage_info(sol1)
    bound = None if sol1.bound is None else bound0 + sol1.bound * unit
    x = sol1.x
    obj = None if x is None else float(base.cost @ x + base.offset)
    return dataclasses.replace(sol1, objective=obj, bound=bound)


def _as_primary(milp: Milp, sol: _solve.Solution) -> _solve.Solution:
    """A time stage's solution as the primary's (objective of the whole primary; no bound
    on the rest is known, so the bound is the time stage's)."""
    obj = None if sol.x is None else float(milp.cost @ sol.x + milp.offset)
    return dataclasses.replace(sol, objective=obj)


def _shortest(milp: Milp, sol1: _solve.Solution, unit: float, end: float, max_nodes: int | None,
              stages: dict[str, dict[str, object]]) -> _solve.Solution:
    """The length and effort stages after the primary ``sol1``; fills ``stages``."""
    assert sol1.x is not None
    x = sol1.x
    milp2 = length_model(milp, milp.cost / unit, float(milp.cost @ x) / unit + PRIMARY_TOL)
    h2 = _solve.load(milp2, time_limit_s=_left(end), max_nodes=max_nodes, rel_gap=0.0, abs_gap=LENGTH_ABS_GAP_M)
    x2_start = np.r_[x, step_lengths(milp, x)]
    _solve.set_start(h2, np.arange(milp2.columns), x2_start)
    sol2 = _solve.run(h2)
    stages["length"] = _stage_info(sol2)
    x2 = sol2.x if sol2.x is not None else x2_start
    status = sol2.status if _rank(sol2.status) > _rank(sol1.status) else sol1.status
    t3 = time.perf_counter()
    per_uav = step_lengths(milp, x2[:milp.columns]).reshape(milp.blocks["s"].shape[0], -1).sum(axis=1)
    eff = effort_stage(milp2, x2, per_uav + LENGTH_TOL_M / per_uav.size, _left(end), max_nodes)
    stages["effort"] = {"status": "optimal" if eff.x is not None else "not_solved", "run_s": round(eff.run_s, 6),
                        "wall_s": round(time.perf_counter() - t3, 6), "pieces_relaxed": eff.relaxed,
                        "pieces_milp": eff.milp}
    if eff.x is None and status == "optimal":
        status = "feasible"  # shortest, but not the one decided by the effort stage
    return dataclasses.replace(
        sol1, x=(eff.x if eff.x is not None else x2)[:milp.columns], status=status,
        run_s=sol1.run_s + sol2.run_s + eff.run_s, cpu_s=sol1.cpu_s + sol2.cpu_s + eff.cpu_s,
        nodes=sol1.nodes + sol2.nodes)


def _stage_info(sol: _solve.Solution) -> dict[str, object]:
    return {"status": sol.status, "run_s": round(sol.run_s, 6), "nodes": sol.nodes}
