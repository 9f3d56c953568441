"""Independent references for the decoupled planner's tests: seeded random scenarios and
exact optima (shortest paths on a visibility graph of polygonised zones, then the optimal
assignment). Nothing here uses the planner's code."""

from __future__ import annotations

import math

import numpy as np
import shapely
from scipy.optimize import linear_sum_assignment
from scipy.sparse import csgraph, csr_matrix
from shapely.geometry import Point

from cosim.scenario.model import Battlefield, CircleZone, DecoupledOptions, PlannerOptions, Scenario, Target, Uav


def random_scenario(seed: int, n_uav: int | None = None, n_zone: int | None = None) -> Scenario:
    """2-6 UAVs, as many targets, 1-4 circular zones placed on direct UAV-target routes, on a
    square field of 50-150 m. UAVs and targets keep clear of every zone's 1.15 margin."""
    rng = np.random.default_rng(seed)
    size = float(rng.uniform(50, 150))
    nu = int(n_uav if n_uav is not None else rng.integers(2, 7))
    nz = int(n_zone if n_zone is not None else rng.integers(1, 5))
    for _ in range(1000):
        starts = rng.uniform(0.05 * size, 0.45 * size, (nu, 2))
        goals = rng.uniform(0.55 * size, 0.95 * size, (nu, 2))
        pts = np.vstack([starts, goals])
        d = np.linalg.norm(pts[:, None] - pts[None], axis=2) + np.eye(len(pts)) * 1e9
        if d.min() > 0.04 * size:
            break
    zones: list[CircleZone] = []
    tries = 0
    while len(zones) < nz and tries < 2000:
        tries += 1
        i, j = rng.integers(nu), rng.integers(nu)
        c = starts[i] + rng.uniform(0.3, 0.7) * (goals[j] - starts[i])
        r = float(rng.uniform(0.03, 0.08) * size)
        if np.min(np.linalg.norm(pts - c, axis=1)) < 1.5 * r + 0.5:
            continue
        if any(math.dist(c, z.center_m) < r + z.radius_m + 2.0 for z in zones):
            continue
        zones.append(CircleZone(f"nfz{len(zones) + 1}", (float(c[0]), float(c[1])), r))
    uavs = tuple(Uav(f"uav{k + 1}", (float(p[0]), float(p[1])), (13.41, 0.0)) for k, p in enumerate(starts))
    targets = tuple(Target(f"targ{k + 1}", (float(p[0]), float(p[1]))) for k, p in enumerate(goals))
    # The thesis's start (along the first leg): the references are shortest paths from the start.
    return Scenario(name=f"random-{seed}", battlefield=Battlefield(0, 0, size, size), altitude_m=50.0,
                    aircraft="mav85", uavs=uavs, targets=targets, nfz=tuple(zones),
                    planner=PlannerOptions(decoupled=DecoupledOptions(turn_in=False)))


def zone_polygons(scenario: Scenario, inflate: float, quad_segs: int = 8) -> list:
    """Zones as polygons whose vertices lie on the (inflated) circle: inscribed, so a path that
    avoids the circle avoids the polygon."""
    return [Point(z.center_m).buffer(z.radius_m * inflate, quad_segs=quad_segs) for z in scenario.nfz]


def visibility_lengths(starts: np.ndarray, goals: np.ndarray, polygons: list) -> np.ndarray:
    """Shortest obstacle-avoiding path lengths between every start and goal (exact for
    polygons): Dijkstra on the visibility graph of the polygon vertices."""
    verts = [np.asarray(p.exterior.coords)[:-1] for p in polygons]
    nodes = np.vstack([starts, goals] + verts)
    n = len(nodes)
    i, j = np.triu_indices(n, 1)
    lines = shapely.linestrings(np.stack([nodes[i], nodes[j]], axis=1))
    free = np.ones(len(i), dtype=bool)
    for poly in polygons:
        shapely.prepare(poly)
        # Blocked where the segment's interior meets the polygon's interior (grazing a vertex
        # or running along an edge is allowed).
        free &= ~shapely.relate_pattern(lines, poly, "T********")
    w = np.linalg.norm(nodes[i] - nodes[j], axis=1)
    g = csr_matrix((w[free] + 1e-12, (i[free], j[free])), shape=(n, n))
    dist = csgraph.dijkstra(g, directed=False, indices=np.arange(len(starts)))
    return dist[:, len(starts):len(starts) + len(goals)]


def optimal_cost(scenario: Scenario, inflate: float, quad_segs: int = 8) -> float:
    """Least total length of a one-to-one assignment around the zones grown by ``inflate``
    (as inscribed polygons of ``4 * quad_segs`` sides: a lower bound, exact as they grow)."""
    starts = np.array([u.position_m for u in scenario.uavs])
    goals = np.array([t.position_m for t in scenario.targets])
    lengths = visibility_lengths(starts, goals, zone_polygons(scenario, inflate, quad_segs))
    r, c = linear_sum_assignment(lengths)
    return float(lengths[r, c].sum())


def min_zone_clearance(scenario: Scenario, points: np.ndarray) -> float:
    """Smallest signed distance (metres, negative inside) of any point to any true zone."""
    out = math.inf
    for z in scenario.nfz:
        d = np.linalg.norm(points - np.asarray(z.center_m), axis=1) - z.radius_m
        out = min(out, float(d.min()))
    return out
