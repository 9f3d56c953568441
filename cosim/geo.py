"""Local frame <-> geodetic coordinates.

The local frame is x east, y north, metres, anchored at the scenario's ``origin``. A local
tangent-plane (ENU) conversion through WGS84 ECEF is used, exact enough for kilometre-scale
fields and exact at the origin.
"""

from __future__ import annotations

import math

import numpy as np

_A = 6378137.0  # WGS84 semi-major axis, m
_F = 1.0 / 298.257223563
_E2 = _F * (2.0 - _F)


def _ecef(lat: float, lon: float, h: float) -> np.ndarray:
    n = _A / math.sqrt(1.0 - _E2 * math.sin(lat) ** 2)
    return np.array([(n + h) * math.cos(lat) * math.cos(lon),
                     (n + h) * math.cos(lat) * math.sin(lon),
                     (n * (1.0 - _E2) + h) * math.sin(lat)])


def _enu_basis(lat: float, lon: float) -> np.ndarray:
    sl, cl, so, co = math.sin(lat), math.cos(lat), math.sin(lon), math.cos(lon)
    return np.array([[-so, co, 0.0], [-sl * co, -sl * so, cl], [cl * co, cl * so, sl]])


def local_to_geodetic(lat0_deg: float, lon0_deg: float, h0_m: float,
                      x_m: float, y_m: float, z_m: float = 0.0) -> tuple[float, float, float]:
    """Local ENU (m) about the origin -> (latitude deg, longitude deg, height m)."""
    lat0, lon0 = math.radians(lat0_deg), math.radians(lon0_deg)
    p = _ecef(lat0, lon0, h0_m) + _enu_basis(lat0, lon0).T @ np.array([x_m, y_m, z_m])
    return ecef_to_geodetic(p)


def ecef_to_geodetic(p: np.ndarray) -> tuple[float, float, float]:
    x, y, z = map(float, p)
    lon = math.atan2(y, x)
    r = math.hypot(x, y)
    lat = math.atan2(z, r * (1.0 - _E2))
    for _ in range(6):  # Bowring-style fixed point: converges to < 1e-12 rad in a few steps
        n = _A / math.sqrt(1.0 - _E2 * math.sin(lat) ** 2)
        h = r / math.cos(lat) - n
        lat = math.atan2(z, r * (1.0 - _E2 * n / (n + h)))
    n = _A / math.sqrt(1.0 - _E2 * math.sin(lat) ** 2)
    h = r / math.cos(lat) - n
    return math.degrees(lat), math.degrees(lon), h


def geodetic_to_local(lat0_deg: float, lon0_deg: float, h0_m: float,
                      lat_deg: float, lon_deg: float, h_m: float) -> tuple[float, float, float]:
    """(latitude deg, longitude deg, height m) -> local ENU (m) about the origin."""
    lat0, lon0 = math.radians(lat0_deg), math.radians(lon0_deg)
    d = _ecef(math.radians(lat_deg), math.radians(lon_deg), h_m) - _ecef(lat0, lon0, h0_m)
    e, n, u = _enu_basis(lat0, lon0) @ d
    return float(e), float(n), float(u)
