"""Seeded random scenarios and geometry checks for the combined planner's tests."""

from __future__ import annotations

import math

import numpy as np
from shapely.geometry import LineString, Point

from cosim.scenario.model import (
    Battlefield,
    CircleZone,
    CombinedOptions,
    PlannerOptions,
    PolygonZone,
    Scenario,
    Target,
    Threat,
    Uav,
)

#: A non-convex (L-shaped) zone: the improved formulation must split it into convex pieces.
L_ZONE = ((24.0, 8.0), (34.0, 8.0), (34.0, 12.0), (28.0, 12.0), (28.0, 20.0), (24.0, 20.0))


def random_scenario(seed: int, *, n_uavs: int | None = None, n_zones: int | None = None,
                    threats: tuple[Threat, ...] = (), **options) -> Scenario:
    """2-4 UAVs in the south-west, 2-3 targets in the north-east, 1-3 zones incl. a polygon.

    The field is 40 m square so that the targets are a few steps away at 13.41 m/s.
    """
    rng = np.random.default_rng(seed)
    nv = n_uavs if n_uavs is not None else int(rng.integers(2, 5))
    nz = n_zones if n_zones is not None else int(rng.integers(1, 4))
    zones = [PolygonZone("ridge", L_ZONE)]
    if nz >= 2:
        zones.append(CircleZone("hill", (20.0 + rng.uniform(-2, 2), 24.0 + rng.uniform(-2, 2)), rng.uniform(2.5, 4.0)))
    if nz >= 3:
        zones.append(PolygonZone("box", ((10.0, 28.0), (15.0, 28.0), (15.0, 33.0), (10.0, 33.0))))

    def clear(p: tuple[float, float], margin: float) -> bool:
        return all(z.signed_distance_m(p) > margin for z in zones)

    uavs: list[Uav] = []
    while len(uavs) < nv:
        p = (float(rng.uniform(2, 14)), float(rng.uniform(2, 14)))
        if clear(p, 3.0):
            ang = rng.uniform(0, math.pi / 2)
            speed = rng.uniform(8.0, 13.0)
            uavs.append(Uav(f"uav{len(uavs) + 1}", p, (speed * math.cos(ang), speed * math.sin(ang))))
    targets: list[Target] = []
    while len(targets) < int(rng.integers(2, 4)):
        p = (float(rng.uniform(22, 36)), float(rng.uniform(22, 36)))
        if clear(p, 2.0) and all(math.dist(p, t.position_m) > 4 for t in targets):
            targets.append(Target(f"targ{len(targets) + 1}", p))
    opts = dict(formulation="improved", time_steps=4, dt_s=1.0, time_limit_s=30.0, warm_start=False)
    opts.update(options)
    return Scenario(name=f"random{seed}", battlefield=Battlefield(0.0, 0.0, 40.0, 40.0), altitude_m=50.0,
                    aircraft="mav85", uavs=tuple(uavs), targets=tuple(targets), nfz=tuple(zones),
                    threats=threats, planner=PlannerOptions(combined=CombinedOptions(**opts)))


def segment_incursion_m(a, b, zone) -> float:
    """How deep the straight segment a-b gets into the *true* zone (0 when it stays out)."""
    seg = LineString([a, b]) if tuple(a) != tuple(b) else Point(a)
    if isinstance(zone, CircleZone):
        return max(0.0, zone.radius_m - seg.distance(Point(zone.center_m)))
    inter = seg.intersection(zone.polygon)
    if inter.is_empty:
        return 0.0
    return max(float(inter.length), 1e-12)
