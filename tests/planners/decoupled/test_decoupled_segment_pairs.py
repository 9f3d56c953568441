"""ZoneSet.blocked (numpy distances, shapely near the radius) against shapely's exact test."""

from __future__ import annotations

import numpy as np
import shapely

from cosim.planners.decoupled.obstacles import SEGMENT_CHUNK, ZoneSet


def _circles(rng: np.random.Generator, n: int) -> ZoneSet:
    return ZoneSet(np.arange(n), rng.uniform(0, 500, (n, 2)), rng.uniform(5, 40, n),
                   np.zeros(0, dtype=int), np.array([], dtype=object))


def _exact(zs: ZoneSet, a: np.ndarray, b: np.ndarray, radii: np.ndarray) -> np.ndarray:
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    r = np.broadcast_to(radii, (len(a), len(zs.radii_m)))
    return np.array([bool(shapely.dwithin(ln, zs.points, rr).any()) for ln, rr in zip(lines, r, strict=True)])


def test_blocked_matches_shapely_on_random_and_grazing_segments() -> None:
    rng = np.random.default_rng(7)
    zs = _circles(rng, 25)
    a = rng.uniform(0, 500, (3000, 2))
    b = a + rng.uniform(-80, 80, (3000, 2))
    # Grazing segments: tangent to a circle at exactly its radius, and a hair inside/outside.
    k = rng.integers(0, 25, 600)
    ang = rng.uniform(0, 2 * np.pi, 600)
    normal = np.stack([np.cos(ang), np.sin(ang)], axis=1)
    along = np.stack([-normal[:, 1], normal[:, 0]], axis=1)
    off = zs.radii_m[k] + np.repeat([0.0, 1e-9, -1e-9, 1e-7, -1e-7, 1e-3], 100)
    foot = zs.centres_m[k] + off[:, None] * normal
    a = np.vstack([a, foot - 30 * along, foot])
    b = np.vstack([b, foot + 30 * along, foot])  # the last 600: zero-length segments
    got = zs.blocked(a, b)
    assert got.any() and not got.all()
    np.testing.assert_array_equal(got, _exact(zs, a, b, zs.radii_m))


def test_blocked_per_segment_radii_across_chunks() -> None:
    rng = np.random.default_rng(8)
    zs = _circles(rng, 10)
    n = SEGMENT_CHUNK + 500
    a = rng.uniform(0, 500, (n, 2))
    b = a + rng.uniform(-50, 50, (n, 2))
    radii = rng.uniform(0, 30, (n, 10))
    np.testing.assert_array_equal(zs.blocked(a, b, radii), _exact(zs, a, b, radii))
