"""The final check of filleted paths (no true zone entered, legs clear of the inflated
zones) and their updated cost, batched with the first fillets' arc test.

:func:`.fillets.fillet_many` tests the first fillets' arcs of all paths in one call, and
:func:`check_and_cost` then tests the finished paths in another. On a small snapshot both are
the same elementwise numpy test, so :func:`fillet_and_check` makes them one: the finished
paths are taken to be the first fillets (as they are unless an arc enters a zone) and
checked along with the arcs; only the paths whose fillets had to be resolved are checked
again.
"""

from __future__ import annotations

import numpy as np
from shapely.geometry import LineString

from cosim.planners.decoupled.costs import path_costs
from cosim.planners.decoupled.distances import points_within
from cosim.planners.decoupled.fillets import fillets_from, first_arc_steps, first_arcs, first_fillets
from cosim.planners.decoupled.obstacles import DIRECT_PAIRS, Obstacles
from cosim.planners.decoupled.path_samples import Samples, sample_paths
from cosim.planners.path import Arc, Path


def fillet_and_check(polylines_m: list[np.ndarray], leads: list[Arc | None], radius_m: float,
                     obst: Obstacles, penalty: float
                     ) -> list[tuple[Path, list[str], np.ndarray, bool, float]]:
    """:func:`.fillets.fillet_many` of the polylines, each path after its lead arc (a turn-in,
    or ``None``), then :func:`check_and_cost` of those paths with their filleted polylines.

    Returns
    -------
    list of (path, notes, polyline, bad, cost)
        Per polyline: the path (lead arc included), the fillet notes, the polyline filleted,
        whether the check failed and the updated cost.
    """
    if not polylines_m:
        return []
    done, built = first_fillets(polylines_m, radius_m)
    found = first_arcs(built, obst)
    t, th = obst.true, obst.threats
    together = (found is not None and not len(th.polygons)
                and len(polylines_m) * max(len(t.radii_m), len(th.radii_m)) <= DIRECT_PAIRS)
    hit = None
    if together:
        first = list(done)
        for k, p, _, path, _, _ in built:
            first[k] = (path, [], p)
        bad, costs, arc_zone = _checked([_after(lead, f[0]) for lead, f in zip(leads, first)], obst, penalty,
                                        [f[2] for f in first], found[0])  # type: ignore[index]
        hit = [False] * len(built)
        for r, z in zip(found[1], arc_zone):  # type: ignore[index]
            if z >= 0:
                hit[r] = True
        known = {a: (z if z >= 0 else None) for a, z in zip(found[0], arc_zone)}  # type: ignore[index]
    results = fillets_from(done, built, polylines_m, radius_m, obst, hit, known if together else None)
    paths = [_after(lead, r[0]) for lead, r in zip(leads, results)]
    polys = [r[2] for r in results]
    legs = sum(max(len(q) - 1, 0) for q in polys)
    if together and legs * len(obst.inflated.radii_m) <= DIRECT_PAIRS:
        # The paths resolved after the batch are checked again, on their own (the check is
        # elementwise and every call of it stays direct).
        redo = [b[0] for b, h in zip(built, hit) if h]  # type: ignore[arg-type]
        if redo:
            b2, c2, _ = _checked([paths[k] for k in redo], obst, penalty, [polys[k] for k in redo], [])
            for k, b, c in zip(redo, b2, c2):
                bad[k], costs[k] = b, c
    else:
        bad, costs, _ = _checked(paths, obst, penalty, polys, [])
    return [(p, r[1], q, bool(b), float(c)) for p, r, q, b, c in zip(paths, results, polys, bad, costs)]


def _after(lead: Arc | None, path: Path) -> Path:
    """``path`` preceded by the arc ``lead``, if any."""
    return path if lead is None else Path((lead,) + path.segments)


def check_and_cost(paths: list[Path], obst: Obstacles, penalty: float,
                   polylines: list[np.ndarray] | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Whether each path (arcs sampled every 0.25 m) touches a true zone, and its cost.

    As ``obst.true.touched`` and :func:`path_costs` of the paths' lines. When every zone is a
    circle and the problem is small (where shapely would test every pair directly), the
    sampled polylines are tested against the circles in one ``shapely.dwithin`` call
    (:func:`.distances.points_within`), and the threat penalties are added threat by threat,
    in the order ``threat_penalty`` adds them.

    ``polylines`` (each path's filleted polyline) adds ``obst.inflated.blocked`` of their
    legs: a path with a leg through an inflated zone counts as touching. On the numpy path
    the zones, the threats and these legs are one elementwise test.
    """
    bad, costs, _ = _checked(paths, obst, penalty, polylines, [])
    return np.array(bad, dtype=bool).reshape(-1), np.array(costs, dtype=float).reshape(-1)


def _checked(paths: list[Path], obst: Obstacles, penalty: float, polylines: list[np.ndarray] | None,
             arcs: list[Arc]) -> tuple[list[bool], list[float], list[int]]:
    """:func:`check_and_cost` (as lists), with ``arcs`` (first fillets' arcs,
    :func:`.fillets.first_arcs`) tested against the true zones in the same call: the first
    zone each one enters, -1 for none (as :func:`.fillets._arc_hits`). Arcs only on the
    numpy path, where both tests are direct.

    On the numpy path the arcs, the paths and the legs are sampled in one batch
    (:class:`.path_samples.Samples`), and the answers are read from the one ``dwithin``
    table in Python: the sums are the same float additions, in the same order, as the
    elementwise numpy ones.
    """
    t, th, inf = obst.true, obst.threats, obst.inflated
    if len(t.polygons) or len(th.polygons) or len(paths) * max(len(t.radii_m), len(th.radii_m)) > DIRECT_PAIRS:
        assert not arcs, "arcs are only tested on the numpy path"
        flat, counts = sample_paths(paths, 0.25)
        lines = [LineString(q) for q in _split(flat, counts)]
        bad = t.touched(np.array(lines, dtype=object))
        if polylines is not None:
            a, b, owner = _legs(polylines)
            bad[owner[inf.blocked(a, b)]] = True
        return bad.tolist(), path_costs(paths, obst, penalty, lines).tolist(), []
    n = len(paths)
    bad = [False] * n
    costs = [p.length_m for p in paths]
    zones_on = bool(len(t.radii_m) and t.radii_m.max() > 0)
    threats_on = bool(len(th.radii_m) and th.radii_m.max() > 0)
    n_legs = 0 if polylines is None else sum(max(len(q) - 1, 0) for q in polylines)
    # The legs join the call where blocked would test them directly, circle by circle.
    legs_on = (polylines is not None and 0 < n_legs * len(inf.radii_m) <= DIRECT_PAIRS
               and inf.radii_m.max() > 0)
    if polylines is not None and not legs_on:
        a, b, owner = _legs(polylines)
        for k in owner[inf.blocked(a, b)].tolist():
            bad[k] = True
    # The arcs' zone test takes every true circle (no radius test), the paths' only
    # positive ones: the true circles come first when either needs them.
    true_on = zones_on or bool(arcs)
    sets = [z for z, on in ((t, true_on), (th, threats_on), (inf, legs_on)) if on]
    if not sets:
        return bad, costs, []
    s = Samples()
    if arcs:
        s.add_arcs(arcs, first_arc_steps(arcs))
    s.add_paths(paths, 0.25)
    if legs_on:
        s.add_legs(polylines)  # type: ignore[arg-type]
    if len(sets) == 1:
        centres, radii = sets[0].centres_m, sets[0].radii_m
    else:
        centres, radii = np.concatenate([z.centres_m for z in sets]), np.concatenate([z.radii_m for z in sets])
    hit = points_within(s.points(), s.counts, centres, radii).tolist()
    n_arc, nt = len(arcs), len(t.radii_m)
    # The first circle each arc touches, as np.nonzero lists the pairs (-1: none).
    owner_of = t.circle_owner.tolist()
    arc_zone = [next((owner_of[c] for c in range(nt) if row[c]), -1) for row in hit[:n_arc]]
    rows = hit[n_arc:n_arc + n]
    nz = nt if true_on else 0
    if zones_on:
        bad = [b or any(row[:nz]) for b, row in zip(bad, rows)]
    if threats_on:
        pens = [penalty * p for p in obst.threat_pok[:len(th.radii_m)].tolist()]
        for k, row in enumerate(rows):
            pen = 0.0
            for j, p in enumerate(pens):
                pen = pen + (p if row[nz + j] else 0.0)
            costs[k] = costs[k] + pen
    if legs_on:
        ni = len(inf.radii_m)
        leg_owner = [r for r, q in enumerate(polylines) for _ in range(len(q) - 1)]  # type: ignore[arg-type]
        for r, row in zip(leg_owner, hit[n_arc + n:]):
            if any(row[-ni:]):
                bad[r] = True
    return bad, costs, arc_zone


def _legs(polylines: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Starts, ends and owner (polyline index) of every leg of the polylines."""
    a = np.concatenate([q[:-1] for q in polylines] + [np.zeros((0, 2))])
    b = np.concatenate([q[1:] for q in polylines] + [np.zeros((0, 2))])
    owner = np.arange(len(polylines)).repeat([max(len(q) - 1, 0) for q in polylines])
    return a, b, owner


def _split(points_m: np.ndarray, counts: list[int]) -> list[np.ndarray]:
    """Consecutive blocks of ``counts`` rows."""
    ends = np.cumsum(counts).tolist()
    return [points_m[e - c:e] for e, c in zip(ends, counts)]
