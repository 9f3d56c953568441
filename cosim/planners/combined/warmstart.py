"""A MIP start from a decoupled plan.

The decoupled path is sampled at the step times at cruise speed (the UAV's initial speed,
within the speed limits): the step at which it reaches each of its targets becomes that
visit binary. :mod:`.completion` turns these visits into values for every integer column
(one small MILP per UAV); HiGHS then only solves an LP to accept the start, and ignores a
start that is infeasible for the whole model.
"""

from __future__ import annotations

import math

import numpy as np

from cosim.planners.combined.model import Milp
from cosim.planners.combined.problem import Problem
from cosim.planners.plan import Plan


def visit_start(milp: Milp, pb: Problem, plan: Plan) -> tuple[np.ndarray, np.ndarray] | None:
    """(column indices, values) of the visit binaries for ``plan``, or None when it cannot map.

    None when a target of ``plan`` is unknown here or cannot be given a step, or the
    formulation needs more than one visit per target (a decoupled plan has one).
    """
    o = pb.options
    if o.visits != 1:
        return None
    b_cols = milp.blocks["b"]
    b_hi = milp.col_hi[b_cols]
    val = np.zeros(b_cols.shape)
    seen: set[str] = set()
    # UAVs with the shortest paths first, so a target given to several keeps its nearest one.
    order = sorted(range(pb.nv), key=lambda q: plan.uavs[pb.uav_ids[q]].length_m
                   if pb.uav_ids[q] in plan.uavs else np.inf)
    for p in order:
        uid = pb.uav_ids[p]
        up = plan.uavs.get(uid)
        if up is None or not up.targets:
            continue
        speed = _cruise_speed_mps(pb, p)
        if speed <= 0.0:
            return None
        s_list = up.target_s_m if len(up.target_s_m) == len(up.targets) else (up.length_m,) * len(up.targets)
        earliest = 1
        for tid, s_m in zip(up.targets, s_list, strict=True):
            if tid not in pb.target_ids:
                return None
            if tid in seen:
                continue  # the decoupled plan may send a spare UAV to a target too; one is enough
            i = pb.target_ids.index(tid)
            wanted = max(earliest, math.ceil(s_m / (speed * o.dt_s) - 1e-9))
            k = _allowed_step(b_hi[i, p], earliest, wanted)
            if k is None:
                return None
            val[i, p, k - 1] = 1.0
            earliest = k + 1
            seen.add(tid)
    if len(seen) != pb.nw:
        return None
    return b_cols.ravel(), val.ravel()


def _cruise_speed_mps(pb: Problem, p: int) -> float:
    """UAV ``p``'s initial speed (m/s) held within the model's speed limits."""
    speed = float(np.hypot(*pb.v0_mps[p]))
    if pb.vmin_mps:
        speed = max(speed, pb.vmin_mps)
    return min(speed, pb.vmax_poly_mps)


def _allowed_step(b_hi: np.ndarray, earliest: int, wanted: int) -> int | None:
    """The visit step (1-based) for a target: ``wanted`` or the nearest step the model allows.

    Parameters
    ----------
    b_hi : ndarray, shape (Nt,)
        The upper bounds of the visit binaries of one target and one UAV.
    earliest : int
        No step before this one (the UAV's previous target is visited before it).
    wanted : int
        The step the path reaches the target at cruise speed.

    Returns None when no step from ``earliest`` on is allowed.
    """
    allowed = np.flatnonzero(b_hi > 0.5) + 1
    allowed = allowed[allowed >= earliest]
    if allowed.size == 0:
        return None
    # The step the path reaches it at cruise speed, or the nearest step the model
    # allows (a decoupled path longer than the horizon maps onto its last steps).
    later = allowed[allowed >= wanted]
    return int(later[0]) if later.size else int(allowed[-1])
