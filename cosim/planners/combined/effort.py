"""The last lexicographic stage (:mod:`.lexico`): the least force effort among the shortest plans.

With the visits and times of the length stage fixed (:data:`DECISIONS`), the model falls
apart into independent pieces, one per UAV (nothing else couples UAVs): the pieces are the
connected components of the rows over the free columns (``scipy.sparse.csgraph``), so no
formulation needs to say which columns belong to whom. Each piece holds its UAV's path
length (``<= L2_p + tol``; the length stage minimised every UAV's length on its own, as
nothing couples them once the visits are fixed) and minimises ``sum_j w_j |f_j|`` over its
forces with distinct fixed weights (:func:`effort_weights`): a generic linear objective has a
single optimal point, so the trajectory no longer depends on which of equally short
trajectories HiGHS met first. The binaries that only witness a constraint (which face a
segment clears, which face of the speed floor a velocity is beyond) stay free: fixing them
would make the answer depend on the length stage's arbitrary witnesses (seen on s1, s2 and
s5 under other random seeds).

Each piece is first solved as its LP relaxation (:func:`_relaxed_optimum`): a bound on the
piece's MILP that is its optimum whenever the relaxed point's continuous columns admit 0/1
witnesses (on s1-s5 always; on m1 one piece in four). Only the other pieces are solved as
MILPs.

HiGHS's QP solver would give a strictly convex objective (squared forces); it failed on m1's
model with every integer fixed (dual infeasibilities it could not remove) and does not take
integers, hence the weighted 1-norm.
"""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from cosim.planners.combined import solve as _solve
from cosim.planners.combined.model import INF, Milp

#: Integer blocks fixed to the length stage's values (the visits and completion times).
DECISIONS = ("b", "tp", "tbar", "assign")
#: Absolute MIP gap of each piece, in units of the weighted force 1-norm (N).
EFFORT_ABS_GAP_N = 1e-6


def effort_weights(n: int) -> np.ndarray:
    """Weights 1..1.5 of the force terms: distinct and fixed (the fractional parts of
    multiples of the golden ratio), so that the objective is generic."""
    return 1.0 + 0.5 * np.modf(np.arange(1, n + 1) * 0.6180339887498949)[0]


def effort_model(milp2: Milp, x2: np.ndarray, length_max_m: np.ndarray) -> Milp:
    """``milp2`` (the length stage's model) with the decisions of ``x2`` fixed, one length
    row per UAV (``length_max_m``, shape (Nv,)), and the weighted force 1-norm as objective
    (one column ``a_j >= |f_j|`` per force column, appended)."""
    n = milp2.columns
    lo, hi = milp2.col_lo.copy(), milp2.col_hi.copy()
    for name in DECISIONS:
        if name in milp2.blocks:
            cols = milp2.blocks[name].ravel()
            lo[cols] = hi[cols] = np.round(x2[cols])
    f = milp2.blocks["f"].ravel()
    nf = f.size
    lens = milp2.blocks["step_len"].reshape(length_max_m.size, -1)
    # Rows a_j - f_j >= 0 and a_j + f_j >= 0, then sum_t l[p, t] <= length_max_m[p].
    abs_cols = n + np.arange(nf)
    a_abs = sp.csr_matrix((np.r_[np.ones(nf), -np.ones(nf), np.ones(nf), np.ones(nf)],
                           (np.r_[np.arange(nf), np.arange(nf), nf + np.arange(nf), nf + np.arange(nf)],
                            np.r_[abs_cols, f, abs_cols, f])), shape=(2 * nf, n + nf))
    nv, nt = lens.shape
    a_len = sp.csr_matrix((np.ones(nv * nt), (np.repeat(np.arange(nv), nt), lens.ravel())), shape=(nv, n + nf))
    a = sp.vstack((sp.hstack((milp2.a, sp.csr_matrix((milp2.rows, nf)))), a_abs, a_len), format="csr")
    return dataclasses.replace(
        milp2, col_lo=np.r_[lo, np.zeros(nf)], col_hi=np.r_[hi, np.full(nf, INF)],
        integrality=np.r_[milp2.integrality, np.zeros(nf, np.int32)],
        is_binary=np.r_[milp2.is_binary, np.zeros(nf, bool)], a=a,
        row_lo=np.r_[milp2.row_lo, np.zeros(2 * nf), np.full(nv, -INF)],
        row_hi=np.r_[milp2.row_hi, np.full(2 * nf, INF), length_max_m],
        cost=np.r_[np.zeros(n), effort_weights(nf)])


def pieces(milp: Milp) -> list[np.ndarray]:
    """Free columns of ``milp`` grouped into independent pieces (connected through rows)."""
    free = np.flatnonzero(milp.col_lo < milp.col_hi)
    a = milp.a[:, free].tocsc()
    link = (abs(a.T) @ abs(a)).tocsr()
    count, label = connected_components(link, directed=False)
    order = np.argsort(label, kind="stable")
    bounds = np.searchsorted(label[order], np.arange(count + 1))
    return [free[order[bounds[k]:bounds[k + 1]]] for k in range(count)]


def _sub_model(milp: Milp, cols: np.ndarray, x: np.ndarray, a_csc: sp.csc_matrix) -> tuple[Milp, np.ndarray]:
    """The piece ``cols`` on its own: its rows, with the other columns' values (fixed) moved
    into the row bounds. ``a_csc`` is ``milp.a`` by columns (converted once for all
    pieces). Returns the sub-model and its rows' indices."""
    rows = np.unique(a_csc[:, cols].indices)
    others = x.copy()
    others[cols] = 0.0
    a_rows = milp.a[rows]
    shift = a_rows @ others
    sub = dataclasses.replace(
        milp, cost=milp.cost[cols], col_lo=milp.col_lo[cols], col_hi=milp.col_hi[cols],
        integrality=milp.integrality[cols], is_binary=milp.is_binary[cols], a=a_rows[:, cols].tocsr(),
        row_lo=milp.row_lo[rows] - shift, row_hi=milp.row_hi[rows] - shift, offset=0.0)
    return sub, rows


@dataclass(frozen=True)
class Effort:
    """The effort stage's answer.

    Attributes
    ----------
    x : ndarray or None
        The plan (columns of the length stage's model), None when a piece was not solved
        to optimality within the limits.
    run_s : float
        HiGHS's run time over all pieces' solves, seconds (building the pieces excluded).
    cpu_s : float
        Process CPU time of those runs, seconds.
    relaxed : int
        Pieces whose optimum came from the LP relaxation (:func:`_relaxed_optimum`).
    milp : int
        Pieces solved as MILPs.
    """

    x: np.ndarray | None
    run_s: float
    cpu_s: float
    relaxed: int
    milp: int


def effort_stage(milp2: Milp, x2: np.ndarray, length_max_m: np.ndarray, time_limit_s: float,
                 max_nodes: int | None) -> Effort:
    """The least-effort plan among those as short as ``x2``'s (columns of ``milp2``); its
    ``x`` is None when a piece is not solved to optimality within the limits (the caller
    keeps ``x2``). ``time_limit_s`` is shared by the pieces, ``max_nodes`` bounds each."""
    end = time.perf_counter() + time_limit_s
    model = effort_model(milp2, x2, length_max_m)
    f = milp2.blocks["f"].ravel()
    x = np.r_[x2, np.abs(x2[f])]
    fixed = model.col_lo == model.col_hi
    x[fixed] = model.col_lo[fixed]
    out = x.copy()
    runs: list[_solve.Solution] = []
    relaxed = solved = 0
    complete = True
    a_csc = model.a.tocsc()
    for cols in pieces(model):
        sub, _ = _sub_model(model, cols, x, a_csc)
        left = end - time.perf_counter()
        xs = _relaxed_optimum(sub, left, runs) if left > 0.0 else None
        relaxed += xs is not None
        if xs is None:
            xs = _piece_milp(sub, x[cols], end - time.perf_counter(), max_nodes, runs)
            solved += 1
        if xs is None:
            complete = False
            break
        out[cols] = xs
    return Effort(out[:milp2.columns] if complete else None, sum(r.run_s for r in runs),
                  sum(r.cpu_s for r in runs), relaxed, solved)


def _relaxed_optimum(sub: Milp, time_limit_s: float, runs: list[_solve.Solution]) -> np.ndarray | None:
    """The piece's optimum from its LP relaxation, or None when that is not shown to be one.

    The relaxation's optimum bounds the MILP's from below; when its continuous columns
    admit integer witnesses (a second solve with every continuous column fixed, nothing to
    minimise), the point is feasible for the MILP at that bound, so it is the MILP's optimum
    (unique in the weighted forces, and with them in the states). On s1-s5 every UAV piece
    passes: LP 0.7 ms and witnesses 0.15 ms against 5-25 ms for the piece's MILP (measured).
    Appends its HiGHS runs to ``runs``.
    """
    integer = sub.integrality > 0
    lp = dataclasses.replace(sub, integrality=np.zeros_like(sub.integrality))
    sol = _solve.run(_solve.load(lp, time_limit_s=time_limit_s))
    runs.append(sol)
    if sol.status != "optimal" or sol.x is None:
        return None
    if not integer.any():
        return sol.x
    lo, hi = sub.col_lo.copy(), sub.col_hi.copy()
    lo[~integer] = hi[~integer] = sol.x[~integer]
    witness = dataclasses.replace(sub, col_lo=lo, col_hi=hi, cost=np.zeros(sub.columns))
    sol_w = _solve.run(_solve.load(witness, time_limit_s=max(time_limit_s - sol.run_s, 1e-3)))
    runs.append(sol_w)
    return sol_w.x if sol_w.status == "optimal" else None


def _piece_milp(sub: Milp, start: np.ndarray, time_limit_s: float, max_nodes: int | None,
                runs: list[_solve.Solution]) -> np.ndarray | None:
    """The piece's MILP from the start ``start``, or None when not proved optimal in the
    limits. Appends its HiGHS run to ``runs``."""
    if time_limit_s <= 0.0:
        return None
    h = _solve.load(sub, time_limit_s=time_limit_s, max_nodes=max_nodes, rel_gap=0.0, abs_gap=EFFORT_ABS_GAP_N)
    # Presolve off: on m1's pieces it cost more than it saved (3.5 s against 7 s at the
    # root of a 468-column piece, measured).
    h.setOptionValue("presolve", "off")
    _solve.set_start(h, np.arange(sub.columns), start)
    sol = _solve.run(h)
    runs.append(sol)
    return sol.x if sol.status == "optimal" else None
