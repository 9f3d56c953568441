"""Plan-versus-flight metrics, computed from a flown track after the flight.

All of these are vectorised over the track (numpy and shapely), so the flight loop only
appends samples. The definitions are the contract's:

- ``xtrack_*``: distance from the flown position to the path being followed at that time;
- ``nfz_*``: entries into the true (not inflated) zones, time inside, deepest point;
- ``threat_time_s``: time inside any threat's range; ``p_kill`` = 1 - prod(1 - pok) over the
  threats whose range was entered;
- ``targets.*.miss_m``: closest approach of the flown track to the target, and when.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np
import shapely

from cosim.planners.path import Path
from cosim.scenario.model import CircleZone, Scenario, Threat, Zone
from cosim.sim.track import Track


@dataclass(frozen=True)
class TargetPass:
    """Closest approach of the flown track to one target."""

    miss_m: float
    time_s: float


@dataclass(frozen=True)
class UavMetrics:
    """What one UAV's flight measured. Lengths m, times s, angles deg."""

    flown_m: float
    planned_m: float
    flight_s: float
    xtrack_max_m: float
    xtrack_mean_m: float
    xtrack_rms_m: float
    nfz_incursions: int
    nfz_time_s: float
    nfz_depth_max_m: float
    nfz_zones: tuple[str, ...]
    threat_time_s: float
    threats_entered: tuple[str, ...]
    p_kill: float
    bank_max_deg: float
    load_factor_max: float
    altitude_dev_max_m: float
    targets: Mapping[str, TargetPass] = field(default_factory=dict)

    def to_json(self) -> dict:
        return {
            "flown_m": _r(self.flown_m), "planned_m": _r(self.planned_m), "flight_s": _r(self.flight_s),
            "xtrack_max_m": _r(self.xtrack_max_m), "xtrack_mean_m": _r(self.xtrack_mean_m),
            "xtrack_rms_m": _r(self.xtrack_rms_m),
            "nfz_incursions": self.nfz_incursions, "nfz_time_s": _r(self.nfz_time_s),
            "nfz_depth_max_m": _r(self.nfz_depth_max_m), "nfz_zones": list(self.nfz_zones),
            "threat_time_s": _r(self.threat_time_s), "threats_entered": list(self.threats_entered),
            "p_kill": _r(self.p_kill, 6),
            "bank_max_deg": _r(self.bank_max_deg), "load_factor_max": _r(self.load_factor_max),
            "altitude_dev_max_m": _r(self.altitude_dev_max_m),
            "targets": {k: {"miss_m": _r(v.miss_m), "time_s": _r(v.time_s)} for k, v in self.targets.items()},
        }


def _r(x: float, nd: int = 3) -> float | None:
    x = float(x)
    return round(x, nd) if math.isfinite(x) else None


def signed_distances_m(zone: Zone | Threat, xy: np.ndarray) -> np.ndarray:
    """Signed distance of each point to the zone's true boundary (negative inside)."""
    if isinstance(zone, (CircleZone, Threat)):
        c = zone.center_m if isinstance(zone, CircleZone) else zone.position_m
        r = zone.radius_m if isinstance(zone, CircleZone) else zone.range_m
        return np.hypot(xy[:, 0] - c[0], xy[:, 1] - c[1]) - r
    poly = zone.polygon
    pts = shapely.points(xy)
    d = shapely.distance(poly.exterior, pts)
    return np.where(shapely.contains(poly, pts), -d, d)


def _interval_time_inside(t: np.ndarray, inside: np.ndarray) -> float:
    """Time inside, counting half an interval where only one end is inside."""
    if len(t) < 2:
        return 0.0
    dt = np.diff(t)
    w = (inside[:-1].astype(float) + inside[1:].astype(float)) / 2.0
    return float(np.sum(dt * w))


def _entries(inside: np.ndarray) -> int:
    if len(inside) == 0:
        return 0
    return int(inside[0]) + int(np.sum(inside[1:] & ~inside[:-1]))


def xtrack_m(xy: np.ndarray, path: Path) -> np.ndarray:
    """Distance of each point to ``path``."""
    return shapely.distance(path.linestring(), shapely.points(xy))


def closest_approach(track: Track, p: Sequence[float]) -> TargetPass:
    """Closest approach of the track polyline to point ``p`` (interpolated between samples)."""
    xy = track.xy_m
    if len(xy) == 0:
        return TargetPass(math.inf, math.nan)
    if len(xy) == 1:
        return TargetPass(float(math.hypot(*(xy[0] - p))), float(track.t_s[0]))
    seg = np.diff(xy, axis=0)
    L2 = np.einsum("ij,ij->i", seg, seg)
    rel = np.asarray(p, dtype=float) - xy[:-1]
    f = np.clip(np.einsum("ij,ij->i", rel, seg) / np.where(L2 > 0, L2, 1.0), 0.0, 1.0)
    near = xy[:-1] + seg * f[:, None]
    d = np.hypot(near[:, 0] - p[0], near[:, 1] - p[1])
    i = int(np.argmin(d))
    t = track.t_s
    return TargetPass(float(d[i]), float(t[i] + f[i] * (t[i + 1] - t[i])))


def compute_metrics(track: Track, scenario: Scenario, *, paths: Sequence[tuple[float, Path]],
                    targets: Mapping[str, Sequence[float]], altitude_cmd_m: float,
                    following_until_s: float | None = None) -> UavMetrics:
    """Measure one UAV's flight.

    Parameters
    ----------
    track : Track
        The flown samples.
    scenario : Scenario
        Zones and threats (their true extents).
    paths : sequence of (t_start_s, Path)
        The paths followed, each from its start time (replans add entries).
    targets : mapping of id to (x_m, y_m)
        Targets whose closest approach is reported.
    altitude_cmd_m : float
        The commanded constant altitude, m.
    following_until_s : float, optional
        Cross-track error counts only up to this time (e.g. until the last target is
        passed; loitering afterwards is not path following).
    """
    t, xy = track.t_s, track.xy_m
    flown = float(np.sum(np.hypot(*np.diff(xy, axis=0).T))) if len(xy) > 1 else 0.0

    xt = np.full(len(t), np.nan)
    starts = [p[0] for p in paths] + [math.inf]
    for (t0, path), t1 in zip(paths, starts[1:], strict=True):
        sel = (t >= t0) & (t < t1)
        if following_until_s is not None:
            sel &= t <= following_until_s
        if np.any(sel):
            xt[sel] = xtrack_m(xy[sel], path)
    xt = xt[np.isfinite(xt)]

    nfz_inc, nfz_time, depth, zones_hit = 0, 0.0, 0.0, []
    any_inside = np.zeros(len(t), dtype=bool)
    for z in scenario.nfz:
        sd = signed_distances_m(z, xy) if len(xy) else np.zeros(0)
        inside = sd < 0.0
        if np.any(inside):
            zones_hit.append(z.id)
            nfz_inc += _entries(inside)
            depth = max(depth, float(-sd.min()))
        any_inside |= inside
    nfz_time = _interval_time_inside(t, any_inside)

    in_threat = np.zeros(len(t), dtype=bool)
    entered, survive = [], 1.0
    for thr in scenario.threats:
        inside = signed_distances_m(thr, xy) < 0.0 if len(xy) else np.zeros(0, dtype=bool)
        if np.any(inside):
            entered.append(thr.id)
            survive *= 1.0 - thr.pok
        in_threat |= inside

    bank = np.abs(track.column("bank_rad"))
    nz = track.column("load_factor")
    alt = track.column("altitude_m")
    return UavMetrics(
        flown_m=flown,
        planned_m=float(paths[0][1].length_m) if paths else 0.0,
        flight_s=float(t[-1] - t[0]) if len(t) else 0.0,
        xtrack_max_m=float(xt.max()) if len(xt) else 0.0,
        xtrack_mean_m=float(xt.mean()) if len(xt) else 0.0,
        xtrack_rms_m=float(np.sqrt(np.mean(xt ** 2))) if len(xt) else 0.0,
        nfz_incursions=nfz_inc, nfz_time_s=nfz_time, nfz_depth_max_m=depth, nfz_zones=tuple(zones_hit),
        threat_time_s=_interval_time_inside(t, in_threat), threats_entered=tuple(entered),
        p_kill=1.0 - survive,
        bank_max_deg=math.degrees(float(bank.max())) if len(bank) else 0.0,
        load_factor_max=float(nz.max()) if len(nz) else 0.0,
        altitude_dev_max_m=float(np.abs(alt - altitude_cmd_m).max()) if len(alt) else 0.0,
        targets={k: closest_approach(track, p) for k, p in targets.items()},
    )


__all__ = ["TargetPass", "UavMetrics", "compute_metrics", "closest_approach", "signed_distances_m",
           "xtrack_m"]
