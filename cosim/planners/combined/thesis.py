"""Appendix C's model, generalised in dt (the ``thesis`` formulation).

Columns and rows are exactly Appendix C's declarations (checked by the tests):

* ``tp[p]`` integer, ``tbar`` integer, ``b[i, p, t]`` binary for t = 1..Nt,
  ``d[j, k, p, t]`` binary for every zone piece j, face k, t = 1..Nt,
  ``x, y, xdot, ydot, fx, fy`` for every UAV and t = 0..Nt;
* ``initial_cond`` (4 per UAV), ``state_vector`` (t = 0..Nt-1), ``max_force`` and
  ``max_velocity`` (M rows, t = 0..Nt), ``noflyzone`` (a row per face plus the "at most
  K - 1 relaxed" row, t = 1..Nt), ``target`` (4 rows per i, p, t), ``hit_target`` (one per
  target), ``vehicle_completion_t`` (per p, i) and ``mission_completion_t`` (per p).

The dynamics are the exact zero-order hold for ``dt_s`` (Appendix C's 5.8824 = dt^2/(2m)
and 11.765 = dt/m at dt = 1 s), so velocities are in m/s for any step and times in steps.
The no-fly-zone rows follow Eq. 16's meaning (the AMPL listing's subscripts are garbled).

With ``tighten`` (the default) the structure is unchanged but the bounds are the implied
ones (:mod:`.bounds`), each big-M row uses the smallest valid M (capped by R), ``tp`` and
``tbar`` are bounded by Nt instead of 30 and 35, visit binaries that cannot be 1 are fixed
to 0, and ``tbar`` starts at the first step by which every target can be reached at all.
None of this removes an integer-feasible solution with tp, tbar <= Nt, which every
solution attains at the optimum, so the optimum is Appendix C's (the tests compare it with
a literal, untightened Appendix C model).

Zones: a circle is Chapter 4's three inscribed rectangles; a polygon zone (the thesis had
none) is split into convex pieces, each avoided through its own faces (:mod:`.zones`).
Threats, target values, minimum speed and one-target-per-UAV are not part of Appendix C
and are ignored here (the plan's notes say so).
"""

from __future__ import annotations

import numpy as np

from cosim.planners.combined.model import INF, Columns, Milp, Rows, assemble, bcast
from cosim.planners.combined.problem import Problem, earliest_mission_end, piece_groups
from cosim.planners.combined.rowlib import at_point, dynamics, outside_face, polygon_limit

#: Appendix D's relaxation constant R.
THESIS_R = 1e5
#: Appendix C's bounds on tp and tbar (steps).
THESIS_TP_MAX = 30
THESIS_TBAR_MAX = 35


def build_thesis(pb: Problem, *, tighten: bool = True) -> Milp:
    """Appendix C's MILP for ``pb`` (see the module docstring)."""
    o = pb.options
    nv, nw, nt = pb.nv, pb.nw, pb.steps
    big_r = float(o.big_m) if o.big_m is not None else THESIS_R
    cols = Columns()
    tp_max = nt if tighten else THESIS_TP_MAX
    tbar_max = nt if tighten else THESIS_TBAR_MAX
    # Visit binaries; with tighten, those whose target lies outside the step's implied box
    # are fixed to 0 (b = 1 would put the UAV outside its reachable box).
    b_hi = np.ones((nw, nv, nt))
    bx = pb.boxes
    tbar_min = 0.0
    if tighten:
        # Visits outside a step's implied box or beyond the distance a UAV can fly by then
        # are impossible: those binaries are fixed to 0.
        b_hi = pb.visit_ub
        tbar_min = earliest_mission_end(b_hi)
    tp = cols.add("tp", (nv,), 0.0, tp_max, integer=True, cost=o.epsilon)
    tbar = cols.add("tbar", (), tbar_min, tbar_max, integer=True, cost=1.0)
    b = cols.add("b", (nw, nv, nt), 0.0, b_hi, binary=True)
    groups = piece_groups(pb.pieces)
    d_blocks = [cols.add(f"d{k}", (len(js), k, nv, nt), 0.0, 1.0, binary=True) for k, js in groups]

    if tighten:
        s_lo = np.concatenate((bx.pos_lo_m, bx.vel_lo_mps), axis=-1)
        s_hi = np.concatenate((bx.pos_hi_m, bx.vel_hi_mps), axis=-1)
    else:
        s_lo = bcast(np.r_[pb.field_lo_m, -o.vmax_mps, -o.vmax_mps], (nv, nt + 1, 4))
        s_hi = bcast(np.r_[pb.field_hi_m, o.vmax_mps, o.vmax_mps], (nv, nt + 1, 4))
    s = cols.add("s", (nv, nt + 1, 4), s_lo, s_hi)
    f = cols.add("f", (nv, nt + 1, 2), -o.fmax_n, o.fmax_n)

    rows = Rows()
    init = np.concatenate((pb.p0_m, pb.v0_mps), axis=1)
    rows.add("initial_cond", s[:, 0, :].reshape(-1), 1.0, init.ravel(), init.ravel())
    dynamics(rows, s, f, pb.pm)
    polygon_limit(rows, "max_force", f, o.polygon_sides, o.fmax_n)
    polygon_limit(rows, "max_velocity", s[:, :, 2:4], o.polygon_sides, o.vmax_mps)

    pos = s[:, 1:, 0:2]                                                   # (nv, nt, 2)
    lo = np.ascontiguousarray(s_lo[:, 1:, 0:2])
    hi = np.ascontiguousarray(s_hi[:, 1:, 0:2])
    # Eq. 16 for all pieces with the same number of faces at once: rows (j, k, p, t).
    for (k, js), d in zip(groups, d_blocks):
        nj = len(js)
        shape = (nj, k, nv, nt)
        n = bcast(np.stack([pb.pieces[j].normals for j in js])[:, :, None, None, :], shape + (2,)).reshape(-1, 2)
        c = bcast(np.stack([pb.pieces[j].offsets_m for j in js])[:, :, None, None], shape).ravel()
        P = bcast(pos, shape + (2,)).reshape(-1, 2)
        L = bcast(lo, shape + (2,)).reshape(-1, 2)
        H = bcast(hi, shape + (2,)).reshape(-1, 2)
        outside_face(rows, "noflyzone", P, d.ravel(), n, c, L, H, big_r)
        rows.add("noflyzone", d.transpose(0, 2, 3, 1).reshape(-1, k), 1.0, -INF, k - 1)

    # Eq. 17 for both coordinates at once: rows (axis, i, p, t).
    shape = (2, nw, nv, nt)
    coord = bcast(pos.transpose(2, 0, 1)[:, None], shape).ravel()
    val = bcast(pb.targets_m.T[:, :, None, None], shape).ravel()
    L = bcast(lo.transpose(2, 0, 1)[:, None], shape).ravel()
    H = bcast(hi.transpose(2, 0, 1)[:, None], shape).ravel()
    at_point(rows, "target", coord, bcast(b, shape).ravel(), val, L, H, big_r)

    rows.add("hit_target", b.reshape(nw, -1), 1.0, o.visits, o.visits)
    steps = np.arange(1, nt + 1, dtype=float)
    # tp[p] >= sum_t t b[i, p, t]
    vc_cols = np.concatenate((bcast(tp[None, :, None], (nw, nv, 1)), b), axis=-1).transpose(1, 0, 2)
    rows.add("vehicle_completion_t", vc_cols.reshape(nv * nw, nt + 1), np.r_[1.0, -steps], 0.0, INF)
    rows.add("mission_completion_t", np.column_stack((np.full(nv, tbar), tp)), np.array([1.0, -1.0]), 0.0, INF)
    return assemble(cols, rows, info={"formulation": "thesis", "big_r": big_r, "tighten": tighten})
