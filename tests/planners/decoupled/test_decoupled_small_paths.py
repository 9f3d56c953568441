"""The plain-Python small-snapshot paths of the decoupled planner against the vectorised
versions they stand in for (bit for bit)."""

from __future__ import annotations

import numpy as np

from cosim.planners.decoupled import corner_step, shorten, tighten
from cosim.planners.decoupled.obstacles import build_obstacles
from cosim.scenario.model import CircleZone, Threat


def _obstacles():
    zones = (CircleZone("z1", (20.0, 20.0), 6.0), CircleZone("z2", (42.0, 30.0), 4.0))
    threats = (Threat("t1", (30.0, 8.0), 5.0, 0.5),)
    return build_obstacles(zones, threats, 1.15, np.array([[0.0, 0.0], [50.0, 50.0]]), ["u", "t"])


def test_small_step_is_the_one_pass_step():
    rng = np.random.default_rng(21)
    obst = _obstacles()
    centres = obst.los.centres_m.tolist()
    for m in (1, 3, 8, 40):
        a, v, b = (rng.uniform(5, 45, (m, 2)) for _ in range(3))
        a[0] = b[0] if m > 1 else a[0]  # a zero-length chord
        radii = rng.uniform(0.6, 1.2, (m, len(centres))) * obst.los.radii_m
        near = tighten.near_circles(obst, radii, a, v, b)
        rows = corner_step.near_rows(centres, radii.tolist(), a.tolist(), v.tolist(), b.tolist())
        assert rows == [list(np.flatnonzero(r)) for r in near]
        ref_l, ref_p = tighten._both(obst, radii, a, v, b, near)
        got_l, got_p = corner_step.small_step(tighten._ALL, centres, radii.tolist(), rows,
                                              a.tolist(), v.tolist(), b.tolist())
        assert got_l == ref_l.tolist()
        assert [list(p) for p in got_p] == ref_p.tolist()


def test_tightening_is_the_vectorised_one(monkeypatch):
    """tighten_many with its per-corner Python steps against the vectorised search only."""
    rng = np.random.default_rng(8)
    obst = _obstacles()
    polys = [np.vstack([[2.0, 2.0], rng.uniform(5, 45, (int(k), 2)), [48.0, 48.0]])
             for k in rng.integers(1, 5, 30)]
    radii = [obst.los_radii(obst.threat_range_m * f) for f in rng.uniform(0.5, 1.0, 30)]
    got = tighten.tighten_many(polys, obst, radii)
    monkeypatch.setattr(tighten, "small_step", lambda *a: (_ for _ in ()).throw(AssertionError))
    monkeypatch.setattr(tighten, "NEAR_WORK", -1)
    ref = tighten.tighten_many(polys, obst, radii)
    assert all(np.array_equal(g, r) for g, r in zip(got, ref))
    assert any(len(g) != len(p) or not np.array_equal(g, p) for g, p in zip(got, polys))


def _roadmap_like_paths(rng, k):
    paths = [np.vstack([[1.0, 1.0], rng.uniform(3, 47, (int(n), 2)), [49.0, 49.0]]) for n in rng.integers(0, 6, k)]
    paths.append(np.array([[10.0, 10.0]]))        # a one-point path
    paths.append(np.array([[3.0, 3.0], [3.0, 3.0], [30.0, 3.0]]))  # a repeated node
    return paths


def test_prepared_paths_are_split_and_ranged_path_by_path():
    rng = np.random.default_rng(31)
    obst = _obstacles()
    raws = _roadmap_like_paths(rng, 20)
    for parts in (1, 10):
        pts, ranges = shorten.prepared_paths(raws, obst, parts)
        for raw, p, r in zip(raws, pts, ranges):
            q = shorten.split_polyline(raw, parts)
            keep = np.ones(len(q), dtype=bool)
            keep[1:] = np.any(np.abs(np.diff(q, axis=0)) > 1e-12, axis=1)
            assert np.array_equal(p, q[keep])
            assert np.array_equal(r, shorten.los_threat_ranges(raw, obst))
    assert (ranges < obst.threat_range_m).any()


def test_small_walk_is_the_grouped_walk():
    rng = np.random.default_rng(32)
    obst = _obstacles()
    pts, ranges = shorten.prepared_paths(_roadmap_like_paths(rng, 12), obst, 10)
    radii = np.array([obst.los_radii(r) for r in ranges])
    small, clear_s = shorten._walk_small(pts, radii, obst)
    grouped, clear_g = shorten._walk_grouped(pts, radii, obst)
    assert [list(s) for s in small] == [g.tolist() for g in grouped]
    assert clear_s == clear_g and not all(clear_s)
