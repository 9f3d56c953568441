"""Earliest steps at which each UAV can be over each target, by small LPs.

Ignoring the no-fly zones relaxes the MILP, so the first step at which a UAV's dynamics
and speed/force polygons allow it to be exactly over a target (an LP feasibility question,
no binaries) is a valid lower bound: visits before it are impossible, and the mission
cannot end before the latest of the targets' earliest steps. Near a UAV's start this is
much tighter than the distance bound (it knows the UAV must turn), which is what closes
the root gap on long horizons. The LPs are worth their cost only on longer horizons (see
:data:`LP_REACH_MIN_STEPS`).
"""

from __future__ import annotations

import time

import numpy as np

from cosim.errors import NoPlanError
from cosim.planners.combined import solve as _solve
from cosim.planners.combined.model import Columns, Rows, assemble
from cosim.planners.combined.problem import Problem
from cosim.planners.combined.rowlib import dynamics, polygon_limit

#: Horizons (steps) from which the improved builder runs the reachability LPs.
LP_REACH_MIN_STEPS = 8


def _reachable(pb: Problem, p: int, w: np.ndarray, t: int) -> bool:
    """Whether UAV ``p`` can be at ``w`` at step ``t`` (dynamics and polygons only)."""
    o = pb.options
    bx = pb.boxes
    cols = Columns()
    lo = np.concatenate((bx.pos_lo_m[p:p + 1, :t + 1], bx.vel_lo_mps[p:p + 1, :t + 1]), axis=-1)
    hi = np.concatenate((bx.pos_hi_m[p:p + 1, :t + 1], bx.vel_hi_mps[p:p + 1, :t + 1]), axis=-1)
    lo[0, t, 0:2] = w
    hi[0, t, 0:2] = w
    s = cols.add("s", (1, t + 1, 4), lo, hi)
    f = cols.add("f", (1, t, 2), -o.fmax_n, o.fmax_n)
    rows = Rows()
    dynamics(rows, s, f, pb.pm)
    polygon_limit(rows, "max_force", f, o.polygon_sides, o.fmax_n)
    polygon_limit(rows, "max_velocity", s[:, 1:, 2:4], o.polygon_sides, o.vmax_mps)
    if np.any(lo > hi):
        return False
    h = _solve.load(assemble(cols, rows), time_limit_s=10.0)
    sol = _solve.run(h)
    return sol.status != "infeasible"


def earliest_steps(pb: Problem, visit_ub: np.ndarray, deadline: float | None = None) -> np.ndarray:
    """The first step each target can be reached by each UAV, shape (Nw, Nv); Nt + 1 if never.

    Starts from the first step ``visit_ub`` allows and tries the next steps until an LP is
    feasible (each try a few milliseconds).

    Raises
    ------
    NoPlanError
        ``deadline`` (a ``time.perf_counter()`` value) passed before the LPs were done:
        they are part of building the model, and the plan's time limit covers the build.
    """
    out = np.full((pb.nw, pb.nv), pb.steps + 1, dtype=int)
    for i in range(pb.nw):
        if deadline is not None and time.perf_counter() > deadline:
            raise NoPlanError(f"no plan within time_limit_s = {pb.options.time_limit_s:g} s: it ran out while "
                              f"building the model (reachability of target {i + 1} of {pb.nw}); raise "
                              "time_limit_s or plan fewer targets or steps")
        for p in range(pb.nv):
            for t in np.flatnonzero(visit_ub[i, p] > 0.5) + 1:
                if _reachable(pb, p, pb.targets_m[i], int(t)):
                    out[i, p] = int(t)
                    break
    return out
