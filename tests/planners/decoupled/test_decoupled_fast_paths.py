"""The numpy fast paths of the decoupled planner against the shapely and two-pass versions
they replace on small snapshots."""

from __future__ import annotations

import numpy as np
import pytest
import shapely

from cosim.planners.decoupled import fillets, roadmap, tighten
from cosim.planners.decoupled.obstacles import (
    build_obstacles,
    point_segment_distance,
    polylines_within,
    segments_within,
)
from cosim.planners.path import Arc
from cosim.scenario.model import CircleZone, PolygonZone, Threat


def _obstacles(with_polygon: bool):
    zones = (CircleZone("z1", (20.0, 20.0), 6.0), CircleZone("z2", (42.0, 30.0), 4.0))
    if with_polygon:
        zones = zones + (PolygonZone("p1", ((5.0, 35.0), (15.0, 35.0), (15.0, 45.0), (5.0, 45.0))),)
    threats = (Threat("t1", (30.0, 8.0), 5.0, 0.5),)
    return build_obstacles(zones, threats, 1.15, np.array([[0.0, 0.0], [50.0, 50.0]]), ["u", "t"])


def test_segments_within_is_shapely_dwithin():
    rng = np.random.default_rng(7)
    a = rng.uniform(-50, 50, (300, 2))
    b = rng.uniform(-50, 50, (300, 2))
    b[:20] = a[:20]  # zero-length segments are their point
    c = rng.uniform(-50, 50, (6, 2))
    r = rng.uniform(0, 40, (300, 6))
    ref = shapely.dwithin(shapely.linestrings(np.stack([a, b], axis=1))[:, None],
                          shapely.points(c)[None, :], r)
    assert np.array_equal(segments_within(a, b, c, r), ref)
    assert ref.any() and not ref.all()


def test_blocked_matches_the_shapely_test():
    rng = np.random.default_rng(3)
    for with_polygon in (False, True):
        obst = _obstacles(with_polygon)
        a = rng.uniform(0, 50, (200, 2))
        b = rng.uniform(0, 50, (200, 2))
        radii = rng.uniform(0.5, 1.5, (200, len(obst.los.radii_m))) * obst.los.radii_m
        ref = obst.los.touched(shapely.linestrings(np.stack([a, b], axis=1)), radii)
        got = obst.los.blocked(a, b, radii)
        assert np.array_equal(got, ref)
        assert ref.any() and not ref.all()


def test_fine_grid_is_linspace():
    lo = tighten.PULL[:-1]
    hi = tighten.PULL[1:]
    assert np.array_equal(tighten.fine_grid(lo, hi), np.linspace(lo, hi, tighten.FINE, axis=1))


def test_near_circles_keeps_every_blocking_circle():
    rng = np.random.default_rng(11)
    obst = _obstacles(False)
    a, v, b = (rng.uniform(0, 50, (400, 2)) for _ in range(3))
    radii = np.broadcast_to(obst.los.radii_m, (400, len(obst.los.radii_m)))
    near = tighten.near_circles(obst, radii, a, v, b)
    # Any leg inside the triangle: the three sides and legs to interior points.
    w = (a + v + b) / 3.0
    for p, q in ((a, v), (v, b), (a, b), (a, w), (w, b)):
        hit = segments_within(p, q, obst.los.centres_m, radii)
        assert not (hit & ~near).any()
    assert not near.all()


def test_filtered_grid_step_is_the_unfiltered_two_pass_search():
    rng = np.random.default_rng(5)
    obst = _obstacles(False)
    m = 60
    a, v, b = (rng.uniform(5, 45, (m, 2)) for _ in range(3))
    radii = np.broadcast_to(obst.los.radii_m, (m, len(obst.los.radii_m))).copy()
    near = tighten.near_circles(obst, radii, a, v, b)
    length, point = tighten._step(obst, radii, a, v, b, None, near)
    # The two-pass search through shapely (no circle filter).
    l1, _, k, p1 = tighten._best(obst, radii, a, v, b, np.broadcast_to(tighten.PULL, (m, tighten.FINE)))
    fine = np.flatnonzero((k > 0) & np.isfinite(l1))
    grid = np.linspace(tighten.PULL[k[fine] - 1], tighten.PULL[k[fine]], tighten.FINE, axis=1)
    l2, _, _, p2 = tighten._best(obst, radii[fine], a[fine], v[fine], b[fine], grid)
    better = l2 < l1[fine]
    l1[fine[better]] = l2[better]
    p1[fine[better]] = p2[better]
    assert length == l1.tolist()
    assert [list(q) for q in point] == p1.tolist()
    assert np.isinf(l1).any() and np.isfinite(l1).any() and len(fine) > 0


def test_arc_hits_match_the_shapely_test():
    obst = _obstacles(False)
    rng = np.random.default_rng(2)
    arcs = [Arc((float(x), float(y)), float(r), float(s), float(w))
            for x, y, r, s, w in zip(rng.uniform(5, 45, 80), rng.uniform(5, 45, 80), rng.uniform(1, 8, 80),
                                     rng.uniform(-3, 3, 80), rng.uniform(-2.5, 2.5, 80))]
    gi, zi = fillets._arc_hits(arcs, obst)
    rg, rz = obst.true.hits(np.array([fillets._arc_line(a) for a in arcs], dtype=object))
    assert np.array_equal(gi, rg) and np.array_equal(zi, rz)
    assert len(gi) > 0
    # The pre-filter never drops an arc that touches a zone.
    near = fillets._near_zone(arcs, obst)
    assert near[gi].all() and not near.all()


def test_unique_rows_is_numpy_unique():
    rng = np.random.default_rng(4)
    for x in (np.round(rng.uniform(-3, 3, (200, 2)), 0), rng.integers(0, 6, (150, 2)), np.zeros((0, 2))):
        u, inv = roadmap.unique_rows(x, return_inverse=True)
        ru, rinv = np.unique(x, axis=0, return_inverse=True)
        assert np.array_equal(u, ru) and np.array_equal(inv, rinv.reshape(-1))
        assert np.array_equal(roadmap.unique_rows(x), ru)


def test_point_segment_distance_is_shapely_distance():
    rng = np.random.default_rng(9)
    pts = rng.uniform(0, 100, (40, 2))
    pts[5] = pts[4]  # a repeated point: a zero-length segment
    c = rng.uniform(0, 100, (30, 2))
    d = point_segment_distance(pts[:-1, 0, None], pts[:-1, 1, None], pts[1:, 0, None], pts[1:, 1, None],
                               c[:, 0], c[:, 1]).min(axis=0)
    assert np.array_equal(d, shapely.distance(shapely.linestrings(pts), shapely.points(c)))


def test_polylines_within_is_shapely_dwithin():
    rng = np.random.default_rng(12)
    lines = [rng.uniform(0, 100, (int(k), 2)) for k in rng.integers(2, 9, 50)]
    c = rng.uniform(0, 100, (8, 2))
    r = rng.uniform(2, 25, 8)
    ref = shapely.dwithin(np.array([shapely.LineString(q) for q in lines])[:, None],
                          shapely.points(c)[None, :], r)
    got = polylines_within(lines, c, r)
    assert np.array_equal(got, ref)
    assert ref.any() and not ref.all()


def test_path_check_and_cost_match_the_shapely_ones():
    from cosim.planners.decoupled.context import _check_and_cost
    from cosim.planners.decoupled.costs import path_costs
    obst = _obstacles(False)
    rng = np.random.default_rng(6)
    paths = [fillets.fillet(rng.uniform(0, 50, (4, 2)), 2.0, obst)[0] for _ in range(40)]
    bad, costs = _check_and_cost(paths, obst, 100.0)
    lines = [p.linestring(arc_step_m=0.25) for p in paths]
    assert np.array_equal(bad, obst.true.touched(np.array(lines, dtype=object)))
    assert np.array_equal(costs, path_costs(paths, obst, 100.0, lines))
    assert bad.any() and not bad.all()
    assert (costs > np.array([p.length_m for p in paths])).any()



def _same_fillet(a, b) -> bool:
    (pa, na, qa), (pb, nb, qb) = a, b
    return pa == pb and na == nb and qa.shape == qb.shape and qa.tobytes() == qb.tobytes()


@pytest.mark.parametrize("direct_pairs", [4096, 8])
def test_fillet_many_is_fillet_of_each(direct_pairs, monkeypatch):
    # The batched first arc test against the per-path fillet: circles only (the batch), with
    # a polygon, and with too many pairs (both per-path fallbacks); random corners often
    # enter a zone, which sends that path through fillet itself.
    monkeypatch.setattr(fillets, "DIRECT_PAIRS", direct_pairs)
    rng = np.random.default_rng(5)
    seen_hit = False
    for with_polygon in (False, True):
        obst = _obstacles(with_polygon)
        for n_paths in (1, 6, 60):
            polys = [rng.uniform(0, 50, (int(rng.integers(1, 6)), 2)) for _ in range(n_paths)]
            polys.append(np.array([[0.0, 0.0], [0.0, 0.0], [1.0, 1.0]]))  # repeated point
            many = fillets.fillet_many(polys, 3.0, obst)
            each = [fillets.fillet(p, 3.0, obst) for p in polys]
            assert len(many) == len(each)
            assert all(_same_fillet(a, b) for a, b in zip(many, each))
            seen_hit |= any("would enter" in n for _, ns, _ in each for n in ns)
    assert seen_hit
    empty = build_obstacles((), (), 1.15, np.array([[0.0, 0.0], [50.0, 50.0]]), ["u", "t"])
    polys = [rng.uniform(0, 50, (4, 2)) for _ in range(5)]
    assert all(_same_fillet(a, b) for a, b in zip(fillets.fillet_many(polys, 3.0, empty),
                                                   [fillets.fillet(p, 3.0, empty) for p in polys]))


def test_clean_polyline_is_the_point_by_point_loop():
    # Random corners with repeated points, collinear and reversing vertices mixed in.
    rng = np.random.default_rng(9)
    seen = {"fast": 0, "loop": 0}
    for _ in range(3000):
        n = int(rng.integers(0, 7))
        p = rng.uniform(-50, 50, (n, 2))
        for i in range(1, n):
            kind = rng.random()
            if kind < 0.1:
                p[i] = p[i - 1]                                   # repeated point
            elif kind < 0.2 and i >= 2:
                p[i] = p[i - 1] + rng.uniform(-2, 2) * (p[i - 1] - p[i - 2])  # straight or back
            elif kind < 0.23:
                p[i] = p[i - 1] + rng.uniform(-1e-10, 1e-10, 2)   # within the tolerance
        fast, ref = fillets.clean_polyline(p), fillets._clean_polyline_loop(p)
        assert fast.shape == ref.shape and fast.tobytes() == ref.tobytes()
        seen["fast" if len(ref) == n else "loop"] += 1
    assert seen["fast"] and seen["loop"]
    q = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 1.0]])
    out = fillets.clean_polyline(q)
    out[0, 0] = 5.0
    assert q[0, 0] == 0.0  # a copy, as the loop returns


@pytest.mark.parametrize("direct_pairs", [4096, 1])
def test_all_clear_is_every_arc_zone_none(direct_pairs, monkeypatch):
    # One call for a window of arcs against the arc-by-arc test it replaces in the detour.
    monkeypatch.setattr(fillets, "DIRECT_PAIRS", direct_pairs)
    rng = np.random.default_rng(13)
    seen = set()
    empty = build_obstacles((), (), 1.15, np.array([[0.0, 0.0], [50.0, 50.0]]), ["u", "t"])
    for obst in (_obstacles(False), _obstacles(True), empty):
        for _ in range(300):
            window = [None if rng.random() < 0.2 else
                      Arc((float(rng.uniform(0, 50)), float(rng.uniform(0, 50))), float(rng.uniform(0.5, 8)),
                          float(rng.uniform(-3, 3)), float(rng.uniform(-3, 3)))
                      for _ in range(int(rng.integers(0, 4)))]
            ref = all(fillets._arc_zone(a, obst) is None for a in window)
            assert fillets._all_clear(window, obst) == ref
            seen.add(ref)
    assert seen == {True, False}


def _detour_step_by_step(p, radii, j, obst):
    """The detour as it was: each step's legs tested in their own call, arc by arc."""
    a, v, c = p[j], p[j + 1], p[j + 2]
    u1 = (v - a) / np.linalg.norm(v - a)
    u2 = (c - v) / np.linalg.norm(c - v)
    out = u1 - u2
    n = np.linalg.norm(out)
    if n < 1e-12:
        return None
    out /= n
    for k in fillets.DETOUR_STEPS:
        delta = k * radii[j]
        q = p.copy()
        q[j + 1] = v + delta * out
        if obst.inflated.blocked(np.array([a, q[j + 1]]), np.array([q[j + 1], c])).any():
            continue
        _, arcs, _ = fillets.build_path(q, radii)
        if all(fillets._arc_zone(arcs[i], obst) is None for i in range(max(0, j - 1), min(len(arcs), j + 2))):
            return delta, q
    return None


@pytest.mark.parametrize("direct_pairs", [4096, 1])
def test_detour_is_the_step_by_step_detour(direct_pairs, monkeypatch):
    # All steps' legs in one blocked call (and the per-step fallback) against the old loop.
    monkeypatch.setattr(fillets, "DIRECT_PAIRS", direct_pairs)
    rng = np.random.default_rng(17)
    found = {True: 0, False: 0}
    for with_polygon in (False, True):
        obst = _obstacles(with_polygon)
        for _ in range(150):
            p = rng.uniform(0, 50, (int(rng.integers(3, 6)), 2))
            radii = rng.uniform(1.0, 8.0, len(p) - 2)
            j = int(rng.integers(0, len(p) - 2))
            got, ref = fillets._detour(p, radii, j, obst), _detour_step_by_step(p, radii, j, obst)
            assert (got is None) == (ref is None)
            if ref is not None:
                assert got[0] == ref[0] and got[1].tobytes() == ref[1].tobytes()
            found[ref is not None] += 1
    assert found[True] and found[False]
