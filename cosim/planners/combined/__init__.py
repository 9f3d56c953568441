"""The combined planner: path planning and task allocation in one MILP on HiGHS.

``plan_combined(scenario)`` builds the model of the scenario's ``planner.combined``
options (``formulation: thesis`` is Appendix C, ``improved`` what the thesis's conclusions
ask for; see :mod:`.thesis` and :mod:`.improved`), solves it with HiGHS and returns the
contract's :class:`~cosim.planners.plan.Plan`. Times in the objective are in steps, as in
the thesis; ``solve_s`` is the planner's own time, from the scenario to the plan (as the
decoupled planner's, so that the two compare), and ``details["highs_s"]`` HiGHS's runs
alone (every lexicographic stage's, see :mod:`.lexico`, and the warm start's completion);
the build time is in ``details`` too.

The solve is lexicographic (:mod:`.lexico`): the formulation's objective, then the shortest
path among its optima, then the least force effort, so that the plan is one well-defined
optimum whichever equal optimum HiGHS meets first. ``time_limit_s`` covers everything from
the scenario to the plan; a model too large to build is refused before it is built
(:func:`~.problem.check_size`).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from cosim.errors import CosimError, NoPlanError
from cosim.planners.combined import solve as _solve
from cosim.planners.combined.completion import complete_start
from cosim.planners.combined.decode import uav_plans, visits
from cosim.planners.combined.diagnose import explain_infeasible, precheck
from cosim.planners.combined.improved import build_improved
from cosim.planners.combined.lexico import solve_lexicographic
from cosim.planners.combined.model import Milp
from cosim.planners.combined.problem import Problem, check_size, prepare
from cosim.planners.combined.thesis import build_thesis
from cosim.planners.combined.warmstart import visit_start
from cosim.planners.plan import Plan
from cosim.scenario.model import Scenario

#: Share of ``time_limit_s`` the single-UAV solves that complete a warm start may use.
COMPLETION_SHARE = 0.3
#: Time limit of each one-target re-solve when explaining an infeasible model, seconds.
DIAGNOSE_TIME_LIMIT_S = 5.0


def build(pb: Problem, *, deadline: float | None = None) -> Milp:
    """The MILP of ``pb``'s formulation.

    ``deadline`` (``time.perf_counter()``) bounds the improved build's reachability LPs.
    """
    if pb.options.formulation == "thesis":
        return build_thesis(pb)
    return build_improved(pb, deadline=deadline)


def _feasible(pb: Problem, deadline: float) -> bool | None:
    try:
        precheck(pb, pb.visit_ub)
    except NoPlanError:
        return False
    try:
        milp = build(pb, deadline=deadline)
    except NoPlanError:
        return None  # the deadline passed: undecided
    left = max(deadline - time.perf_counter(), 0.01)
    h = _solve.load(milp, time_limit_s=min(DIAGNOSE_TIME_LIMIT_S, pb.options.time_limit_s, left))
    h.setOptionValue("mip_max_improving_sols", 1)  # any plan answers the question
    sol = _solve.run(h)
    if sol.status == "infeasible":
        return False
    return True if sol.x is not None else None


def _decoupled_plan(scenario: Scenario) -> tuple[Plan | None, str]:
    """The decoupled plan for a warm start, or None with the reason it is missing."""
    try:
        from cosim.planners.decoupled import plan_decoupled  # lazy: a separate, optional planner
    except ImportError:
        return None, "decoupled planner not available"
    try:
        return plan_decoupled(scenario), ""
    except CosimError as exc:
        return None, f"decoupled planner gave no plan ({exc})"
    except Exception as exc:  # noqa: BLE001 - the start only speeds HiGHS up; a failure
        # of the other planner must not cost the user the combined plan.
        return None, f"decoupled planner failed ({type(exc).__name__}: {exc})"


def _zones_used(pb: Problem) -> list[dict[str, Any]]:
    return [{"zone": pc.zone_id, "vertices_m": pc.vertices_m.tolist()} for pc in pb.pieces]


def _warm_start(scenario: Scenario, milp: Milp, pb: Problem, given: Plan | None, deadline: float,
                details: dict[str, Any]) -> tuple[tuple[np.ndarray, np.ndarray] | None, float]:
    """The MIP start of the improved model (integer columns) and the time spent completing it.

    Fills ``details["warm_start"]``. The completion is HiGHS solving small models: it counts
    as solve time and against the deadline, whether or not it succeeded.
    """
    o = pb.options
    start_plan, why = given, ""
    ws_s = 0.0
    if start_plan is None and o.warm_start:
        t1 = time.perf_counter()
        start_plan, why = _decoupled_plan(scenario)
        ws_s = time.perf_counter() - t1
    if start_plan is None or not (o.warm_start or given is not None):
        if why:
            details["warm_start"] = {"source": None, "status": why}
        return None, 0.0
    start = visit_start(milp, pb, start_plan)
    completion_s = 0.0
    full = None
    if start is None:
        why = "the decoupled plan does not map onto the steps (too long or repeated visits)"
    else:
        b = np.zeros(milp.blocks["b"].shape)
        b.flat[np.searchsorted(milp.blocks["b"].ravel(), start[0])] = start[1]
        t1 = time.perf_counter()
        share = min(COMPLETION_SHARE * o.time_limit_s, max(deadline - t1, 0.0))
        full = complete_start(milp, pb, b, share)
        completion_s = time.perf_counter() - t1
        # Not the visits alone: HiGHS's own completion of a partial start runs outside its
        # time limit (9.4 s measured at 4 UAVs, 30 steps).
        why = "given" if full is not None else "not completed within its time share"
    details["warm_start"] = {"source": start_plan.planner, "status": why,
                             "decoupled_s": round(ws_s, 6), "completion_s": round(completion_s, 6)}
    return (None if full is None else (full[0], full[1])), completion_s


def plan_combined(scenario: Scenario, *, warm_start: Plan | None = None) -> Plan:
    """Plan ``scenario`` with the combined MILP.

    Parameters
    ----------
    scenario : Scenario
        The snapshot to plan; its ``planner.combined`` options choose the model.
    warm_start : Plan, optional
        A plan (normally the decoupled one) to start HiGHS from. With the improved
        formulation and ``warm_start: true``, the decoupled planner is run for one when
        none is given; the thesis formulation never uses a start.

    Returns
    -------
    Plan
        ``status`` "optimal", "time_limit" (with ``gap``) or "feasible"; ``objective`` in
        steps; ``details`` with every step's positions, the model's size and build time,
        the zones as modelled and the formulation.

    Raises
    ------
    NoPlanError
        The model is infeasible (with the cause, e.g. the target that cannot be reached),
        over the size limit (:func:`~.problem.check_size`, before building), or no plan was
        found within ``time_limit_s``, which covers building the model, the warm start, every
        solve stage and the diagnosis of an infeasible model.
    """
    o = scenario.planner.combined
    t0 = time.perf_counter()
    deadline = t0 + o.time_limit_s
    pb = prepare(scenario)
    if pb.nw == 0:
        raise NoPlanError("no known targets to plan for")
    precheck(pb, pb.visit_ub)
    check_size(pb)
    milp = build(pb, deadline=deadline)
    build_s = time.perf_counter() - t0

    notes: list[str] = list(milp.info.get("notes", ()))
    completion_s = 0.0
    details: dict[str, Any] = {}
    start: tuple[np.ndarray, np.ndarray] | None = None
    if o.formulation == "thesis":
        ignored = [k for k, default in (("one_target_per_uav", False), ("vmin_mps", None), ("threat_cost", 0.0),
                                        ("turn_radius_m", None), ("separation_m", None))
                   if getattr(o, k) != default]
        if ignored:
            notes.append(f"ignored by the thesis formulation: {', '.join(ignored)}")
    else:
        start, completion_s = _warm_start(scenario, milp, pb, warm_start, deadline, details)

    result = solve_lexicographic(milp, epsilon=o.epsilon, time_limit_s=o.time_limit_s, max_nodes=o.max_nodes,
                                 length_stage=o.tie_break > 0.0, start=start, deadline=deadline)
    sol = result.solution
    if sol.status == "infeasible":
        raise NoPlanError(explain_infeasible(pb, lambda sub: _feasible(sub, deadline), deadline))
    if sol.x is None:
        raise NoPlanError(f"HiGHS found no plan within time_limit_s = {o.time_limit_s:g} s "
                          f"({sol.model_status}); raise time_limit_s or lower time_steps")
    details["stages"] = result.stages
    if result.length_m is not None:
        details["length_m"] = round(result.length_m, 6)

    plans, steps = uav_plans(milp, pb, sol.x)
    details.update({
        "formulation": o.formulation,
        "steps": {uid: steps[p].tolist() for p, uid in enumerate(pb.uav_ids)},
        "visits": [(step, uid, tid) for p, uid in enumerate(pb.uav_ids)
                   for step, tid in visits(milp, pb, sol.x)[p]],
        "model": {**milp.size(), "build_s": round(build_s, 6)},
        "zones_used": _zones_used(pb),
        "dt_s": o.dt_s,
        "time_steps": pb.steps,
        "bound": sol.bound,
        "solve_cpu_s": round(sol.cpu_s, 6),
        "nodes": sol.nodes,
        "highs_status": sol.model_status,
    })
    if milp.info.get("symmetric_groups"):
        details["symmetric_groups"] = milp.info["symmetric_groups"]
    # HiGHS's time, including the small single-UAV solves that completed the start.
    details["highs_s"] = round(sol.run_s + completion_s, 6)
    return Plan(
        scenario=scenario.name, planner="combined", status=sol.status, solve_s=time.perf_counter() - t0,
        uavs=plans, objective=sol.objective, gap=sol.gap, notes=tuple(notes), details=details,
    )


__all__ = ["plan_combined", "build", "prepare"]
