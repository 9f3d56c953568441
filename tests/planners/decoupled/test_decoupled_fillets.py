"""Fillets that would enter a true zone are resolved (detour, else a tighter turn) and noted."""

from __future__ import annotations

import math

import numpy as np

from cosim.planners.decoupled import plan_decoupled
from cosim.planners.decoupled.fillets import build_path, fillet
from cosim.planners.decoupled.obstacles import build_obstacles
from cosim.scenario.model import CircleZone

ZONE = CircleZone("nfz1", (19.0, 19.0), 3.0)
#: Start, corner and goal around ZONE: the legs touch the inflated circle (3.45 m).
CORNER = np.array([[19.0, 13.0], [19.0 + 6.0 * math.tan(math.asin(3.45 / 6.0)) + 0.05, 19.0], [19.0, 25.0]])


def _depth(path, zone):
    pts = path.sample(0.02, 0.02)
    return float((np.linalg.norm(pts - np.asarray(zone.center_m), axis=1) - zone.radius_m).min())


def test_naive_fillet_would_enter_the_zone():
    path, _, _ = build_path(CORNER, np.array([6.5]))
    assert _depth(path, ZONE) < -0.1


def test_detour_keeps_the_full_radius():
    obst = build_obstacles((ZONE,), (), 1.15, CORNER[[0, 2]], ["start", "goal"])
    path, notes, poly = fillet(CORNER, 6.5, obst)
    assert _depth(path, ZONE) >= 0.0
    assert any("would enter nfz1" in n and "detour" in n for n in notes)
    arcs = [s for s in path.segments if type(s).__name__ == "Arc"]
    assert arcs and all(a.radius_m == 6.5 for a in arcs)
    assert poly[1][0] > CORNER[1][0]  # the corner moved outward


def test_blocked_detour_tightens_the_turn():
    wall = CircleZone("nfz2", (CORNER[1][0] + 0.15 + 3.6 * 1.15, 19.0), 3.6)
    obst = build_obstacles((ZONE, wall), (), 1.15, CORNER[[0, 2]], ["start", "goal"])
    path, notes, _ = fillet(CORNER, 6.5, obst)
    assert _depth(path, ZONE) >= 0.0 and _depth(path, wall) >= 0.0
    assert any("would enter nfz1" in n and "reduced to" in n for n in notes)
    arcs = [s for s in path.segments if type(s).__name__ == "Arc"]
    assert arcs and max(a.radius_m for a in arcs) < 6.5


def test_planner_reports_the_resolution(parse):
    sc = parse("""
battlefield: [0, 0, 50, 50]
altitude_m: 50
aircraft: mav85
uavs:
  - {id: uav1, position: [19, 13], velocity: [0, 13.41]}
targets:
  - {id: targ1, position: [19, 25]}
nfz:
  - {id: nfz1, center: [19, 19], radius_m: 3}
""")
    up = plan_decoupled(sc).uavs["uav1"]
    assert any("would enter nfz1" in n for n in up.notes)
    assert _depth(up.path, sc.nfz[0]) >= -1e-6


def test_fillets_of_many_paths_are_each_paths_alone():
    """The batched first zone test changes nothing: paths with and without arcs in a zone,
    short ones, filleted together and one by one."""
    from cosim.planners.decoupled.fillets import fillet_many

    wall = CircleZone("nfz2", (CORNER[1][0] + 0.15 + 3.6 * 1.15, 19.0), 3.6)
    obst = build_obstacles((ZONE, wall), (), 1.15, CORNER[[0, 2]], ["start", "goal"])
    clear = np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 12.0]])
    polys = [CORNER, clear, CORNER[:2], CORNER + [0.0, 0.5], clear[::-1]]
    together = fillet_many(polys, 6.5, obst)
    assert any(f.notes for f in together) and any(not f.notes for f in together)
    for q, f in zip(polys, together, strict=True):
        p1, n1, q1 = fillet(q, 6.5, obst)
        assert f.path() == p1 and list(f.notes) == n1 and np.array_equal(f.points_m, q1)
