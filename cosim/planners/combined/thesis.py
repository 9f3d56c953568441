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

import copy
import threading
from dataclasses import dataclass

import numpy as np

from cosim.planners.combined.model import INF, Columns, Milp, Rows, assemble, bcast
from cosim.planners.combined.problem import Problem, earliest_mission_end, piece_groups
from cosim.planners.combined.rowlib import dynamics, polygon_limit

#: Appendix D's relaxation constant R.
THESIS_R = 1e5
#: Appendix C's bounds on tp and tbar (steps).
THESIS_TP_MAX = 30
THESIS_TBAR_MAX = 35


def _zone_values(pb: Problem, js: list[int], lo: np.ndarray, hi: np.ndarray,
                 big_r: float) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients (rows, 3) and lower bounds (rows,) of Eq. 16's face rows of pieces ``js``.

    The rows are (j, k, p, t) with terms (x, y, d): ``n . p - c >= -M d`` as in
    :func:`~cosim.planners.combined.rowlib.outside_face`, computed on broadcast inputs
    (same element-wise operations, so the same values); ``lo``/``hi`` are the positions'
    implied bounds, shape (Nv, Nt, 2).
    """
    k = pb.pieces[js[0]].faces
    shape = (len(js), k) + lo.shape[:2]
    n = np.array([pb.pieces[j].normals for j in js])[:, :, None, None, :]       # (nj, k, 1, 1, 2)
    c = np.array([pb.pieces[j].offsets_m for j in js])[:, :, None, None]        # (nj, k, 1, 1)
    # rowlib.box_min's terms with both axes at once: the same products, minima and sum.
    low = np.minimum(n * lo, n * hi)                                          # (nj, k, nv, nt, 2)
    m = np.clip(c - (low[..., 0] + low[..., 1]), 0.0, big_r)                  # (nj, k, nv, nt)
    vals = np.empty(shape + (3,))
    vals[..., 0:2] = n
    vals[..., 2] = m
    rlo = np.empty(shape)
    rlo[...] = c
    return vals.reshape(-1, 3), rlo.ravel()


def _target_values(pb: Problem, lo: np.ndarray, hi: np.ndarray,
                   big_r: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Eq. 17's rows (axis, i, p, t) as :func:`~cosim.planners.combined.rowlib.at_point` has them.

    Returns the coefficients (rows, 2) and upper bounds of the ``q - w <= M (1 - b)`` rows,
    then the coefficients and lower bounds of the ``q - w >= -M (1 - b)`` rows.
    """
    w = pb.targets_m.T[:, :, None, None]                                    # (2, nw, 1, 1)
    shape = (2, pb.nw) + lo.shape[:2]
    val = np.empty(shape)
    val[...] = w
    val = val.ravel()
    up = np.empty((val.shape[0], 2))
    up[:, 0] = 1.0
    up[:, 1] = np.clip(hi.transpose(2, 0, 1)[:, None] - w, 0.0, big_r).ravel()
    dn = np.empty((val.shape[0], 2))
    dn[:, 0] = 1.0
    m_dn = np.clip(w - lo.transpose(2, 0, 1)[:, None], 0.0, big_r).ravel()
    dn[:, 1] = -m_dn
    return up, val + up[:, 1], dn, val - m_dn


def build_thesis_reference(pb: Problem, *, tighten: bool = True) -> Milp:
    """Appendix C's MILP for ``pb`` built family by family (see the module docstring).

    :func:`build_thesis` returns the same model; this construction is its reference (and
    the template it fills in).
    """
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
    lo = s_lo[:, 1:, 0:2]
    hi = s_hi[:, 1:, 0:2]
    # Eq. 16 for all pieces with the same number of faces at once: rows (j, k, p, t).
    for (k, js), d in zip(groups, d_blocks, strict=True):
        fcols = np.empty(d.shape + (3,), dtype=np.int64)
        fcols[..., 0:2] = pos
        fcols[..., 2] = d
        fvals, fc = _zone_values(pb, js, lo, hi, big_r)
        rows.add("noflyzone", fcols.reshape(-1, 3), fvals, fc, INF)
        rows.add("noflyzone", d.transpose(0, 2, 3, 1).reshape(-1, k), 1.0, -INF, k - 1)

    # Eq. 17 for both coordinates at once: rows (axis, i, p, t).
    tcols = np.empty((2, nw, nv, nt, 2), dtype=np.int64)
    tcols[..., 0] = pos.transpose(2, 0, 1)[:, None]
    tcols[..., 1] = b
    pairs = tcols.reshape(-1, 2)
    up, up_hi, dn, dn_lo = _target_values(pb, lo, hi, big_r)
    rows.add("target", pairs, up, -INF, up_hi)
    rows.add("target", pairs, dn, dn_lo, INF)

    rows.add("hit_target", b.reshape(nw, -1), 1.0, o.visits, o.visits)
    steps = np.arange(1, nt + 1, dtype=float)
    # tp[p] >= sum_t t b[i, p, t]
    vc_cols = np.concatenate((bcast(tp[None, :, None], (nw, nv, 1)), b), axis=-1).transpose(1, 0, 2)
    rows.add("vehicle_completion_t", vc_cols.reshape(nv * nw, nt + 1), np.r_[1.0, -steps], 0.0, INF)
    rows.add("mission_completion_t", np.column_stack((np.full(nv, tbar), tp)), np.array([1.0, -1.0]), 0.0, INF)
    return assemble(cols, rows, info={"formulation": "thesis", "big_r": big_r, "tighten": tighten})


def _template_key(pb: Problem, groups: list[tuple[int, list[int]]]) -> tuple:
    """Everything but the data :func:`build_thesis` fills in per call: shapes and options.

    Two problems with the same key have models that differ only in the column bounds of
    ``b``, ``tbar`` and ``s``, the ``initial_cond`` bounds and the ``noflyzone`` face and
    ``target`` rows' coefficients and bounds.
    """
    o = pb.options
    shapes = tuple((k, len(js)) for k, js in groups)
    return (pb.nv, pb.nw, pb.steps, shapes, o.polygon_sides, pb.pm.dt_s, pb.pm.mass_kg, float(o.fmax_n),
            float(o.vmax_mps), o.big_m, float(o.epsilon), o.visits)


@dataclass(frozen=True)
class _Template:
    """A reference model and where its per-problem data sit (data offsets are CSR positions)."""

    milp: Milp
    zone_terms: tuple[tuple[int, int, int, int], ...]    # (data start, data end, row start, row end)
    target_terms: tuple[int, int, int, int, int]         # data start, mid, end; row start, mid
    init_rows: tuple[int, int]
    b_cols: tuple[int, int]                              # the contiguous column ranges of b, s
    s_cols: tuple[int, int]
    tbar_col: int


_templates: dict[tuple, _Template] = {}
_templates_lock = threading.Lock()
#: Templates kept (one per model shape and options; a few kB each).
TEMPLATE_CACHE_SIZE = 64


def _template(pb: Problem, groups: list[tuple[int, list[int]]]) -> _Template:
    """The template of ``pb``'s shape and options (``groups``: its :func:`piece_groups`)."""
    key = _template_key(pb, groups)
    t = _templates.get(key)
    if t is not None:
        return t
    milp = build_thesis_reference(pb)
    ptr = milp.a.indptr
    nv, nw, nt = pb.nv, pb.nw, pb.steps
    r = milp.families["noflyzone"][0] if "noflyzone" in milp.families else 0
    zone_terms = []
    for k, js in groups:
        face_rows = len(js) * k * nv * nt
        zone_terms.append((int(ptr[r]), int(ptr[r + face_rows]), r, r + face_rows))
        r += face_rows + len(js) * nv * nt                    # then the "at most K - 1" rows
    t0 = milp.families["target"][0]
    half = 2 * nw * nv * nt
    target_terms = (int(ptr[t0]), int(ptr[t0 + half]), int(ptr[t0 + 2 * half]), t0, t0 + half)
    for arr in (milp.cost, milp.col_lo, milp.col_hi, milp.integrality, milp.is_binary, milp.row_lo,
                milp.row_hi, milp.a.data, milp.a.indices, milp.a.indptr, *milp.blocks.values()):
        arr.setflags(write=False)                              # shared by every model of this shape
    b, s_block = milp.blocks["b"], milp.blocks["s"]
    t = _Template(milp, tuple(zone_terms), target_terms, milp.families["initial_cond"],
                  (int(b.flat[0]), int(b.flat[-1]) + 1), (int(s_block.flat[0]), int(s_block.flat[-1]) + 1),
                  int(milp.blocks["tbar"]))
    with _templates_lock:
        if len(_templates) >= TEMPLATE_CACHE_SIZE:
            _templates.clear()
        _templates[key] = t
    return t


def build_thesis(pb: Problem, *, tighten: bool = True) -> Milp:
    """Appendix C's MILP for ``pb`` (see the module docstring).

    The model's structure and most coefficients depend only on the shapes and options
    (:func:`_template_key`); they are built once by :func:`build_thesis_reference` and
    only the problem's data are written into copies of the arrays they change here. The result equals
    :func:`build_thesis_reference`'s (tested): the build's cost was per numpy call, and
    this makes far fewer.
    """
    if not tighten or pb.nw == 0:
        return build_thesis_reference(pb, tighten=tighten)
    groups = piece_groups(pb.pieces)
    t = _template(pb, groups)
    ref = t.milp
    bx = pb.boxes
    col_lo, col_hi = ref.col_lo.copy(), ref.col_hi.copy()
    b_hi = pb.visit_ub
    # Blocks are contiguous column ranges in their own order (Columns.add).
    col_hi[t.b_cols[0]:t.b_cols[1]] = b_hi.ravel()
    col_lo[t.tbar_col] = earliest_mission_end(b_hi)
    s_lo = col_lo[t.s_cols[0]:t.s_cols[1]].reshape(pb.nv, pb.steps + 1, 4)
    s_hi = col_hi[t.s_cols[0]:t.s_cols[1]].reshape(pb.nv, pb.steps + 1, 4)
    s_lo[..., 0:2], s_lo[..., 2:4] = bx.pos_lo_m, bx.vel_lo_mps
    s_hi[..., 0:2], s_hi[..., 2:4] = bx.pos_hi_m, bx.vel_hi_mps

    data = ref.a.data.copy()
    row_lo, row_hi = ref.row_lo.copy(), ref.row_hi.copy()
    r0, r1 = t.init_rows
    init = np.concatenate((pb.p0_m, pb.v0_mps), axis=1).ravel()
    row_lo[r0:r1] = init
    row_hi[r0:r1] = init
    lo = s_lo[:, 1:, 0:2]
    hi = s_hi[:, 1:, 0:2]
    big_r = ref.info["big_r"]
    for (_, js), (e0, e1, q0, q1) in zip(groups, t.zone_terms, strict=True):
        fvals, fc = _zone_values(pb, js, lo, hi, big_r)
        data[e0:e1] = fvals.ravel()
        row_lo[q0:q1] = fc
    e0, e1, e2, q0, q1 = t.target_terms
    up, up_hi, dn, dn_lo = _target_values(pb, lo, hi, big_r)
    data[e0:e1] = up.ravel()
    data[e1:e2] = dn.ravel()
    row_hi[q0:q1] = up_hi
    row_lo[q1:q1 + (q1 - q0)] = dn_lo
    # A shallow copy of the template's matrix with its own coefficients: the structure is
    # the template's (already checked by scipy), so the constructor's checks are skipped.
    # The arrays no problem changes (costs, integrality, the sparsity pattern) are the
    # template's own, read-only, like the blocks: nothing writes to a model's arrays.
    a = copy.copy(ref.a)
    a.data = data
    return Milp(ref.cost, col_lo, col_hi, ref.integrality, ref.is_binary, a, row_lo, row_hi,
                dict(ref.blocks), dict(ref.families), ref.offset, dict(ref.info))
