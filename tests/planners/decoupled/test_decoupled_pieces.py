"""Exact zone tests of lines and arcs (cosim.planners.decoupled.pieces) against sampled ones."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely

from cosim.planners.decoupled.obstacles import ZoneSet, build_obstacles
from cosim.planners.decoupled.pieces import pieces_of, touched, zone_hits
from cosim.planners.path import Arc, Line, Path
from cosim.scenario.model import CircleZone, PolygonZone


def _circles(rng: np.random.Generator, n: int) -> ZoneSet:
    return ZoneSet(np.arange(n), rng.uniform(0, 300, (n, 2)), rng.uniform(5, 40, n),
                   np.zeros(0, dtype=int), np.array([], dtype=object))


def _random_arcs(rng: np.random.Generator, n: int) -> list[Arc]:
    return [Arc((float(x), float(y)), float(r), float(a), float(s)) for x, y, r, a, s in zip(
        rng.uniform(0, 300, n), rng.uniform(0, 300, n), rng.uniform(1, 60, n),
        rng.uniform(-4 * math.pi, 4 * math.pi, n), rng.uniform(-2 * math.pi, 2 * math.pi, n), strict=True)]


def _sampled_distance(arc: Arc, c: np.ndarray) -> float:
    pts = arc.sample(arc.length_m / 20000 + 1e-9)
    return float(np.linalg.norm(pts - c, axis=1).min())


def test_arc_distance_is_the_nearest_sampled_point() -> None:
    """The closed form against 20,000 points per arc: never above the nearest sample, and
    below it by at most the spacing's sagitta-free bound (half a step)."""
    from cosim.planners.decoupled.obstacles import _arc_distance

    rng = np.random.default_rng(11)
    arcs = _random_arcs(rng, 300)
    c = rng.uniform(-50, 350, (300, 2))
    got = _arc_distance(np.array([a.center_m for a in arcs]), np.array([a.radius_m for a in arcs]),
                        np.array([a.start_angle_rad for a in arcs]), np.array([a.sweep_rad for a in arcs]), c)
    ref = np.array([_sampled_distance(a, p) for a, p in zip(arcs, c, strict=True)])
    step = np.array([a.length_m / 20000 for a in arcs])
    assert np.all(got <= ref + 1e-9)
    assert np.all(got >= ref - step / 2 - 1e-9)


def test_arc_distance_at_the_centre_and_zero_sweep() -> None:
    from cosim.planners.decoupled.obstacles import _arc_distance

    o = np.array([[0.0, 0.0], [0.0, 0.0], [0.0, 0.0]])
    r = np.array([5.0, 5.0, 5.0])
    start = np.array([0.0, 0.0, 0.0])
    sweep = np.array([1.0, 0.0, -0.5])
    c = np.array([[0.0, 0.0], [0.0, 3.0], [3.0, 0.0]])
    got = _arc_distance(o, r, start, sweep, c)
    # Centre: every point at 5; zero sweep: the start point (5, 0); (3, 0) on the arc's radius.
    np.testing.assert_allclose(got, [5.0, math.hypot(5.0, 3.0), 2.0])


def test_grazing_circles_just_in_and_just_out() -> None:
    """Circles whose edge lies a hair inside or outside an arc's middle, or its ends."""
    rng = np.random.default_rng(12)
    arcs = _random_arcs(rng, 200)
    arcs = [a for a in arcs if abs(a.sweep_rad) > 0.2]
    mid = [a.point_at(a.length_m / 2) for a in arcs]
    centres, radii, expect = [], [], []
    for a, m in zip(arcs, mid, strict=True):
        u = np.subtract(m, a.center_m) / a.radius_m
        for off, inside in ((1e-6, True), (-1e-6, False)):
            rad = float(rng.uniform(2, 20))
            # Outside the arc's circle along the radius through its middle.
            centres.append(np.asarray(m) + u * rad)
            radii.append(rad + off)
            expect.append(inside)
    zs = ZoneSet(np.arange(len(radii)), np.array(centres), np.array(radii), np.zeros(0, dtype=int),
                 np.array([], dtype=object))
    gi, ci = zone_hits(zs, pieces_of([(a,) for a in arcs]))
    hit = np.zeros(len(radii), dtype=bool)
    hit[ci[ci // 2 == gi]] = True
    np.testing.assert_array_equal(hit, expect)


def test_zone_hits_match_shapely_on_sampled_paths() -> None:
    """Whole paths of lines and arcs: the exact pairs are those of a finely sampled shapely
    test wherever the distance is not within the sampling's error of the radius."""
    rng = np.random.default_rng(13)
    zs = _circles(rng, 20)
    paths = []
    for a in _random_arcs(rng, 120):
        head = Line((float(a.start_m[0]) - 30.0, float(a.start_m[1])), a.start_m)
        tail = Line(a.end_m, (float(a.end_m[0]), float(a.end_m[1]) + 40.0))
        paths.append(Path((head, a, tail)))
    pc = pieces_of([p.segments for p in paths])
    gi, ci = zone_hits(zs, pc)
    got = set(zip(gi.tolist(), ci.tolist(), strict=True))
    lines = [p.linestring(arc_step_m=0.01) for p in paths]
    dist = np.array([[shapely.distance(ln, pt) for pt in zs.points] for ln in lines])
    ref = {(g, c) for g, c in zip(*np.nonzero(dist <= zs.radii_m), strict=True)}
    unsure = {(g, c) for g, c in zip(*np.nonzero(np.abs(dist - zs.radii_m) < 1e-3), strict=True)}
    assert got and got - unsure == ref - unsure
    np.testing.assert_array_equal(touched(zs, pc), np.isin(np.arange(len(paths)), gi))


@pytest.mark.parametrize("offset_m", [0.5, -0.5])
def test_polygons_use_the_sampled_lines(offset_m: float) -> None:
    """A polygon zone is tested against the lines the caller gives; circles exactly."""
    square = PolygonZone("sq", ((10.0, 10.0), (20.0, 10.0), (20.0, 20.0), (10.0, 20.0)))
    disc = CircleZone("c", (50.0, 15.0), 3.0)
    obst = build_obstacles((square, disc), (), 1.0, np.zeros((0, 2)), [])
    line = Path((Line((0.0, 10.0 - offset_m), (60.0, 10.0 - offset_m)),))
    pc = pieces_of([line.segments])
    gi, zi = zone_hits(obst.true, pc, lambda: np.array([line.linestring()], dtype=object))
    assert zi.tolist() == ([0] if offset_m < 0 else [])
