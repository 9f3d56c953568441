"""The final check of filleted paths (no true zone entered, legs clear of the inflated
zones) and their updated cost (length plus Eq. 3's threat penalty)."""

from __future__ import annotations

import numpy as np

from cosim.planners.decoupled.costs import path_costs
from cosim.planners.decoupled.fillets import fillet_many
from cosim.planners.decoupled.obstacles import Obstacles
from cosim.planners.decoupled.pieces import pieces_of, touched
from cosim.planners.path import Path, Segment

#: Largest step between the points of a sampled arc in the final check, metres.
CHECK_ARC_STEP_M = 0.25


def fillet_and_check(polylines_m: list[np.ndarray], leads: list[tuple[Segment, ...]], radius_m: float,
                     obst: Obstacles, penalty: float
                     ) -> list[tuple[Path, list[str], np.ndarray, bool, float]]:
    """:func:`.fillets.fillet_many` of the polylines, each path after its lead segments (the
    roll-in and turn of :mod:`.start`, or none), then :func:`check_and_cost` of those paths
    with their filleted polylines.

    Returns
    -------
    list of (path, notes, polyline, bad, cost)
        Per polyline: the path (lead arc included), the fillet notes, the polyline filleted,
        whether the check failed and the updated cost.
    """
    if not polylines_m:
        return []
    results = fillet_many(polylines_m, radius_m, obst)
    paths = [Path(lead + r[0].segments) if lead else r[0]
             for lead, r in zip(leads, results, strict=True)]
    polys = [r[2] for r in results]
    bad, costs = check_and_cost(paths, obst, penalty, polys)
    return [(p, r[1], q, bool(b), float(c))
            for p, r, q, b, c in zip(paths, results, polys, bad, costs, strict=True)]


def check_and_cost(paths: list[Path], obst: Obstacles, penalty: float,
                   polylines: list[np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Whether each path touches a true zone (circles exactly, :mod:`.pieces`; polygons
    against the path with its arcs sampled every :data:`CHECK_ARC_STEP_M`), and its cost
    (:func:`.costs.path_costs`).

    ``polylines`` (each path's filleted polyline) adds the test of their legs against the
    inflated zones: a path with a leg through an inflated zone counts as touching.
    """
    pc = pieces_of([p.segments for p in paths])
    bad = touched(obst.true, pc,
                  lambda: np.array([p.linestring(arc_step_m=CHECK_ARC_STEP_M) for p in paths], dtype=object))
    if polylines is not None:
        a = np.concatenate([q[:-1] for q in polylines] + [np.zeros((0, 2))])
        b = np.concatenate([q[1:] for q in polylines] + [np.zeros((0, 2))])
        owner = np.arange(len(polylines)).repeat([max(len(q) - 1, 0) for q in polylines])
        bad[owner[obst.inflated.blocked(a, b)]] = True
    return bad, path_costs(paths, obst, penalty, pc)
