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
* Big-M from the field: every big-M row uses the smallest M valid over the implied bounds.
* Symmetry: UAVs with identical initial position *and* velocity are interchangeable, so
  their completion times are ordered. UAVs that differ in either are not identical and get
  no symmetry rows.
* No force at the last step (it would not act) and no speed row at step 0 (it is data).
"""

from __future__ import annotations

import numpy as np

from cosim.planners.combined.model import INF, Columns, Milp, Rows, assemble, bcast
from cosim.planners.combined.problem import Problem, earliest_mission_end
from cosim.planners.combined.reach import LP_REACH_MIN_STEPS, earliest_steps
from cosim.planners.combined.rowlib import at_point, dynamics, outside_face, polygon_coefficients, polygon_limit


def symmetric_groups(pb: Problem) -> list[list[int]]:
    """Groups (of size > 1) of UAVs with identical initial position and velocity."""
    groups: dict[tuple[float, ...], list[int]] = {}
    for p in range(pb.nv):
        key = tuple(np.round(np.r_[pb.p0_m[p], pb.v0_mps[p]], 9))
        groups.setdefault(key, []).append(p)
    return [g for g in groups.values() if len(g) > 1]


def build_improved(pb: Problem, *, deadline: float | None = None) -> Milp:
    """The improved MILP for ``pb`` (see the module docstring).

    ``deadline`` (``time.perf_counter()``) bounds the reachability LPs; past it the build
    raises :class:`~cosim.errors.NoPlanError`.
    """
    o = pb.options
    nv, nw, nt, g = pb.nv, pb.nw, pb.steps, int(o.visits)
    big_r = float(o.big_m) if o.big_m is not None else INF
    bx = pb.boxes
    notes: list[str] = []
    cols = Columns()

    b_hi = pb.visit_ub
    if nt >= LP_REACH_MIN_STEPS:
        first_ok = earliest_steps(pb, b_hi, deadline)                                # (nw, nv)
        b_hi = b_hi * (np.arange(1, nt + 1)[None, None, :] >= first_ok[:, :, None])
    tbar_min = earliest_mission_end(b_hi)
    tp = cols.add("tp", (nv,), 0.0, nt, integer=True, cost=o.epsilon)
    tbar = cols.add("tbar", (), tbar_min, nt, integer=True, cost=1.0)
    step_no = np.arange(1, nt + 1, dtype=float)
    b_cost = 0.0
    if nw and np.ptp(pb.values) > 0 and pb.values.mean() > 0:
        # Values only matter where they differ; with equal values the term would repeat
        # sum tp's information and only slow the proof.
        weights = pb.values / pb.values.mean()
        b_cost = o.epsilon * weights[:, None, None] * step_no[None, None, :] / g
    b = cols.add("b", (nw, nv, nt), 0.0, b_hi, binary=True, cost=b_cost)

    s_lo = np.concatenate((bx.pos_lo_m, bx.vel_lo_mps), axis=-1)
    s_hi = np.concatenate((bx.pos_hi_m, bx.vel_hi_mps), axis=-1)
    s = cols.add("s", (nv, nt + 1, 4), s_lo, s_hi)
    f = cols.add("f", (nv, nt, 2), -o.fmax_n, o.fmax_n)

    rows = Rows()
    dynamics(rows, s, f, pb.pm)
    polygon_limit(rows, "max_force", f, o.polygon_sides, o.fmax_n)
    polygon_limit(rows, "max_velocity", s[:, 1:, 2:4], o.polygon_sides, o.vmax_mps)

    # --- zones, inter-sample: both ends of segment (t, t+1) beyond the same face ---------
    pos = s[:, :, 0:2]
    for j, pc in enumerate(pb.pieces):
        k = pc.faces
        d = cols.add(f"d{j}", (k, nv, nt), 0.0, 1.0, binary=True)
        start_inside = np.array([pc.contains(tuple(pb.p0_m[p])) for p in range(nv)])
        for end in (0, 1):                                   # segment start, segment end
            P = bcast(pos[None, :, end:nt + end], (k, nv, nt, 2))
            L = bcast(bx.pos_lo_m[None, :, end:nt + end], (k, nv, nt, 2))
            H = bcast(bx.pos_hi_m[None, :, end:nt + end], (k, nv, nt, 2))
            n = bcast(pc.normals[:, None, None, :], (k, nv, nt, 2))
            c = bcast(pc.offsets_m[:, None, None], (k, nv, nt))
            keep = np.ones((k, nv, nt), bool)
            if end == 0:
                # A start inside a circle's circumscribing polygon (but outside the circle)
                # cannot satisfy its first segment; that segment keeps only its end point.
                keep[:, start_inside, 0] = False
            outside_face(rows, "noflyzone", P[keep], d[keep], n[keep], c[keep], L[keep], H[keep], big_r)
        rows.add("noflyzone", d.reshape(k, -1).T, 1.0, -INF, k - 1)
        for p in np.flatnonzero(start_inside):
            notes.append(f"{pb.uav_ids[p]} starts inside the polygon used for {pc.zone_id}; "
                         "its first segment is checked at its end point only")

    # --- visits ------------------------------------------------------------------------
    posv = s[:, 1:, 0:2]
    for axis in (0, 1):
        coord = bcast(posv[None, :, :, axis], (nw, nv, nt)).ravel()
        val = bcast(pb.targets_m[:, None, None, axis], (nw, nv, nt)).ravel()
        L = bcast(bx.pos_lo_m[None, :, 1:, axis], (nw, nv, nt)).ravel()
        H = bcast(bx.pos_hi_m[None, :, 1:, axis], (nw, nv, nt)).ravel()
        at_point(rows, "target", coord, b.ravel(), val, L, H, big_r)
    rows.add("hit_target", b.reshape(nw, nv * nt), 1.0, g, g)
    if g > 1:
        rows.add("distinct_steps", b.transpose(0, 2, 1).reshape(nw * nt, nv), 1.0, -INF, 1.0)
    if o.one_target_per_uav:
        if g == 1:
            rows.add("one_target", b.transpose(1, 0, 2).reshape(nv, nw * nt), 1.0, -INF, 1.0)
        else:
            a = cols.add("assign", (nw, nv), 0.0, 1.0, binary=True)
            link = np.stack((b, bcast(a[:, :, None], b.shape)), axis=-1).reshape(-1, 2)
            rows.add("one_target", link, np.array([1.0, -1.0]), -INF, 0.0)
            rows.add("one_target", a.T, 1.0, -INF, 1.0)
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

    # --- minimum speed: beyond one face of the inner polygon at every step ---------------
    if o.vmin_mps is not None and o.vmin_mps > 0.0:
        m = o.polygon_sides
        u = polygon_coefficients(m)                                        # (M, 2)
        c_v = cols.add("vmin", (nv, nt, m), 0.0, 1.0, binary=True)
        big_v = o.vmin_mps + pb.vmax_poly_mps
        vel = bcast(s[:, 1:, None, 2:4], (nv, nt, m, 2))
        vcols = np.concatenate((vel, c_v[..., None]), axis=-1).reshape(-1, 3)
        vvals = np.concatenate((bcast(u, (nv, nt, m, 2)),
                                np.full((nv, nt, m, 1), -big_v)), axis=-1).reshape(-1, 3)
        rows.add("min_speed", vcols, vvals, o.vmin_mps - big_v, INF)
        rows.add("min_speed", c_v.reshape(-1, m), 1.0, 1.0, INF)

    # --- threats: a cost per step inside a range ------------------------------------------
    for j, (pc, pok) in enumerate(pb.threat_pieces):
        k = pc.faces
        # Steps whose box misses the range polygon cannot be inside: no variables for them.
        lo, hi = bx.pos_lo_m[:, 1:], bx.pos_hi_m[:, 1:]
        vmin_x, vmin_y = pc.vertices_m.min(axis=0)
        vmax_x, vmax_y = pc.vertices_m.max(axis=0)
        near = (lo[..., 0] <= vmax_x) & (hi[..., 0] >= vmin_x) & (lo[..., 1] <= vmax_y) & (hi[..., 1] >= vmin_y)
        if not near.any():
            continue
        inside = cols.add(f"threat{j}", (nv, nt), 0.0, near.astype(float), cost=o.threat_cost * pok)
        e = cols.add(f"threat{j}_face", (k, nv, nt), 0.0, bcast(near, (k, nv, nt)).astype(float),
                     binary=True)
        P = bcast(posv[None], (k, nv, nt, 2))[:, near]
        n = bcast(pc.normals[:, None, None, :], (k, nv, nt, 2))[:, near]
        c = bcast(pc.offsets_m[:, None, None], (k, nv, nt))[:, near]
        L = bcast(lo[None], (k, nv, nt, 2))[:, near]
        H = bcast(hi[None], (k, nv, nt, 2))[:, near]
        outside_face(rows, "threat", P.reshape(-1, 2), e[:, near].ravel(), n.reshape(-1, 2), c.ravel(),
                     L.reshape(-1, 2), H.reshape(-1, 2), big_r)
        # Outside the polygon (some face kept) unless the step pays for being inside.
        ecols = np.concatenate((e[:, near].T, inside[near][:, None]), axis=1)
        rows.add("threat", ecols, np.r_[np.ones(k), -1.0], -INF, k - 1)

    info = {"formulation": "improved", "symmetric_groups": [[pb.uav_ids[p] for p in grp] for grp in groups],
            "notes": notes}
    return assemble(cols, rows, info=info)
