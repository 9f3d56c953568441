"""Task allocation (thesis section 2.2, ``mmkp_new.m``) without enumerating permutations.

- One target per UAV, min-sum: the thesis's MMKP is a linear assignment problem, solved by
  :func:`scipy.optimize.linear_sum_assignment`.
- One target per UAV, min-max: a bottleneck assignment (bisection on the completion time
  with the same solver), then the least total cost among the min-max optima.
- Several targets per UAV (Bellingham et al.'s MMKP): every visit order up to
  ``max_tasks_per_uav`` is enumerated per UAV, only the cheapest order of each target set is
  kept (both objectives depend only on a sequence's total), and the selection is a MILP on
  HiGHS: at most one sequence per UAV, every target in exactly one chosen sequence.

Unequal counts follow the thesis: with more UAVs than targets the most valuable target is
duplicated (the duplicate has value 0 and the original's value is halved at each duplicate, so
a target worth more than twice the next one draws a third UAV); with more targets than UAVs
the lowest-valued ones are hidden until a visible one is done.
"""

from __future__ import annotations

import itertools
import os
import sys
from dataclasses import dataclass

import highspy
import numpy as np
from scipy.optimize import linear_sum_assignment

from cosim.errors import NoPlanError
from cosim.scenario.model import Target

#: Stand-in for an impossible pairing in the assignment solver (finite, so it can report).
_BIG = 1e200


@dataclass(frozen=True)
class Slots:
    """Which targets the one-per-UAV allocation sees.

    Attributes
    ----------
    slots : tuple of int
        Target index per slot (repeated for duplicates).
    values : tuple of float
        Value per slot (0 for a duplicate).
    hidden : tuple of int
        Targets hidden until a visible one is done.
    """

    slots: tuple[int, ...]
    values: tuple[float, ...]
    hidden: tuple[int, ...]


def make_slots(targets: tuple[Target, ...], n_uav: int) -> Slots:
    """The thesis's duplicated or hidden targets, so that there are as many slots as UAVs."""
    nt = len(targets)
    if nt == 0:
        return Slots((), (), ())
    if nt > n_uav:
        order = sorted(range(nt), key=lambda k: -targets[k].value)  # stable: file order on ties
        visible = sorted(order[:n_uav])
        return Slots(tuple(visible), tuple(targets[k].value for k in visible), tuple(sorted(order[n_uav:])))
    values = [t.value for t in targets]
    slots = list(range(nt))
    slot_values = list(values)
    while len(slots) < n_uav:
        k = int(np.argmax(values))
        slots.append(k)
        slot_values.append(0.0)
        values[k] /= 2.0
    return Slots(tuple(slots), tuple(slot_values), ())


def _lsa(cost: np.ndarray) -> tuple[np.ndarray, bool]:
    c = np.where(np.isfinite(cost), cost, _BIG)
    rows, cols = linear_sum_assignment(c)
    ok = bool(np.all(np.isfinite(cost[rows, cols])))
    out = np.full(cost.shape[0], -1)
    out[rows] = cols
    return out, ok


def assign_one_per_uav(cost: np.ndarray, time_s: np.ndarray, objective: str) -> np.ndarray:
    """Column chosen for each row (UAV) of a square ``cost`` matrix.

    Parameters
    ----------
    cost : ndarray, shape (n, n)
        Cost of each UAV-slot pairing; ``inf`` where there is no path.
    time_s : ndarray, shape (n, n)
        Completion time of each pairing, seconds (used by ``min-max``).
    objective : str
        ``"min-sum"`` or ``"min-max"``.

    Raises
    ------
    NoPlanError
        No assignment with a path for every UAV.
    """
    best, ok = _lsa(cost)
    if not ok:
        raise NoPlanError("no assignment gives every UAV a target it has a path to")
    if objective != "min-max":
        return best
    levels = np.unique(time_s[np.isfinite(cost)])
    lo, hi = 0, len(levels) - 1
    while lo < hi:
        mid = (lo + hi) // 2
        _, ok = _lsa(np.where(time_s <= levels[mid], cost, np.inf))
        if ok:
            hi = mid
        else:
            lo = mid + 1
    out, _ = _lsa(np.where(time_s <= levels[lo], cost, np.inf))
    return out


def best_sequences(first: np.ndarray, legs: np.ndarray, max_tasks: int
                   ) -> tuple[list[list[tuple[int, ...]]], np.ndarray]:
    """The cheapest visiting order of every target set of up to ``max_tasks`` targets.

    Parameters
    ----------
    first : ndarray, shape (U, T)
        Cost from each UAV to each target.
    legs : ndarray, shape (T, T)
        Cost from target to target.
    max_tasks : int

    Returns
    -------
    orders : list of list of tuple of int
        ``orders[u][s]``: UAV ``u``'s cheapest visiting order of target set ``s``.
    cost : ndarray, shape (U, S)
        Its cost (``inf`` where a leg has no path).
    """
    n_uav, nt = first.shape
    costs, orders = [], []
    for k in range(1, min(max_tasks, nt) + 1):
        perms = np.array(list(itertools.permutations(range(nt), k)), dtype=int).reshape(-1, k)
        chain = legs[perms[:, :-1], perms[:, 1:]].sum(axis=1) if k > 1 else np.zeros(len(perms))
        total = first[:, perms[:, 0]] + chain[None, :]
        key = np.sort(perms, axis=1)
        uniq, inv = np.unique(key, axis=0, return_inverse=True)
        inv = inv.reshape(-1)
        best = np.full((n_uav, len(uniq)), np.inf)
        arg = np.zeros((n_uav, len(uniq)), dtype=int)
        for u in range(n_uav):
            srt = np.lexsort((total[u], inv))
            first_of = np.ones(len(srt), dtype=bool)
            first_of[1:] = inv[srt][1:] != inv[srt][:-1]
            pick = srt[first_of]
            best[u, inv[pick]] = total[u, pick]
            arg[u, inv[pick]] = pick
        costs.append(best)
        orders.append(perms[arg])
    cost = np.concatenate(costs, axis=1)
    order = [[tuple(int(x) for x in o) for blk in orders for o in blk[u]] for u in range(n_uav)]
    return order, cost


def _quiet_highs() -> highspy.Highs:
    """A HiGHS instance with logging off.

    HiGHS writes its banner to the process's standard output when the first instance is
    built, before any option can be set; ``--json`` output must stay clean, so that one
    construction runs with file descriptor 1 pointed at the null device.
    """
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 1)
            h = highspy.Highs()
    finally:
        os.dup2(saved, 1)
        os.close(saved)
    h.setOptionValue("output_flag", False)
    return h


def _solve_milp(c: np.ndarray, a_rows: list[np.ndarray], a_cols: list[np.ndarray], a_vals: list[np.ndarray],
                row_lo: np.ndarray, row_hi: np.ndarray, integer: np.ndarray, col_hi: np.ndarray) -> np.ndarray:
    """Solve min c x subject to row bounds, with the matrix given as COO parts (HiGHS)."""
    rows = np.concatenate(a_rows)
    cols = np.concatenate(a_cols)
    vals = np.concatenate(a_vals)
    order = np.lexsort((rows, cols))
    rows, cols, vals = rows[order], cols[order], vals[order]
    n = len(c)
    start = np.searchsorted(cols, np.arange(n + 1))
    lp = highspy.HighsLp()
    lp.num_col_ = n
    lp.num_row_ = len(row_lo)
    lp.col_cost_ = c.astype(float)
    lp.col_lower_ = np.zeros(n)
    lp.col_upper_ = col_hi.astype(float)
    lp.row_lower_ = row_lo.astype(float)
    lp.row_upper_ = row_hi.astype(float)
    lp.a_matrix_.format_ = highspy.MatrixFormat.kColwise
    lp.a_matrix_.start_ = start.astype(np.int32)
    lp.a_matrix_.index_ = rows.astype(np.int32)
    lp.a_matrix_.value_ = vals.astype(float)
    lp.integrality_ = [highspy.HighsVarType.kInteger if b else highspy.HighsVarType.kContinuous
                       for b in integer]
    h = _quiet_highs()
    h.passModel(lp)
    h.run()
    status = h.getModelStatus()
    if status != highspy.HighsModelStatus.kOptimal:
        raise NoPlanError(f"the multi-task allocation has no solution ({h.modelStatusToString(status)})")
    return np.asarray(h.getSolution().col_value)


def assign_multi(first: np.ndarray, legs: np.ndarray, speed_mps: np.ndarray, max_tasks: int,
                 objective: str) -> list[tuple[int, ...]]:
    """Target sequence for each UAV (possibly empty), every target visited once.

    Parameters
    ----------
    first : ndarray, shape (U, T)
        Cost from each UAV to each target (``inf``: no path).
    legs : ndarray, shape (T, T)
        Cost between targets.
    speed_mps : ndarray, shape (U,)
        Speeds, for completion times (``min-max``).
    max_tasks : int
    objective : str
    """
    n_uav, nt = first.shape
    if nt == 0:
        return [() for _ in range(n_uav)]
    if nt > n_uav * max_tasks:
        raise NoPlanError(f"{nt} targets cannot be visited by {n_uav} UAVs with at most "
                          f"{max_tasks} tasks each")
    orders, cost = best_sequences(first, legs, max_tasks)
    u_idx, s_idx = np.nonzero(np.isfinite(cost))
    c = cost[u_idx, s_idx]
    n = len(c)
    sets = [orders[int(u)][int(s)] for u, s in zip(u_idx, s_idx, strict=True)]
    # rows: one per UAV (at most one sequence), one per target (exactly once)
    r_u = u_idx
    r_t = np.concatenate([np.asarray(sq, dtype=int) for sq in sets]) + n_uav if n else np.zeros(0, int)
    c_t = np.repeat(np.arange(n), [len(sq) for sq in sets])
    rows, cols, vals = [r_u, r_t], [np.arange(n), c_t], [np.ones(n), np.ones(len(c_t))]
    lo = np.concatenate([np.zeros(n_uav), np.ones(nt)])
    hi = np.ones(n_uav + nt)
    covered = np.zeros(nt, bool)
    if len(r_t):
        covered[r_t - n_uav] = True
    if not covered.all():
        raise NoPlanError(f"no UAV has a path to target index {int(np.flatnonzero(~covered)[0])}")
    integer = np.ones(n, bool)
    col_hi = np.ones(n)
    if objective == "min-max":
        t = c / speed_mps[u_idx]
        # Stage 1: least completion time T (extra column), rows t x - T <= 0 per UAV.
        cc = np.concatenate([np.zeros(n), [1.0]])
        r2 = rows + [n_uav + nt + u_idx, n_uav + nt + np.arange(n_uav)]
        c2 = cols + [np.arange(n), np.full(n_uav, n)]
        v2 = vals + [t, -np.ones(n_uav)]
        lo2 = np.concatenate([lo, np.full(n_uav, -np.inf)])
        hi2 = np.concatenate([hi, np.zeros(n_uav)])
        x = _solve_milp(cc, r2, c2, v2, lo2, hi2, np.append(integer, False), np.append(col_hi, np.inf))
        t_star = x[-1]
        # Stage 2: least total cost among the min-max optima.
        col_hi = np.where(t <= t_star * (1 + 1e-9) + 1e-9, 1.0, 0.0)
    x = _solve_milp(c, rows, cols, vals, lo, hi, integer, col_hi)
    out: list[tuple[int, ...]] = [() for _ in range(n_uav)]
    for k in np.flatnonzero(x > 0.5):
        out[int(u_idx[k])] = sets[k]
    return out
