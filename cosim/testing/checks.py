"""Pre-flight checks of a plan against the aircraft's measured envelope and the world.

Each check reports where it fails (UAV, place, numbers), so that a planner change that cuts
a zone or asks for a turn the aircraft cannot fly is found before anything flies.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely

from cosim.planners.path import Arc
from cosim.planners.plan import Plan
from cosim.scenario.model import Scenario


@dataclass(frozen=True)
class PlanIssue:
    """One place where a plan is not flyable."""

    uav_id: str
    check: str
    where: str
    detail: str

    def __str__(self) -> str:
        return f"{self.uav_id}: {self.check} at {self.where}: {self.detail}"


def _xy(p) -> str:  # noqa: ANN001
    return f"({p[0]:.2f}, {p[1]:.2f})"


def corner_radius_limit_m(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> float:
    """Largest fillet radius that fits the corner a-b-c within half of each adjacent segment.

    A fillet of radius R at a turn of angle theta needs R * tan(theta / 2) of each segment.
    """
    u, v = b - a, c - b
    lu, lv = float(np.hypot(*u)), float(np.hypot(*v))
    if lu < 1e-9 or lv < 1e-9:
        return math.inf
    cos_t = float(np.clip(np.dot(u, v) / (lu * lv), -1.0, 1.0))
    theta = math.acos(cos_t)
    if theta < 1e-6:
        return math.inf
    return min(lu, lv) / 2.0 / math.tan(theta / 2.0)


def check_plan(plan: Plan, scenario: Scenario, *, min_turn_radius_m: float, min_speed_mps: float,
               max_speed_mps: float, target_tolerance_m: float = 0.5,
               radius_tolerance: float = 0.01) -> list[PlanIssue]:
    """Every place where ``plan`` is not flyable by an aircraft with this envelope.

    Parameters
    ----------
    min_turn_radius_m : float
        The aircraft's measured minimum turn radius at cruise, m.
    min_speed_mps, max_speed_mps : float
        The aircraft's speed envelope, m/s (checked against planned per-step speeds).
    target_tolerance_m : float
        How close the planned path must pass each assigned target, m.
    radius_tolerance : float
        Relative slack on the turn radius (planners round), e.g. 0.01 = 1 %.
    """
    issues: list[PlanIssue] = []
    zones = [(z.id, z.geometry()) for z in scenario.nfz]
    r_ok = min_turn_radius_m * (1.0 - radius_tolerance)
    for uid, up in plan.uavs.items():
        if not up.targets:
            continue
        for seg in up.path.segments:
            if isinstance(seg, Arc) and seg.length_m > 1e-6 and seg.radius_m < r_ok:
                issues.append(PlanIssue(uid, "curvature", _xy(seg.start_m),
                                        f"arc of radius {seg.radius_m:.2f} m; the aircraft turns no tighter than "
                                        f"{min_turn_radius_m:.2f} m"))
        wp = np.asarray(up.waypoints_m, dtype=float)
        has_arcs = any(isinstance(s, Arc) for s in up.path.segments)
        if not has_arcs:
            for i in range(1, len(wp) - 1):
                rmax = corner_radius_limit_m(wp[i - 1], wp[i], wp[i + 1])
                if rmax < r_ok:
                    issues.append(PlanIssue(uid, "curvature", _xy(wp[i]),
                                            f"corner fits a turn of at most {rmax:.2f} m radius; the aircraft "
                                            f"needs {min_turn_radius_m:.2f} m"))
        if up.velocities_mps is not None:
            speeds = np.hypot(*np.asarray(up.velocities_mps, dtype=float).T)
            for i, s in enumerate(speeds[: len(wp)]):
                if s < min_speed_mps * 0.999 or s > max_speed_mps * 1.001:
                    issues.append(PlanIssue(uid, "speed", f"step {i} {_xy(wp[min(i, len(wp) - 1)])}",
                                            f"{s:.2f} m/s outside the envelope {min_speed_mps:.2f}-{max_speed_mps:.2f} m/s"))
        line = up.path.linestring()
        for zid, geom in zones:
            inter = line.intersection(geom)
            if not inter.is_empty and inter.length > 1e-6:
                pts = np.asarray(shapely.get_coordinates(inter))
                depth = max(-z.signed_distance_m(tuple(p)) for z in scenario.nfz if z.id == zid for p in pts)
                issues.append(PlanIssue(uid, "no-fly zone", _xy(pts[0]),
                                        f"{inter.length:.2f} m of path inside {zid}, up to {max(depth, 0.0):.2f} m deep"))
        for tid in up.targets:
            try:
                t = scenario.target(tid)
            except KeyError:
                continue  # duplicates of a target carry derived ids; they are checked as the original
            d = line.distance(shapely.Point(t.position_m))
            if d > target_tolerance_m:
                issues.append(PlanIssue(uid, "target", tid, f"the path passes {d:.2f} m from it"))
            inside = [z.id for z in scenario.nfz if z.signed_distance_m(t.position_m) <= 0]
            if inside:
                issues.append(PlanIssue(uid, "target", tid, f"inside no-fly zone {', '.join(inside)}: unreachable"))
    return issues


def format_issues(title: str, issues: list[PlanIssue]) -> str:
    lines = [f"{title}: {len(issues)} pre-flight issue(s)"]
    if issues:
        w = max(len(i.where) for i in issues)
        lines.append(f"  {'uav':<8}{'check':<14}{'where':<{w + 2}}detail")
        lines.extend(f"  {i.uav_id:<8}{i.check:<14}{i.where:<{w + 2}}{i.detail}" for i in issues)
    return "\n".join(lines)
