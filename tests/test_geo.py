"""Local frame <-> geodetic: round trips and known distances."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cosim.geo import LocalFrame, geodetic_to_local, local_to_geodetic


@pytest.mark.parametrize("lat0,lon0", [(39.65, -79.95), (0.0, 0.0), (-33.9, 151.2), (70.0, 179.9)])
def test_round_trip(lat0, lon0):
    f = LocalFrame(lat0, lon0, 300.0)
    for x, y, z in [(0, 0, 0), (20.5, 15, 50), (-2500, 3000, 120)]:
        lat, lon, h = f.to_geodetic(x, y, z)
        e, n, u = f.to_local(math.radians(lat), math.radians(lon), h)
        assert (e, n, u) == pytest.approx((x, y, z), abs=1e-6)


def test_origin_maps_to_itself():
    lat, lon, h = local_to_geodetic(39.65, -79.95, 300.0, 0.0, 0.0, 0.0)
    assert (lat, lon, h) == pytest.approx((39.65, -79.95, 300.0), abs=1e-9)


def test_north_metre_is_a_meridian_arc():
    # WGS84 meridian radius of curvature at 45 deg: M = a(1-e2)/(1-e2 sin^2)^1.5 = 6367381.8 m.
    lat, _, _ = local_to_geodetic(45.0, 10.0, 0.0, 0.0, 1000.0, 0.0)
    assert math.radians(lat - 45.0) * 6367381.8 == pytest.approx(1000.0, abs=0.01)


def test_inverse_function():
    e, n, u = geodetic_to_local(39.65, -79.95, 300.0, *local_to_geodetic(39.65, -79.95, 300.0, 10, -20, 5))
    assert (e, n, u) == pytest.approx((10, -20, 5), abs=1e-6)


def test_east_north_are_to_locals_first_two_exactly():
    """The flight loop's position read (to_east_north) gives to_local's east and north, the
    same floats, across a field of kilometres and heights of hundreds of metres."""
    rng = np.random.default_rng(7)
    f = LocalFrame(39.65, -79.95, 300.0)
    lat = np.radians(39.65 + rng.uniform(-0.05, 0.05, 500))
    lon = np.radians(-79.95 + rng.uniform(-0.05, 0.05, 500))
    h = 300.0 + rng.uniform(0.0, 500.0, 500)
    for a, b, c in zip(lat.tolist(), lon.tolist(), h.tolist(), strict=True):
        assert f.to_east_north(a, b, c) == f.to_local(a, b, c)[:2]
