"""Why the combined MILP has no plan, in words a user can act on.

:func:`precheck` runs before any solve and catches what is certain from the data alone (a
target nobody can reach in Nt steps, a target inside a modelled zone, an initial velocity
outside the speed polygon, more visits than steps). :func:`explain_infeasible` runs after
HiGHS proves the whole model infeasible: it re-solves with one target at a time to name
the target that cannot be served at all, or says that they cannot all be served together.
"""

from __future__ import annotations

import dataclasses
import time
from functools import lru_cache
from typing import Callable

import numpy as np

from cosim.errors import NoPlanError
from cosim.planners.combined.problem import Problem, reach_table
from cosim.planners.combined.rowlib import polygon_coefficients


@lru_cache(maxsize=16)
def _speed_faces(sides: int) -> np.ndarray:
    """The ``sides``-gon's face directions and the four unit vectors, as columns (2, sides + 4)."""
    faces = np.column_stack((polygon_coefficients(sides).T, [[1.0, -1.0, 0.0, 0.0], [0.0, 0.0, 1.0, -1.0]]))
    faces.setflags(write=False)
    return faces


def _steps_text(pb: Problem) -> str:
    nt, dt = pb.steps, pb.options.dt_s
    return f"{nt} step{'s' if nt != 1 else ''} of {dt:g} s"


def precheck(pb: Problem, visit_ub: np.ndarray) -> None:
    """Raise :class:`NoPlanError` for causes that need no solve.

    Parameters
    ----------
    visit_ub : ndarray, shape (Nw, Nv, Nt)
        1 where a visit is possible by the implied bounds (see ``visit_upper_bounds``).
    """
    if pb.options.formulation == "thesis":
        _check_initial_speeds(pb)
    if pb.pieces and pb.nw:
        _check_targets_outside_zones(pb)
    _check_visits(pb, visit_ub)


def _check_initial_speeds(pb: Problem) -> None:
    """Raise for the first UAV whose initial velocity is outside the speed polygon or box."""
    o = pb.options
    coef = polygon_coefficients(o.polygon_sides)
    # One product for the common case (every UAV within its polygon and the box): the
    # box's faces are the unit vectors, whose products are the velocity components.
    if (pb.v0_mps @ _speed_faces(o.polygon_sides) <= o.vmax_mps + 1e-9).all():
        return
    bad = np.any(pb.v0_mps @ coef.T > o.vmax_mps + 1e-9, axis=1) | \
        np.any(np.abs(pb.v0_mps) > o.vmax_mps + 1e-9, axis=1)
    for q in np.flatnonzero(bad):
        raise NoPlanError(f"{pb.uav_ids[q]}'s initial speed {np.hypot(*pb.v0_mps[q]):.2f} m/s is beyond "
                          f"vmax_mps = {o.vmax_mps:g} (its {o.polygon_sides}-gon); lower it or raise vmax_mps")


def _check_targets_outside_zones(pb: Problem) -> None:
    """Raise for the first target inside a modelled no-fly-zone piece."""
    # All pieces' faces in one product (this runs before every build, whose cost is per
    # numpy call); the same comparisons as piece by piece, and the first piece (then
    # target) found inside raises, as the loop over pieces did.
    normals = np.concatenate([pc.normals for pc in pb.pieces])
    offsets = np.concatenate([pc.offsets_m for pc in pb.pieces])
    starts = np.cumsum([0] + [pc.faces for pc in pb.pieces[:-1]])
    inside = np.logical_and.reduceat(pb.targets_m @ normals.T < offsets + 1e-9, starts, axis=1)
    if inside.any():
        j = int(np.flatnonzero(inside.any(axis=0))[0])
        i = int(np.flatnonzero(inside[:, j])[0])
        raise NoPlanError(f"{pb.target_ids[i]} lies inside the polygon the {pb.options.formulation} formulation "
                          f"uses for no-fly zone {pb.pieces[j].zone_id}; no plan can visit it")


def _check_visits(pb: Problem, visit_ub: np.ndarray) -> None:
    """Raise for the first target no UAV reaches in time (or at too few steps), or for
    more targets than UAVs with one target per UAV."""
    o = pb.options
    if visit_ub.any(axis=(1, 2)).all() and (o.formulation != "improved" or o.visits == 1) \
            and not (o.formulation == "improved" and o.one_target_per_uav and pb.nw > pb.nv):
        return  # the common case, without building any message
    reach = reach_table(pb)
    for i, tid in enumerate(pb.target_ids):
        if not visit_ub[i].any():
            dist = np.hypot(*(pb.targets_m[i] - pb.p0_m).T)
            p = int(np.argmin(dist - reach[:, -1]))
            raise NoPlanError(
                f"{tid} cannot be reached in {_steps_text(pb)}; raise time_steps "
                f"(the best placed UAV, {pb.uav_ids[p]}, is {dist[p]:.1f} m away and can fly at most "
                f"{reach[p, -1]:.1f} m in {pb.steps * o.dt_s:g} s)")
        if o.formulation == "improved" and o.visits > 1:
            if int(visit_ub[i].any(axis=0).sum()) < o.visits:
                raise NoPlanError(f"{tid} needs {o.visits} visits at distinct steps but can be reached at "
                                  f"only {int(visit_ub[i].any(axis=0).sum())} of the {_steps_text(pb)}; "
                                  "raise time_steps")
    if o.formulation == "improved" and o.one_target_per_uav and pb.nw > pb.nv:
        raise NoPlanError(f"one_target_per_uav with {pb.nw} targets and only {pb.nv} UAVs; "
                          "add UAVs or allow several targets per UAV")


def explain_infeasible(pb: Problem, feasible: Callable[[Problem], bool | None],
                       deadline: float | None = None) -> str:
    """The reason the whole model is infeasible.

    Parameters
    ----------
    feasible : callable
        Builds and solves a reduced problem: True (feasible), False (proved infeasible) or
        None (undecided within its time limit).
    deadline : float, optional
        ``time.perf_counter()`` after which no more targets are tried (the plan's time
        limit covers the diagnosis: one re-solve per target adds up with many targets).
    """
    for i, tid in enumerate(pb.target_ids):
        if deadline is not None and time.perf_counter() > deadline:
            return (f"the targets cannot all be visited in {_steps_text(pb)} within the limits "
                    f"({pb.nw} targets, {pb.nv} UAVs); time_limit_s ran out before the target at fault "
                    f"was found ({i} of {pb.nw} tried)")
        sub = dataclasses.replace(pb, target_ids=(tid,), targets_m=pb.targets_m[i:i + 1],
                                  values=pb.values[i:i + 1])
        if feasible(sub) is False:
            return (f"{tid} cannot be reached in {_steps_text(pb)} within the speed, force and no-fly-zone "
                    f"limits; raise time_steps")
    return (f"the targets cannot all be visited in {_steps_text(pb)} within the limits "
            f"({pb.nw} targets, {pb.nv} UAVs); raise time_steps")
