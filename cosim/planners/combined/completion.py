"""Complete a visit assignment into a full MIP start, one UAV at a time.

Given which UAV visits which target (from the decoupled plan, :mod:`.warmstart`), the
improved model falls apart into independent single-UAV models: nothing but ``tbar``, the
symmetry rows and one-target-per-UAV couple the UAVs. Each single-UAV model, visiting its
own targets at steps of its choosing, is a small MILP that HiGHS
solves far faster than the whole model with the visits fixed (measured: 9.4 s for four UAVs
at 30 steps through HiGHS's own completion of a partial start). From the UAVs' trajectories
every integer column of the whole model follows directly (a face each segment clears, a
face of the minimum-speed polygon each step clears, the threat faces), so HiGHS is given
all integer values and only has to solve one LP to accept the start.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from cosim.planners.combined import solve as _solve
from cosim.planners.combined.bounds import StepBoxes
from cosim.planners.combined.model import Milp
from cosim.planners.combined.problem import Problem
from cosim.planners.combined.rowlib import polygon_coefficients

#: Slack (m or m/s) below which a face counts as not cleared by a start's point.
_TOL = 1e-7


def _single_uav(pb: Problem, p: int, targets: list[int]) -> Problem:
    bx = pb.boxes
    boxes = StepBoxes(bx.pos_lo_m[p:p + 1], bx.pos_hi_m[p:p + 1], bx.vel_lo_mps[p:p + 1], bx.vel_hi_mps[p:p + 1])
    return dataclasses.replace(
        pb, uav_ids=(pb.uav_ids[p],), p0_m=pb.p0_m[p:p + 1], v0_mps=pb.v0_mps[p:p + 1],
        target_ids=tuple(pb.target_ids[i] for i in targets), targets_m=pb.targets_m[targets].reshape(-1, 2),
        values=pb.values[targets], boxes=boxes,
        options=dataclasses.replace(pb.options, one_target_per_uav=False, warm_start=False))


def _trajectory(pb: Problem, p: int, targets: list[int], steps: np.ndarray | None, time_limit_s: float
                ) -> tuple[np.ndarray, np.ndarray, float] | None:
    """UAV ``p`` alone visiting ``targets`` (indices): its states (Nt+1, 4), its visits
    (len(targets), Nt) and the HiGHS time; None if HiGHS finds no trajectory in time.

    ``steps`` (len(targets), Nt), when given, fixes the visit steps (the decoupled plan's
    steps at cruise speed: quick when they fit); without it the model picks them.
    """
    from cosim.planners.combined.improved import build_improved  # improved imports this module's users

    milp = build_improved(_single_uav(pb, p, targets))
    if steps is not None:
        cols = milp.blocks["b"]
        want = steps[:, None, :]
        if np.any(want > milp.col_hi[cols] + 0.5):
            return None  # a visit the implied bounds already rule out
        lo, hi = milp.col_lo.copy(), milp.col_hi.copy()
        lo[cols] = hi[cols] = want
        milp = dataclasses.replace(milp, col_lo=lo, col_hi=hi)
    h = _solve.load(milp, time_limit_s=time_limit_s, max_nodes=pb.options.max_nodes)
    h.setOptionValue("mip_max_improving_sols", 1)  # any trajectory will do as a start
    sol = _solve.run(h)
    if sol.x is None:
        return None
    return sol.x[milp.blocks["s"]][0], np.round(sol.x[milp.blocks["b"]][:, 0, :]), sol.run_s


def _clear_face(normals: np.ndarray, offsets: np.ndarray, *points: np.ndarray) -> int | None:
    """The face (index) that every point in ``points`` is beyond, with the most slack."""
    slack = np.min([normals @ q - offsets for q in points], axis=0)
    k = int(np.argmax(slack))
    return k if slack[k] >= -_TOL else None


def _uav_trajectories(pb: Problem, b_start: np.ndarray, time_limit_s: float
                      ) -> tuple[np.ndarray, np.ndarray, float] | None:
    """Each UAV's states (Nv, Nt+1, 4) and visits (Nw, Nv, Nt) for the visits ``b_start``,
    and the HiGHS time (s); None when a UAV's trajectory is not found in time."""
    nv, nt = pb.nv, pb.steps
    t0 = time.perf_counter()
    states = np.zeros((nv, nt + 1, 4))
    b = np.zeros((pb.nw, nv, nt))
    run_s = 0.0
    for p in range(nv):
        left = time_limit_s - (time.perf_counter() - t0)
        if left <= 0.0:
            return None
        targets = [int(i) for i in np.flatnonzero(b_start[:, p].any(axis=1))]
        # Each UAV may use what is left: single-UAV models differ a lot in difficulty.
        # First at the decoupled plan's steps, then (if those do not fit) at any steps.
        t1 = time.perf_counter()
        got = _trajectory(pb, p, targets, b_start[targets, p, :], left)
        if got is None:
            got = _trajectory(pb, p, targets, None, left - (time.perf_counter() - t1))
        if got is None:
            return None
        states[p], b[targets, p, :], dt = got
        run_s += dt
    return states, b, run_s


def _last_steps(b: np.ndarray) -> np.ndarray:
    """Each UAV's last visit step (1-based; 0 for a UAV that visits nothing), shape (Nv,)."""
    visits: np.ndarray = np.any(b, axis=0)                               # (nv, nt)
    step = np.arange(1, visits.shape[1] + 1)
    return np.where(np.any(visits, axis=1), (visits * step).max(axis=1), 0)


def _order_symmetric(milp: Milp, pb: Problem, states: np.ndarray, b: np.ndarray, last: np.ndarray) -> None:
    """Swap identical UAVs' plans in place so that ``last`` is non-increasing in each group."""
    for grp in milp.info.get("symmetric_groups", []):
        # Identical UAVs may swap plans; the symmetry rows want tp non-increasing in a group.
        idx = np.array([pb.uav_ids.index(u) for u in grp])
        order = idx[np.argsort(-last[idx], kind="stable")]
        states[idx], b[:, idx], last[idx] = states[order], b[:, order], last[order]


def _piece_faces(pb: Problem, pos: np.ndarray) -> dict[str, np.ndarray] | None:
    """The ``d{j}`` columns: per obstacle piece a face each segment of ``pos`` (Nv, Nt+1, 2)
    clears (0) and the rest 1; None when a segment clears no face."""
    nv, nt = pb.nv, pb.steps
    x: dict[str, np.ndarray] = {}
    for j, pc in enumerate(pb.pieces):
        d = np.ones((pc.faces, nv, nt))
        for p in range(nv):
            start_inside = pc.contains(tuple(pb.p0_m[p]))
            for t in range(nt):
                ends = (pos[p, t + 1],) if (t == 0 and start_inside) else (pos[p, t], pos[p, t + 1])
                k = _clear_face(pc.normals, pc.offsets_m, *ends)
                if k is None:
                    return None
                d[k, p, t] = 0.0
        x[f"d{j}"] = d
    return x


def _vmin_faces(pb: Problem, vel: np.ndarray) -> np.ndarray | None:
    """The ``vmin`` columns: per step the minimum-speed polygon's face the velocity of
    ``vel`` (Nv, Nt+1, 2) is beyond most; None when a step is slower than ``vmin_mps``."""
    u = polygon_coefficients(pb.options.polygon_sides)
    proj = np.einsum("mk,ptk->ptm", u, vel[:, 1:])                    # (nv, nt, M)
    c = np.zeros_like(proj)
    best = proj.argmax(axis=-1)
    np.put_along_axis(c, best[..., None], 1.0, axis=-1)
    if np.any(np.take_along_axis(proj, best[..., None], axis=-1) < pb.vmin_mps - _TOL):
        return None
    return c


def _threat_faces(milp: Milp, pb: Problem, pos: np.ndarray) -> dict[str, np.ndarray]:
    """The ``threat{j}_face`` columns the model has: a face each point of ``pos`` clears
    (0), where the model's bounds leave the column free."""
    nv, nt = pb.nv, pb.steps
    x: dict[str, np.ndarray] = {}
    for j, (pc, _pok) in enumerate(pb.threat_pieces):
        name = f"threat{j}_face"
        if name not in milp.blocks:
            continue
        near = milp.col_hi[milp.blocks[name]] > 0.5                        # (K, nv, nt)
        e = np.ones((pc.faces, nv, nt))
        for p in range(nv):
            for t in range(nt):
                k = _clear_face(pc.normals, pc.offsets_m, pos[p, t + 1])
                if k is not None:
                    e[k, p, t] = 0.0
        x[name] = e * near
    return x


def _integer_columns(milp: Milp, x: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The indices and values of the integer columns among the blocks ``x`` gives."""
    idx = np.concatenate([milp.blocks[name].ravel() for name in x])
    val = np.concatenate([np.asarray(v, float).ravel() for v in x.values()])
    keep = milp.integrality[idx] == 1
    return idx[keep], val[keep]


def complete_start(milp: Milp, pb: Problem, b_start: np.ndarray, time_limit_s: float
                   ) -> tuple[np.ndarray, np.ndarray, float] | None:
    """All integer columns of ``milp`` for the visits ``b_start``, and the HiGHS time.

    Parameters
    ----------
    b_start : ndarray, shape (Nw, Nv, Nt)
        The visits to start from (each target by one UAV at one step); a UAV whose steps
        do not fit its dynamics keeps its targets at steps of its own choosing.
    time_limit_s : float
        Shared by the single-UAV solves.

    Returns None when a UAV's trajectory is not found in time. Identical UAVs swap plans
    where the symmetry rows need it.
    """
    got = _uav_trajectories(pb, b_start, time_limit_s)
    if got is None:
        return None
    states, b, run_s = got
    last = _last_steps(b)
    _order_symmetric(milp, pb, states, b, last)
    pos, vel = states[..., 0:2], states[..., 2:4]
    x: dict[str, np.ndarray] = {"b": b}
    x["tp"] = last.astype(float)
    x["tbar"] = np.array(float(last.max()))
    d = _piece_faces(pb, pos)
    if d is None:
        return None
    x.update(d)
    if "vmin" in milp.blocks:
        c = _vmin_faces(pb, vel)
        if c is None:
            return None
        x["vmin"] = c
    x.update(_threat_faces(milp, pb, pos))
    idx, val = _integer_columns(milp, x)
    return idx, val, run_s
