"""The ``improved`` formulation: what the thesis's conclusions ask of the combined MILP.

Differences from Appendix C (:mod:`.thesis`), each for a reason the thesis or the notes give:

* Zones: circles as circumscribing polygons and polygon zones as given (convex pieces), so
  no planned point is inside a true zone; plus a 1 cm margin for solver tolerances.
* Inter-sample avoidance (Richards & Turnbull): for every segment between consecutive steps
  both ends lie beyond the *same* face of every piece, so no straight segment cuts a zone.
  One binary per face and segment, as many as the thesis's per-point binaries.
* Visits: with g > 1, ``tp[p] >= t b[i, p, t]`` per step (the thesis's ``sum_t t b`` adds
  the steps of repeated visits, wrong for g = 3; with g = 1 it is kept, being valid there
  and tighter) and the visits of one target at distinct steps; optionally one target per
  UAV (parity with the decoupled allocation). Visits before the first step at which a UAV
  can be over a target (implied bounds; for 8 steps or more small LPs, :mod:`.reach`) are
  fixed to 0, and ``tbar`` starts at the latest of these first steps.
* Objective (in steps, like the thesis): ``tbar + epsilon * sum_p tp``, plus, when target
  values differ, ``epsilon * sum_i w_i * mean visit step of i`` with ``w_i = value_i /
  mean value`` (a high-value target is served earlier among equally short missions), plus
  ``threat_cost * sum pok * (steps inside a threat's range)``. Among the plans optimal
  for it, the shortest is chosen by a second solve (:mod:`.lexico`), not by a weighted
  length term (one weak enough not to trade a time step was weaker than HiGHS's gap).
* Zones, the speed floor and the distance term hold for all Nt steps, also after a UAV's
  last visit (the plan to Nt is clean, and no binaries are spent on "finished").
* Minimum speed (Richards & How): at every step the velocity lies beyond at least one face
  of the inner M-gon whose faces are at ``vmin``, so ``|v| >= vmin`` exactly at the steps.
* Big-M from the field: every big-M row uses the smallest M valid over the implied bounds
  (``tighten=False`` builds the same model with one large M, to check that they are valid).
* State-aware (:mod:`.state_rows`): with ``turn_radius_m`` each step's change of velocity,
  from the release velocity on, is limited to what the aircraft's tightest turn allows;
  with ``separation_m`` UAVs keep that distance apart at every step.
* Symmetry: UAVs with identical initial position *and* velocity are interchangeable, so
  their completion times are ordered. UAVs that differ in either are not identical and get
  no symmetry rows.
* No force at the last step (it would not act) and no speed row at step 0 (it is data).
"""

from __future__ import annotations

import math

import numpy as np

from cosim.planners.combined.model import INF, Columns, Milp, Rows, assemble, bcast
from cosim.planners.combined.problem import Problem, earliest_mission_end
from cosim.planners.combined.reach import LP_REACH_MIN_STEPS, earliest_steps
from cosim.planners.combined.rowlib import at_point, dynamics, outside_face, polygon_coefficients, polygon_limit
from cosim.planners.combined.state_rows import separation_rows, turn_rows

#: With ``tighten=False`` every big-M is this many times the field's diagonal (unless the
#: options give ``big_m``): ten times more than any row needs.
UNTIGHTENED_BIG_M_FACTOR = 10.0


def symmetric_groups(pb: Problem) -> list[list[int]]:
    """Groups (of size > 1) of UAVs with identical initial position and velocity."""
    groups: dict[tuple[float, ...], list[int]] = {}
    for p in range(pb.nv):
        key = tuple(np.round(np.concatenate((pb.p0_m[p], pb.v0_mps[p])), 9).tolist())
        groups.setdefault(key, []).append(p)
    return [g for g in groups.values() if len(g) > 1]


class _Ctx:
    """What the row families of one build share: the problem, the columns and rows being
    built, the state block and the boxes the big-M values are computed over."""

    def __init__(self, pb: Problem, tighten: bool) -> None:
        o = pb.options
        self.pb, self.cols, self.rows = pb, Columns(), Rows()
        self.notes: list[str] = []
        bx = pb.boxes
        if tighten:
            self.big_r = float(o.big_m) if o.big_m is not None else INF
            self.m_lo, self.m_hi = bx.pos_lo_m, bx.pos_hi_m
        else:
            diag = float(math.hypot(*(pb.field_hi_m - pb.field_lo_m)))
            self.big_r = float(o.big_m) if o.big_m is not None else UNTIGHTENED_BIG_M_FACTOR * diag
            # Boxes far beyond the field (not infinite: a zero normal times an infinite
            # bound is not a number), so that every M is clipped to big_r.
            self.m_lo = np.full_like(bx.pos_lo_m, 0.0) + (pb.field_lo_m - self.big_r)
            self.m_hi = np.full_like(bx.pos_hi_m, 0.0) + (pb.field_hi_m + self.big_r)
        self.s = self.f = np.zeros(0, int)

    def add_state(self) -> None:
        """The state (x, y, vx, vy) at steps 0..Nt and the force at steps 0..Nt-1."""
        pb, bx = self.pb, self.pb.boxes
        s_lo = np.concatenate((bx.pos_lo_m, bx.vel_lo_mps), axis=-1)
        s_hi = np.concatenate((bx.pos_hi_m, bx.vel_hi_mps), axis=-1)
        self.s = self.cols.add("s", (pb.nv, pb.steps + 1, 4), s_lo, s_hi)
        self.f = self.cols.add("f", (pb.nv, pb.steps, 2), -pb.options.fmax_n, pb.options.fmax_n)


def build_improved(pb: Problem, *, deadline: float | None = None, tighten: bool = True) -> Milp:
    """The improved MILP for ``pb`` (see the module docstring).

    ``deadline`` (``time.perf_counter()``) bounds the reachability LPs; past it the build
    raises :class:`~cosim.errors.NoPlanError`. ``tighten=False`` gives every big-M row
    one large M (:data:`UNTIGHTENED_BIG_M_FACTOR`); columns and rows are the same.
    """
    o = pb.options
    b_hi = pb.visit_ub
    if pb.steps >= LP_REACH_MIN_STEPS:
        first_ok = earliest_steps(pb, b_hi, deadline)                                # (nw, nv)
        b_hi = b_hi * (np.arange(1, pb.steps + 1)[None, None, :] >= first_ok[:, :, None])
    cx = _Ctx(pb, tighten)
    b, tp, tbar = _visit_columns(cx, b_hi)
    cx.add_state()
    dynamics(cx.rows, cx.s, cx.f, pb.pm)
    polygon_limit(cx.rows, "max_force", cx.f, o.polygon_sides, o.fmax_n)
    polygon_limit(cx.rows, "max_velocity", cx.s[:, 1:, 2:4], o.polygon_sides, o.vmax_mps)
    _zones(cx)
    groups = _visit_rows(cx, b, tp, tbar)
    if pb.vmin_mps > 0.0:
        _min_speed(cx)
    _threats(cx)
    if pb.turn_accel_mps2 is not None:
        turn_rows(cx.rows, cx.s, pb)
    if o.separation_m:
        separation_rows(cx.cols, cx.rows, cx.s, pb, cx.m_lo, cx.m_hi, cx.big_r)
    info = {"formulation": "improved", "symmetric_groups": [[pb.uav_ids[p] for p in grp] for grp in groups],
            "notes": cx.notes}
    return assemble(cx.cols, cx.rows, info=info)


def _visit_columns(cx: _Ctx, b_hi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Completion times and visit binaries (b, tp, tbar), with the objective's costs."""
    pb, cols = cx.pb, cx.cols
    o = pb.options
    nv, nw, nt, g = pb.nv, pb.nw, pb.steps, int(o.visits)
    tp = cols.add("tp", (nv,), 0.0, nt, integer=True, cost=o.epsilon)
    tbar = cols.add("tbar", (), earliest_mission_end(b_hi), nt, integer=True, cost=1.0)
    step_no = np.arange(1, nt + 1, dtype=float)
    b_cost = 0.0
    if nw and np.ptp(pb.values) > 0 and pb.values.mean() > 0:
        # Values only matter where they differ; with equal values the term would repeat
        # sum tp's information and only slow the proof.
        weights = pb.values / pb.values.mean()
        b_cost = o.epsilon * weights[:, None, None] * step_no[None, None, :] / g
    b = cols.add("b", (nw, nv, nt), 0.0, b_hi, binary=True, cost=b_cost)
    return b, tp, tbar


def _visit_rows(cx: _Ctx, b: np.ndarray, tp: np.ndarray, tbar: np.ndarray) -> list[list[int]]:
    """Rows of the visits and completion times; returns the symmetry groups."""
    pb, rows = cx.pb, cx.rows
    o = pb.options
    nv, nw, nt, g = pb.nv, pb.nw, pb.steps, int(o.visits)
    step_no = np.arange(1, nt + 1, dtype=float)
    posv = cx.s[:, 1:, 0:2]
    for axis in (0, 1):
        coord = bcast(posv[None, :, :, axis], (nw, nv, nt)).ravel()
        val = bcast(pb.targets_m[:, None, None, axis], (nw, nv, nt)).ravel()
        lo = bcast(cx.m_lo[None, :, 1:, axis], (nw, nv, nt)).ravel()
        hi = bcast(cx.m_hi[None, :, 1:, axis], (nw, nv, nt)).ravel()
        at_point(rows, "target", coord, b.ravel(), val, lo, hi, cx.big_r)
    rows.add("hit_target", b.reshape(nw, nv * nt), 1.0, g, g)
    if g > 1:
        rows.add("distinct_steps", b.transpose(0, 2, 1).reshape(nw * nt, nv), 1.0, -INF, 1.0)
    if o.one_target_per_uav:
        _one_target(cx, b)
    if g == 1:
        # One visit per target in all: sum_t b[i, p, t] <= 1, so the thesis's aggregated
        # row is valid, implies the per-step rows and has the tighter LP relaxation.
        vc = np.concatenate((bcast(tp[None, :, None], (nw, nv, 1)), b), axis=-1).reshape(nw * nv, nt + 1)
        rows.add("vehicle_completion_t", vc, np.r_[1.0, -step_no], 0.0, INF)
    else:
        comp = np.stack((bcast(tp[None, :, None], b.shape), b), axis=-1).reshape(-1, 2)
        coef = np.stack((np.ones(b.shape), -bcast(step_no, b.shape)), axis=-1).reshape(-1, 2)
        rows.add("vehicle_completion_t", comp, coef, 0.0, INF)
    rows.add("mission_completion_t", np.column_stack((np.full(nv, tbar), tp)), np.array([1.0, -1.0]), 0.0, INF)
    groups = symmetric_groups(pb)
    for grp in groups:
        pairs = np.column_stack((tp[grp[:-1]], tp[grp[1:]]))
        rows.add("symmetry", pairs, np.array([1.0, -1.0]), 0.0, INF)
    return groups


def _one_target(cx: _Ctx, b: np.ndarray) -> None:
    nw, nv, nt = b.shape
    if int(cx.pb.options.visits) == 1:
        cx.rows.add("one_target", b.transpose(1, 0, 2).reshape(nv, nw * nt), 1.0, -INF, 1.0)
        return
    a = cx.cols.add("assign", (nw, nv), 0.0, 1.0, binary=True)
    link = np.stack((b, bcast(a[:, :, None], b.shape)), axis=-1).reshape(-1, 2)
    cx.rows.add("one_target", link, np.array([1.0, -1.0]), -INF, 0.0)
    cx.rows.add("one_target", a.T, 1.0, -INF, 1.0)


def _zones(cx: _Ctx) -> None:
    """Inter-sample avoidance: both ends of segment (t, t+1) beyond the same face."""
    pb, nv, nt = cx.pb, cx.pb.nv, cx.pb.steps
    pos = cx.s[:, :, 0:2]
    for j, pc in enumerate(pb.pieces):
        k = pc.faces
        d = cx.cols.add(f"d{j}", (k, nv, nt), 0.0, 1.0, binary=True)
        start_inside = np.array([pc.contains(tuple(pb.p0_m[p])) for p in range(nv)])
        for end in (0, 1):                                   # segment start, segment end
            P = bcast(pos[None, :, end:nt + end], (k, nv, nt, 2))
            L = bcast(cx.m_lo[None, :, end:nt + end], (k, nv, nt, 2))
            H = bcast(cx.m_hi[None, :, end:nt + end], (k, nv, nt, 2))
            n = bcast(pc.normals[:, None, None, :], (k, nv, nt, 2))
            c = bcast(pc.offsets_m[:, None, None], (k, nv, nt))
            keep = np.ones((k, nv, nt), bool)
            if end == 0:
                # A start inside a circle's circumscribing polygon (but outside the circle)
                # cannot satisfy its first segment; that segment keeps only its end point.
                keep[:, start_inside, 0] = False
            outside_face(cx.rows, "noflyzone", P[keep], d[keep], n[keep], c[keep], L[keep], H[keep], cx.big_r)
        cx.rows.add("noflyzone", d.reshape(k, -1).T, 1.0, -INF, k - 1)
        for p in np.flatnonzero(start_inside):
            cx.notes.append(f"{pb.uav_ids[p]} starts inside the polygon used for {pc.zone_id}; "
                            "its first segment is checked at its end point only")


def _min_speed(cx: _Ctx) -> None:
    """Beyond one face of the inner polygon (faces at vmin) at every step."""
    pb = cx.pb
    nv, nt, m, vmin = pb.nv, pb.steps, pb.options.polygon_sides, pb.vmin_mps
    u = polygon_coefficients(m)                                        # (M, 2)
    c_v = cx.cols.add("vmin", (nv, nt, m), 0.0, 1.0, binary=True)
    # Valid for any velocity inside the speed polygon, tightened or not (u . v >= -vmax).
    big_v = vmin + pb.vmax_poly_mps
    vel = bcast(cx.s[:, 1:, None, 2:4], (nv, nt, m, 2))
    vcols = np.concatenate((vel, c_v[..., None]), axis=-1).reshape(-1, 3)
    vvals = np.concatenate((bcast(u, (nv, nt, m, 2)), np.full((nv, nt, m, 1), -big_v)), axis=-1).reshape(-1, 3)
    cx.rows.add("min_speed", vcols, vvals, vmin - big_v, INF)
    cx.rows.add("min_speed", c_v.reshape(-1, m), 1.0, 1.0, INF)


def _threats(cx: _Ctx) -> None:
    """A cost per step inside a threat's range."""
    pb, cols = cx.pb, cx.cols
    nv, nt = pb.nv, pb.steps
    posv = cx.s[:, 1:, 0:2]
    bx = pb.boxes
    for j, (pc, pok) in enumerate(pb.threat_pieces):
        k = pc.faces
        # Steps whose box misses the range polygon cannot be inside: no variables for them.
        lo, hi = bx.pos_lo_m[:, 1:], bx.pos_hi_m[:, 1:]
        vmin_x, vmin_y = pc.vertices_m.min(axis=0)
        vmax_x, vmax_y = pc.vertices_m.max(axis=0)
        near = (lo[..., 0] <= vmax_x) & (hi[..., 0] >= vmin_x) & (lo[..., 1] <= vmax_y) & (hi[..., 1] >= vmin_y)
        if not near.any():
            continue
        inside = cols.add(f"threat{j}", (nv, nt), 0.0, near.astype(float), cost=pb.options.threat_cost * pok)
        e = cols.add(f"threat{j}_face", (k, nv, nt), 0.0, bcast(near, (k, nv, nt)).astype(float), binary=True)
        P = bcast(posv[None], (k, nv, nt, 2))[:, near]
        n = bcast(pc.normals[:, None, None, :], (k, nv, nt, 2))[:, near]
        c = bcast(pc.offsets_m[:, None, None], (k, nv, nt))[:, near]
        L = bcast(cx.m_lo[None, :, 1:], (k, nv, nt, 2))[:, near]
        H = bcast(cx.m_hi[None, :, 1:], (k, nv, nt, 2))[:, near]
        outside_face(cx.rows, "threat", P.reshape(-1, 2), e[:, near].ravel(), n.reshape(-1, 2), c.ravel(),
                     L.reshape(-1, 2), H.reshape(-1, 2), cx.big_r)
        # Outside the polygon (some face kept) unless the step pays for being inside.
        ecols = np.concatenate((e[:, near].T, inside[near][:, None]), axis=1)
        cx.rows.add("threat", ecols, np.r_[np.ones(k), -1.0], -INF, k - 1)
