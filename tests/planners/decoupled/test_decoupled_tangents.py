"""The tangent construction of the tightening step against brute-force searches and shapely."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from cosim.planners.decoupled import tangent_step as ts
from cosim.planners.decoupled import tighten
from cosim.planners.decoupled.obstacles import build_obstacles
from cosim.scenario.model import CircleZone, PolygonZone, Threat


def _step(centres, radii, a, v, b):
    """tangent_step of one corner around circular zones (no margin: the line-of-sight
    circles are the zones)."""
    zones = tuple(CircleZone(f"z{k}", tuple(map(float, c)), float(r))
                  for k, (c, r) in enumerate(zip(centres, radii, strict=True)))
    obst = build_obstacles(zones, (), 1.0, np.zeros((0, 2)), [])
    length, point, placed = ts.tangent_step(obst, obst.los.radii_m[None, :], [a], [v], [b])
    return float(length[0]), point[0].tolist(), bool(placed[0])


def _clear(p, q, centres, radii):
    """Whether segment p-q stays out of every circle (shapely)."""
    line = shapely.LineString([p, q])
    return all(not shapely.dwithin(line, shapely.Point(c), r) for c, r in zip(centres, radii, strict=True))


def _brute(centres, radii, a, v, b, n=400):
    """Shortest |ap| + |pb| over a fine grid of points p of the triangle a-v-b whose legs clear
    every circle (shapely): an upper bound of the true optimum, off by the grid's spacing."""
    a, v, b = (np.asarray(x, dtype=float) for x in (a, v, b))
    s, t = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    keep = s + t <= 1
    p = a + s[keep, None] * (v - a) + t[keep, None] * (b - a)
    length = np.linalg.norm(p - a, axis=1) + np.linalg.norm(b - p, axis=1)
    ok = np.ones(len(p), dtype=bool)
    for leg in (np.stack([np.broadcast_to(a, p.shape), p], axis=1), np.stack([p, np.broadcast_to(b, p.shape)], axis=1)):
        lines = shapely.linestrings(leg)
        for c, r in zip(centres, radii, strict=True):
            ok &= ~shapely.dwithin(lines, shapely.Point(c), r)
    return float(length[ok].min())


def test_one_circle_apex_is_the_closed_form_tangent_corner():
    a, b, v = (0.0, 0.0), (40.0, 0.0), (20.0, 20.0)
    centre, r = (20.0, 3.0), 5.0
    length, point, placed = _step([centre], [r], a, v, b)
    assert placed
    rr = r * (1 + ts.GROW) + ts.GROW_M
    theta = math.atan2(3.0, 20.0) + math.asin(rr / math.hypot(20.0, 3.0))
    assert point == pytest.approx((20.0, 20.0 * math.tan(theta)), abs=1e-9)
    assert length == pytest.approx(2 * 20.0 / math.cos(theta), abs=1e-9)
    # Both legs touch the grown circle: clear of the true one by the growth, no more.
    for leg in (shapely.LineString([a, point]), shapely.LineString([point, b])):
        assert shapely.distance(leg, shapely.Point(centre)) == pytest.approx(rr, abs=1e-9)
        assert not shapely.dwithin(leg, shapely.Point(centre), r)


@pytest.mark.parametrize("seed", range(12))
def test_apex_is_the_shortest_clear_corner(seed):
    """Circles that all cross the chord: every clear corner keeps them inside, so the apex must
    be clear and no clear point of the triangle (a fine grid) may beat it."""
    rng = np.random.default_rng(seed)
    a, b = (0.0, 0.0), (50.0, 0.0)
    v = (float(rng.uniform(10, 40)), float(rng.uniform(25, 40)))
    k = int(rng.integers(1, 4))
    centres = [(float(rng.uniform(12, 38)), float(rng.uniform(-3, 4))) for _ in range(k)]
    radii = [float(rng.uniform(4, 7)) for _ in range(k)]
    assert _clear(a, v, centres, radii) and _clear(v, b, centres, radii)
    length, point, placed = _step(centres, radii, a, v, b)
    assert placed
    assert _clear(a, point, centres, radii) and _clear(point, b, centres, radii)
    assert length == pytest.approx(math.dist(a, point) + math.dist(point, b), abs=1e-9)
    brute = _brute(centres, radii, a, v, b)
    assert length <= brute + 1e-9
    # The grid's spacing (about 0.1 m here) bounds how far the brute force lies above it.
    assert brute - length < 0.5


def test_a_circle_inside_the_triangle_may_be_passed_on_the_outside():
    """A small circle near the old corner, clear of the chord: going around the chord's blocker
    alone is shorter and clear, so the step takes it; a circle that the shorter corner would
    cut stays inside."""
    a, b, v = (0.0, 0.0), (40.0, 0.0), (20.0, 30.0)
    blocker, small = ((20.0, 2.0), 5.0), ((20.0, 24.0), 1.0)
    alone, alone_pt, _ = _step([blocker[0]], [blocker[1]], a, v, b)
    length, point, placed = _step([blocker[0], small[0]], [blocker[1], small[1]], a, v, b)
    assert placed and length == pytest.approx(alone) and point == pytest.approx(alone_pt)
    # Now the small circle sits where that corner is: it must be kept inside.
    cut = ((20.0, alone_pt[1] - 0.3), 1.0)
    length, point, _ = _step([blocker[0], cut[0]], [blocker[1], cut[1]], a, v, b)
    assert length > alone + 0.1
    centres, radii = [blocker[0], cut[0]], [blocker[1], cut[1]]
    assert _clear(a, point, centres, radii) and _clear(point, b, centres, radii)
    assert point[1] > cut[0][1] + cut[1]


def test_no_circle_in_the_triangle_removes_the_corner():
    length, point, placed = _step([(20.0, -20.0)], [5.0], (0.0, 0.0), (10.0, 10.0), (40.0, 0.0))
    assert placed and length == pytest.approx(40.0) and point == pytest.approx((10.0, 0.0))


def test_an_end_inside_a_blocking_circle_is_left_to_the_grid_search():
    length, point, placed = _step([(2.0, 1.0)], [5.0], (0.0, 0.0), (20.0, 20.0), (40.0, 0.0))
    assert not placed and math.isinf(length) and point == [20.0, 20.0]


def _obstacles(polygon: bool = False):
    zones = (CircleZone("z1", (20.0, 20.0), 6.0), CircleZone("z2", (42.0, 30.0), 4.0))
    if polygon:
        zones += (PolygonZone("p1", ((5.0, 35.0), (15.0, 35.0), (15.0, 45.0), (5.0, 45.0))),)
    threats = (Threat("t1", (30.0, 8.0), 5.0, 0.5),)
    return build_obstacles(zones, threats, 1.15, np.array([[0.0, 0.0], [50.0, 50.0]]), ["u", "t"])


def _detours(obst, n, seed):
    """Polylines from (2, 2) to (48, 48) through random clear corners."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        p = np.vstack([[2.0, 2.0], rng.uniform(5, 45, (int(rng.integers(1, 4)), 2)), [48.0, 48.0]])
        if not obst.los.blocked(p[:-1], p[1:]).any():
            out.append(p)
    return out


def _length(p):
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())


def test_tightened_paths_are_clear_and_rarely_longer_than_the_grid_search():
    obst = _obstacles()
    polys = _detours(obst, 60, 5)
    radii = [obst.los.radii_m] * len(polys)
    got = tighten.tighten_many(polys, obst, radii)
    grid = tighten.tighten_many(polys, obst, radii, tangents=False)
    assert not obst.los.blocked(np.vstack([g[:-1] for g in got]), np.vstack([g[1:] for g in got])).any()
    gain = np.array([_length(r) - _length(g) for g, r in zip(got, grid, strict=True)])
    assert all(_length(g) <= _length(p) + 1e-9 for g, p in zip(got, polys, strict=True))
    # The grid search may pass a circle on the other side now and then; the tangents win
    # the rest, by at least the grid's spacing on some.
    assert (gain > -1e-6).mean() >= 0.9 and gain.max() > 0.01


def test_a_path_failing_the_final_check_is_searched_on_the_grid(monkeypatch):
    """Tangents built to shrunken circles cut the true ones: shapely's check at the end catches
    every such path and the grid search replaces it."""
    obst = _obstacles()
    polys = _detours(obst, 20, 9)
    radii = [obst.los.radii_m] * len(polys)
    grid = tighten.tighten_many(polys, obst, radii, tangents=False)
    assert not all(np.array_equal(g, r) for g, r in zip(tighten.tighten_many(polys, obst, radii), grid, strict=True))
    monkeypatch.setattr(ts, "GROW", -1e-3)
    got = tighten.tighten_many(polys, obst, radii)
    assert all(np.array_equal(g, r) for g, r in zip(got, grid, strict=True))


def test_polygons_use_the_grid_search():
    obst = _obstacles(polygon=True)
    polys = _detours(obst, 10, 3)
    radii = [obst.los.radii_m] * len(polys)
    got = tighten.tighten_many(polys, obst, radii)
    assert all(np.array_equal(g, r) for g, r in
               zip(got, tighten.tighten_many(polys, obst, radii, tangents=False), strict=True))


def test_unknown_keyword_is_rejected():
    with pytest.raises(TypeError):
        tighten.tighten_many([], _obstacles(), [], tangent=True)  # type: ignore[call-arg]


def _random_triangles(seed, n):
    """25 random circular zones on a 100 m square and ``n`` random triangles a-v-b, the first
    20 with their side a-b exactly tangent to the first circle; with each triangle's radii."""
    rng = np.random.default_rng(seed)
    zones = tuple(CircleZone(f"z{k}", (float(x), float(y)), float(r)) for k, (x, y, r) in
                  enumerate(zip(rng.uniform(0, 100, 25), rng.uniform(0, 100, 25), rng.uniform(1, 12, 25), strict=True)))
    obst = build_obstacles(zones, (), 1.0, np.zeros((0, 2)), [])
    a, v, b = (rng.uniform(0, 100, (n, 2)) for _ in range(3))
    c0, r0 = obst.los.centres_m[0], obst.los.radii_m[0]
    a[:20], b[:20] = c0 + [-30.0, r0], c0 + [30.0, r0]
    return obst, a, v, b, np.broadcast_to(obst.los.radii_m, (n, len(zones)))


@pytest.mark.parametrize("seed", range(3))
def test_triangle_circle_pairs_are_shapelys(seed):
    """Numpy's triangle-circle decision (with shapely near the radius) gives shapely's pairs,
    for triangles of either orientation, circles inside, across an edge, and touching one."""
    obst, a, v, b, radii = _random_triangles(seed, 300)
    got = set(zip(*(x.tolist() for x in obst.los.triangle_circle_pairs(a, v, b, radii)), strict=True))
    tri = shapely.polygons(np.stack([a, v, b, a], axis=1))
    want = {(i, c) for i in range(300) for c in range(len(obst.los.radii_m))
            if shapely.dwithin(tri[i], shapely.Point(obst.los.centres_m[c]), obst.los.radii_m[c])}
    assert got == want and len(want) > 100


def test_shared_corners_are_moved_once_and_as_alone():
    """Polylines that share corners (copies, a common start) tighten together exactly as each
    alone, also where the same corner carries other radii (a threat range shrunk)."""
    obst = _obstacles()
    polys = _detours(obst, 12, 11)
    polys += [polys[0].copy(), np.vstack([polys[0][:-1], [[40.0, 49.0], [48.0, 48.0]]])]
    radii = [obst.los.radii_m] * len(polys)
    over = np.array([[18.0, 8.0], [30.0, 16.0], [42.0, 8.0]])  # round threat t1, its chord through it
    shrunk = obst.los.radii_m.copy()
    shrunk[-1] *= 0.5
    polys += [over, over.copy()]
    radii += [obst.los.radii_m, shrunk]
    together = tighten.tighten_many(polys, obst, radii)
    assert together[-1][1][1] < together[-2][1][1] - 1.0  # the smaller range lets the corner lower
    for p, r, got in zip(polys, radii, together, strict=True):
        assert np.array_equal(got, tighten.tighten_many([p], obst, [r])[0])


@pytest.mark.parametrize("seed", [3, 4])
def test_chord_pairs_are_among_the_triangle_pairs(seed):
    """A circle near a triangle's chord is near the triangle: why the outside trials test the
    chord only for corners with two or more circles in their triangle."""
    obst, a, v, b, radii = _random_triangles(seed, 400)
    chord = set(zip(*(x.tolist() for x in obst.los.segment_circle_pairs(a, b, radii)), strict=True))
    tri = set(zip(*(x.tolist() for x in obst.los.triangle_circle_pairs(a, v, b, radii)), strict=True))
    assert chord <= tri and len(chord) > 50


def test_trials_are_every_proper_subset_of_the_free_circles():
    """_trials lists, per corner and mask in order, the circles across the chord and the free
    circles of the mask: what enumerating the subsets one by one gives."""
    rng = np.random.default_rng(5)
    n_c = 9
    across = rng.random((40, n_c)) < 0.2
    free = (rng.random((40, n_c)) < 0.25) & ~across
    free[free.sum(axis=1) > ts.MAX_FREE] = False
    free[0] = False
    free[0, [2, 5, 7]] = True  # three free circles: seven trials
    rows = np.flatnonzero(free.any(axis=1))
    g, tr, tc = ts._trials(across[rows], free[rows])
    got = [(int(rows[r]), sorted(tc[tr == t].tolist())) for t, r in enumerate(g.tolist())]
    want = []
    for r in rows.tolist():
        optional = np.flatnonzero(free[r]).tolist()
        for mask in range((1 << len(optional)) - 1):
            want.append((r, sorted(np.flatnonzero(across[r]).tolist()
                                   + [c for q, c in enumerate(optional) if mask >> q & 1])))
    assert got == want and sum(1 for r, _ in got if r == 0) == 7


def test_distinct_rows_are_numbered_by_first_appearance():
    rows = np.array([[1.0, 2.0], [3.0, 4.0], [1.0, 2.0], [5.0, 6.0], [3.0, 4.0]])
    first, slot = tighten._distinct(rows)
    assert first.tolist() == [0, 1, 3] and slot.tolist() == [0, 1, 0, 2, 1]
    assert np.array_equal(rows[first][slot], rows)
    assert [x.tolist() for x in tighten._distinct(np.zeros((0, 3)))] == [[], []]
    assert [x.tolist() for x in tighten._distinct(np.zeros((3, 0)))] == [[0], [0, 0, 0]]
