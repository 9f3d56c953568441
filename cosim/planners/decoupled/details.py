"""Everything the decoupled planner computed, as plain lists for ``Plan.details`` (the MCAP
log and :func:`cosim.viz.plan_plot.plot_plan` read these keys).

Keys
----
roadmap : dict
    ``sites``, ``vertices``, ``edges``, ``edge_cost``, ``edge_blocked`` (the Voronoi roadmap),
    ``nodes``, ``graph_edges``, ``graph_cost`` (with UAVs and targets joined),
    ``inflated_zones`` (each inflated zone: ``id`` with ``center`` and ``radius_m``, or ``polygon``).
candidates : list of dict
    Per UAV-target pair (and target-target for ``multi``): ``from``, ``to``, ``raw``
    (Dijkstra's path), ``roadmap_cost``, ``line_of_sight`` (the thesis's greedy shortening),
    ``shortened`` (tightened, with any fillet detour: the polyline that was filleted),
    ``filleted`` (waypoints), ``length_m``, ``cost`` (``None``: infeasible), ``notes``. Every
    pair up to :data:`.planner.RECORDED_CANDIDATES` pairs, else the chosen legs only.
candidate_pairs : int
    How many pairs were refined (all of them, recorded or not).
cost_matrix : dict
    ``uavs``, ``targets``, ``cost`` (rows UAVs, ``None`` = no path).
assignment : dict
    UAV id -> list of target ids.
hidden_targets, duplicates : list
    The thesis's unequal-count handling (``duplicates``: target ids added as extra slots).
return_paths : dict
    UAV id -> waypoints home, for the UAVs with no target.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from cosim.planners.decoupled.allocation import Slots
from cosim.planners.decoupled.context import Candidate, Context, roadmap_details
from cosim.planners.decoupled.paths import Graph
from cosim.scenario.model import Target, Uav


def _f(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def candidate_details(c: Candidate, src: str, dst: str) -> dict[str, Any]:
    """One candidate as plain lists."""
    return {
        "from": src, "to": dst,
        "raw": np.asarray(c.raw_m).tolist(),
        "roadmap_cost": _f(c.roadmap_cost),
        "line_of_sight": np.asarray(c.los_m).tolist() if c.los_m is not None else None,
        "shortened": np.asarray(c.shortened_m).tolist(),
        "filleted": c.path.waypoints().tolist() if c.path is not None else None,
        "length_m": _f(c.length_m),
        "cost": _f(c.cost),
        "notes": list(c.notes),
    }


def build_details(ctx: Context, graph: Graph, uavs: tuple[Uav, ...], ptargets: list[Target],
                  cands: dict[tuple[int, int], Candidate], cost: np.ndarray,
                  sequences: list[tuple[int, ...]], slots: Slots | None,
                  targets: tuple[Target, ...], home: list[Candidate | None], n_pairs: int) -> dict[str, Any]:
    """The plan's ``details`` mapping (see the module docstring for the keys)."""
    names = [u.id for u in uavs] + [t.id for t in ptargets]
    return {
        "roadmap": roadmap_details(ctx, graph),
        "candidates": [candidate_details(c, names[i], ptargets[j].id) for (i, j), c in cands.items()],
        "candidate_pairs": n_pairs,
        "cost_matrix": {
            "uavs": [u.id for u in uavs],
            "targets": [t.id for t in ptargets],
            "cost": [[_f(x) for x in row] for row in np.asarray(cost)],
        },
        "assignment": {u.id: [ptargets[k].id for k in sequences[i]] for i, u in enumerate(uavs)},
        "hidden_targets": [targets[k].id for k in slots.hidden] if slots else [],
        "duplicates": [targets[k].id for k in slots.slots[len(targets):]] if slots else [],
        "return_paths": {u.id: c.path.waypoints().tolist()
                         for u, c in zip(uavs, home, strict=True) if c is not None and c.path is not None},
    }
