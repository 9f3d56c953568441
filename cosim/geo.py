"""Local frame <-> geodetic coordinates.

The local frame is x east, y north, metres, anchored at the scenario's ``origin``. A local
tangent-plane (ENU) conversion through WGS84 ECEF is used, exact enough for kilometre-scale
fields and exact at the origin. :class:`LocalFrame` precomputes the origin's terms in plain
floats, since the flight loop and the recorder convert at every step.
"""

from __future__ import annotations

import math

_A = 6378137.0  # WGS84 semi-major axis, m
_F = 1.0 / 298.257223563
_E2 = _F * (2.0 - _F)


def _ecef(lat: float, lon: float, h: float) -> tuple[float, float, float]:
    sl = math.sin(lat)
    n = _A / math.sqrt(1.0 - _E2 * sl * sl)
    c = (n + h) * math.cos(lat)
    return c * math.cos(lon), c * math.sin(lon), (n * (1.0 - _E2) + h) * sl


def ecef_to_geodetic(x: float, y: float, z: float) -> tuple[float, float, float]:
    """ECEF (m) -> (latitude rad, longitude rad, height m)."""
    lon = math.atan2(y, x)
    r = math.hypot(x, y)
    lat = math.atan2(z, r * (1.0 - _E2))
    h = 0.0
    for _ in range(5):  # fixed point on the latitude: converges to < 1e-12 rad in a few steps
        sl = math.sin(lat)
        n = _A / math.sqrt(1.0 - _E2 * sl * sl)
        h = r / math.cos(lat) - n
        lat = math.atan2(z, r * (1.0 - _E2 * n / (n + h)))
    sl = math.sin(lat)
    n = _A / math.sqrt(1.0 - _E2 * sl * sl)
    return lat, lon, r / math.cos(lat) - n


class LocalFrame:
    """The local ENU frame about a geodetic origin.

    Parameters
    ----------
    lat_deg, lon_deg : float
        Origin, degrees.
    h_m : float
        Origin height above the WGS84 ellipsoid (cosim uses the scenario's ground height).
    """

    __slots__ = ("lat0", "lon0", "h0", "x0", "y0", "z0", "e", "n", "u")

    def __init__(self, lat_deg: float, lon_deg: float, h_m: float = 0.0) -> None:
        self.lat0, self.lon0, self.h0 = math.radians(lat_deg), math.radians(lon_deg), h_m
        self.x0, self.y0, self.z0 = _ecef(self.lat0, self.lon0, h_m)
        sl, cl, so, co = math.sin(self.lat0), math.cos(self.lat0), math.sin(self.lon0), math.cos(self.lon0)
        self.e = (-so, co, 0.0)
        self.n = (-sl * co, -sl * so, cl)
        self.u = (cl * co, cl * so, sl)

    def to_local(self, lat_rad: float, lon_rad: float, h_m: float) -> tuple[float, float, float]:
        """(latitude rad, longitude rad, height m) -> (east, north, up) m."""
        x, y, z = _ecef(lat_rad, lon_rad, h_m)
        dx, dy, dz = x - self.x0, y - self.y0, z - self.z0
        e, n, u = self.e, self.n, self.u
        return (e[0] * dx + e[1] * dy, n[0] * dx + n[1] * dy + n[2] * dz,
                u[0] * dx + u[1] * dy + u[2] * dz)

    def to_east_north(self, lat_rad: float, lon_rad: float, h_m: float) -> tuple[float, float]:
        """(latitude rad, longitude rad, height m) -> (east, north) m: :meth:`to_local`'s first
        two, the same floats, without the up component (the flight loop's position, every
        step of every aircraft, needs no more)."""
        sl = math.sin(lat_rad)
        n_m = _A / math.sqrt(1.0 - _E2 * sl * sl)
        c = (n_m + h_m) * math.cos(lat_rad)
        dx, dy = c * math.cos(lon_rad) - self.x0, c * math.sin(lon_rad) - self.y0
        dz = (n_m * (1.0 - _E2) + h_m) * sl - self.z0
        e, n = self.e, self.n
        return e[0] * dx + e[1] * dy, n[0] * dx + n[1] * dy + n[2] * dz

    def to_geodetic(self, x_m: float, y_m: float, z_m: float = 0.0) -> tuple[float, float, float]:
        """(east, north, up) m -> (latitude deg, longitude deg, height m)."""
        e, n, u = self.e, self.n, self.u
        x = self.x0 + e[0] * x_m + n[0] * y_m + u[0] * z_m
        y = self.y0 + e[1] * x_m + n[1] * y_m + u[1] * z_m
        z = self.z0 + n[2] * y_m + u[2] * z_m
        lat, lon, h = ecef_to_geodetic(x, y, z)
        return math.degrees(lat), math.degrees(lon), h


def local_to_geodetic(lat0_deg: float, lon0_deg: float, h0_m: float,
                      x_m: float, y_m: float, z_m: float = 0.0) -> tuple[float, float, float]:
    """Local ENU (m) about the origin -> (latitude deg, longitude deg, height m)."""
    return LocalFrame(lat0_deg, lon0_deg, h0_m).to_geodetic(x_m, y_m, z_m)


def geodetic_to_local(lat0_deg: float, lon0_deg: float, h0_m: float,
                      lat_deg: float, lon_deg: float, h_m: float) -> tuple[float, float, float]:
    """(latitude deg, longitude deg, height m) -> local ENU (m) about the origin."""
    return LocalFrame(lat0_deg, lon0_deg, h0_m).to_local(math.radians(lat_deg), math.radians(lon_deg), h_m)
