"""Foxglove ``SceneUpdate`` messages of the battlefield, the UAV markers and the plan.

Each builder returns one complete ``SceneUpdate``: it first deletes every entity of its
topic, then re-adds the full set. When the user seeks, Foxglove shows the latest message per
topic, so a message that carried only a change would show an incomplete scene.

Heights: the ground is z = 0 (the origin's ``ground_m``), the UAVs fly at the scenario's
``altitude_m``; zone and threat volumes reach above it so a UAV inside one is seen inside.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from itertools import pairwise
from typing import Any

import numpy as np
import shapely
from foxglove.messages import (
    ArrowPrimitive,
    Color,
    CylinderPrimitive,
    KeyValuePair,
    LinePrimitive,
    LinePrimitiveLineType,
    Point3,
    Pose,
    Quaternion,
    SceneEntity,
    SceneEntityDeletion,
    SceneEntityDeletionType,
    SceneUpdate,
    SpherePrimitive,
    TextPrimitive,
    Timestamp,
    TriangleListPrimitive,
    Vector3,
)
from shapely.geometry import Polygon

from cosim.planners.plan import Plan
from cosim.record.details import candidate_lines, path_points, rings, roadmap_segments, step_points
from cosim.record.topics import WORLD_FRAME
from cosim.scenario.model import CircleZone, Scenario

RGBA = tuple[float, float, float, float]

#: Target colours by mission state (the dynamic mission's target life cycle).
TARGET_COLORS: dict[str, RGBA] = {
    "unclassified": (1.00, 0.85, 0.10, 1.0),
    "classified": (1.00, 0.55, 0.00, 1.0),
    "attacked": (0.90, 0.10, 0.10, 1.0),
    "assessed": (0.60, 0.25, 0.85, 1.0),
    "destroyed": (0.25, 0.25, 0.25, 1.0),
    "misidentified": (1.00, 0.40, 0.75, 1.0),
    "hidden": (0.70, 0.70, 0.70, 0.35),
    "popup-pending": (0.30, 0.80, 1.00, 0.40),
}
#: Threat-range colours by state (translucent: the UAVs fly through them).
THREAT_COLORS: dict[str, RGBA] = {
    "active": (1.00, 0.45, 0.00, 0.22),
    "fired": (1.00, 0.00, 0.00, 0.45),
    "inactive": (0.55, 0.55, 0.55, 0.12),
}
#: Any state not listed above: a neutral grey, so an unknown state is visible, not hidden.
NEUTRAL: RGBA = (0.60, 0.60, 0.60, 0.8)
NFZ_COLOR: RGBA = (0.85, 0.05, 0.25, 0.30)
NFZ_EDGE: RGBA = (0.85, 0.05, 0.25, 1.0)
FIELD_COLOR: RGBA = (0.80, 0.80, 0.80, 1.0)
ROADMAP_COLOR: RGBA = (0.55, 0.65, 0.75, 0.6)
BLOCKED_COLOR: RGBA = (0.85, 0.05, 0.25, 0.25)  # roadmap edges through a zone
CANDIDATE_COLOR: RGBA = (0.75, 0.75, 0.75, 0.35)
ZONES_USED_COLOR: RGBA = (0.90, 0.30, 0.90, 0.8)
#: UAV colours (paths, arrows), in the scenario's UAV order.
UAV_PALETTE: tuple[RGBA, ...] = (
    (0.12, 0.47, 0.71, 1.0), (0.17, 0.63, 0.17, 1.0), (0.58, 0.40, 0.74, 1.0),
    (0.09, 0.75, 0.81, 1.0), (0.55, 0.34, 0.29, 1.0), (0.89, 0.47, 0.76, 1.0),
    (0.74, 0.74, 0.13, 1.0), (0.50, 0.50, 0.50, 1.0),
)
#: Faint factor on the alpha of an object that has not appeared yet (a pop-up).
PENDING_ALPHA = 0.3

_IDENTITY = Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)  # Quaternion() would be all zeros


def color(rgba: RGBA, alpha_scale: float = 1.0) -> Color:
    r, g, b, a = rgba
    return Color(r=r, g=g, b=b, a=a * alpha_scale)


def uav_colors(uav_ids: Sequence[str]) -> dict[str, RGBA]:
    """A colour per UAV id, from :data:`UAV_PALETTE` in the given order."""
    return {uid: UAV_PALETTE[i % len(UAV_PALETTE)] for i, uid in enumerate(uav_ids)}


def timestamp(log_time_ns: int) -> Timestamp:
    return Timestamp(log_time_ns // 1_000_000_000, log_time_ns % 1_000_000_000)


def _pose(x: float = 0.0, y: float = 0.0, z: float = 0.0) -> Pose:
    return Pose(position=Vector3(x=x, y=y, z=z), orientation=_IDENTITY)


def _line(points: Iterable[Sequence[float]], z: float, rgba: RGBA, *, kind: LinePrimitiveLineType
          = LinePrimitiveLineType.LineStrip, thickness_px: float = 2.0, alpha_scale: float = 1.0
          ) -> LinePrimitive:
    # An array's rows as plain floats at once: indexing it point by point costs a numpy
    # scalar per coordinate (a plan's roadmap has thousands).
    xy = points[:, :2].tolist() if isinstance(points, np.ndarray) and points.ndim == 2 else points
    pts = [Point3(x=float(p[0]), y=float(p[1]), z=z) for p in xy]
    return LinePrimitive(type=kind, pose=_pose(), thickness=thickness_px, scale_invariant=True,
                         points=pts, color=color(rgba, alpha_scale))


def _text(text: str, x: float, y: float, z: float, rgba: RGBA = (1.0, 1.0, 1.0, 1.0)) -> TextPrimitive:
    return TextPrimitive(pose=_pose(x, y, z), billboard=True, font_size=13.0, scale_invariant=True,
                         color=color(rgba), text=text)


def _meta(**items: Any) -> list[KeyValuePair]:
    return [KeyValuePair(key=k, value=str(v)) for k, v in items.items()]


def _entity(eid: str, ts: Timestamp, *, frame_id: str = WORLD_FRAME, frame_locked: bool = False,
            metadata: list[KeyValuePair] | None = None, **primitives: Any) -> SceneEntity:
    return SceneEntity(timestamp=ts, frame_id=frame_id, id=eid, frame_locked=frame_locked,
                       metadata=metadata or [], **primitives)


def _delete_all(ts: Timestamp) -> list[SceneEntityDeletion]:
    return [SceneEntityDeletion(timestamp=ts, type=SceneEntityDeletionType.All, id="")]


def _sizes(scenario: Scenario) -> tuple[float, float]:
    """(marker size, volume height), metres, scaled to the field so both stay visible."""
    marker = min(max(0.02 * scenario.battlefield.diagonal_m, 0.5), 50.0)
    height = max(1.5 * scenario.altitude_m, 2.0 * marker)
    return marker, height


def _triangulate(poly: Polygon) -> list[Polygon]:
    """Triangles covering ``poly`` (constrained Delaunay where shapely has it)."""
    cdt = getattr(shapely, "constrained_delaunay_triangles", None)
    if cdt is not None:
        return list(shapely.get_parts(cdt(poly)))
    tris = shapely.get_parts(shapely.delaunay_triangles(poly))
    return [t for t in tris if poly.contains(t.representative_point())]


def _prism(poly: Polygon, height_m: float, rgba: RGBA, alpha_scale: float) -> TriangleListPrimitive:
    """Walls and roof of ``poly`` extruded from the ground to ``height_m``."""
    pts: list[Point3] = []
    ring = list(poly.exterior.coords)
    for (ax, ay), (bx, by) in pairwise(ring):
        a0, b0 = Point3(x=ax, y=ay, z=0.0), Point3(x=bx, y=by, z=0.0)
        a1, b1 = Point3(x=ax, y=ay, z=height_m), Point3(x=bx, y=by, z=height_m)
        pts += [a0, b0, b1, a0, b1, a1]
    for tri in _triangulate(poly):
        pts += [Point3(x=x, y=y, z=height_m) for x, y in list(tri.exterior.coords)[:3]]
    return TriangleListPrimitive(pose=_pose(), points=pts, color=color(rgba, alpha_scale))


def scene_update(scenario: Scenario, log_time_ns: int, t_s: float, *,
                 target_states: Mapping[str, str], threat_states: Mapping[str, str]) -> SceneUpdate:
    """The whole battlefield at simulated time ``t_s``.

    Parameters
    ----------
    scenario : Scenario
        The world to draw (the current snapshot, pop-ups included).
    log_time_ns : int
        MCAP time of ``t_s``; every entity carries it as its timestamp.
    t_s : float
        Simulated time; objects with ``appears_s > t_s`` are drawn faint.
    target_states, threat_states : mapping of str to str
        State per id; a target without one is ``unclassified`` (``popup-pending`` before it
        appears), a threat ``active`` (``inactive`` before it appears). Unknown states get
        :data:`NEUTRAL`.
    """
    ts = timestamp(log_time_ns)
    marker, height = _sizes(scenario)
    bf = scenario.battlefield
    corners = [(bf.xmin_m, bf.ymin_m), (bf.xmax_m, bf.ymin_m), (bf.xmax_m, bf.ymax_m),
               (bf.xmin_m, bf.ymax_m)]
    entities = [_entity("battlefield", ts, metadata=_meta(scenario=scenario.name),
                        lines=[_line(corners, 0.0, FIELD_COLOR, kind=LinePrimitiveLineType.LineLoop)],
                        texts=[_text(scenario.name, bf.xmin_m, bf.ymin_m, 0.0, FIELD_COLOR)])]

    for z in scenario.nfz:
        fade = PENDING_ALPHA if z.appears_s > t_s else 1.0
        ring = list(z.geometry().exterior.coords)
        prims: dict[str, Any] = {
            "lines": [_line(ring, 0.0, NFZ_EDGE, alpha_scale=fade),
                      _line(ring, scenario.altitude_m, NFZ_EDGE, alpha_scale=fade)],
        }
        if isinstance(z, CircleZone):
            cx, cy = z.center_m
            d = 2.0 * z.radius_m
            prims["cylinders"] = [CylinderPrimitive(pose=_pose(cx, cy, 0.5 * height),
                                                    size=Vector3(x=d, y=d, z=height),
                                                    bottom_scale=1.0, top_scale=1.0,
                                                    color=color(NFZ_COLOR, fade))]
        else:
            prims["triangles"] = [_prism(z.geometry(), height, NFZ_COLOR, fade)]
        sx, sy = z.site_m
        prims["texts"] = [_text(z.id, sx, sy, height, NFZ_EDGE)]
        entities.append(_entity(f"nfz:{z.id}", ts, metadata=_meta(appears_s=z.appears_s), **prims))

    for th in scenario.threats:
        state = threat_states.get(th.id, "inactive" if th.appears_s > t_s else "active")
        rgba = THREAT_COLORS.get(state, NEUTRAL)
        opaque = (rgba[0], rgba[1], rgba[2], 1.0)
        x, y = th.position_m
        d = 2.0 * th.range_m
        ring = list(th.geometry().exterior.coords)
        entities.append(_entity(
            f"threat:{th.id}", ts, metadata=_meta(state=state, pok=th.pok, range_m=th.range_m,
                                                  type=th.type or ""),
            cylinders=[CylinderPrimitive(pose=_pose(x, y, 0.5 * height), size=Vector3(x=d, y=d, z=height),
                                         bottom_scale=1.0, top_scale=1.0, color=color(rgba))],
            lines=[_line(ring, scenario.altitude_m, opaque)],
            texts=[_text(f"{th.id} ({state}, pok {th.pok:g})", x, y, height, opaque)]))

    for tg in scenario.targets:
        state = target_states.get(tg.id, "popup-pending" if tg.appears_s > t_s else "unclassified")
        rgba = TARGET_COLORS.get(state, NEUTRAL)
        x, y = tg.position_m
        entities.append(_entity(
            f"target:{tg.id}", ts, metadata=_meta(state=state, value=tg.value, appears_s=tg.appears_s),
            spheres=[SpherePrimitive(pose=_pose(x, y, 0.5 * marker),
                                     size=Vector3(x=marker, y=marker, z=marker), color=color(rgba))],
            texts=[_text(f"{tg.id} ({state})", x, y, 1.5 * marker, (rgba[0], rgba[1], rgba[2], 1.0))]))
    return SceneUpdate(deletions=_delete_all(ts), entities=entities)


def uavs_update(scenario: Scenario, log_time_ns: int, colors: Mapping[str, RGBA]) -> SceneUpdate:
    """One arrow per UAV in its own frame (``frame_id`` = the UAV id), so it moves with /tf.

    The arrow points along the frame's +x, the UAV's nose (see :mod:`cosim.record.frames`).
    """
    ts = timestamp(log_time_ns)
    marker, _ = _sizes(scenario)
    length = 2.5 * marker
    entities = []
    for u in scenario.uavs:
        rgba = colors.get(u.id, NEUTRAL)
        arrow = ArrowPrimitive(pose=_pose(-0.5 * length, 0.0, 0.0), shaft_length=0.65 * length,
                               shaft_diameter=0.25 * marker, head_length=0.35 * length,
                               head_diameter=0.7 * marker, color=color(rgba))
        wings = _line([(0.0, -0.6 * length), (0.0, 0.6 * length)], 0.0, rgba, thickness_px=3.0)
        entities.append(_entity(f"uav:{u.id}", ts, frame_id=u.id, frame_locked=True,
                                arrows=[arrow], lines=[wings],
                                texts=[_text(u.id, 0.0, 0.0, 1.2 * marker, rgba)]))
    return SceneUpdate(deletions=_delete_all(ts), entities=entities)


def plan_update(plan: Plan, log_time_ns: int, altitude_m: float,
                colors: Mapping[str, RGBA]) -> SceneUpdate:
    """Every UAV's planned path and what the planner shows of its work.

    ``plan.details`` is read defensively: each of ``roadmap`` (decoupled), ``candidates``,
    ``steps`` (combined: per-UAV time-step points) and ``zones_used`` (combined's rectangles)
    is drawn when present in a shape this module recognises, and left out otherwise; the
    plan's own paths are always drawn.
    """
    ts = timestamp(log_time_ns)
    meta_plan = _meta(planner=plan.planner, status=plan.status, cost_m=f"{plan.cost_m:.3f}")
    entities = []
    for i, (uid, up) in enumerate(plan.uavs.items()):
        rgba = colors.get(uid, UAV_PALETTE[i % len(UAV_PALETTE)])
        lines = []
        pts = path_points(up.path)
        if pts is not None and len(pts) >= 1:
            lines.append(_line(pts, altitude_m, rgba, thickness_px=3.0))
        if up.return_path is not None:
            rp = path_points(up.return_path)
            if rp is not None and len(rp) >= 2:
                lines.append(_line(rp, altitude_m, rgba, thickness_px=2.0, alpha_scale=0.45))
        entities.append(_entity(f"path:{uid}", ts, lines=lines, metadata=meta_plan + _meta(
            uav=uid, targets=",".join(up.targets), length_m=f"{up.length_m:.3f}")))

    details = plan.details if isinstance(plan.details, Mapping) else {}
    roadmap = details.get("roadmap")
    free, blocked = roadmap_segments(roadmap)
    lines = [_line([p for seg in segs for p in seg], 0.0, rgba, kind=LinePrimitiveLineType.LineList,
                   thickness_px=1.0) for segs, rgba in ((free, ROADMAP_COLOR), (blocked, BLOCKED_COLOR)) if segs]
    if lines:
        entities.append(_entity("roadmap", ts, lines=lines, metadata=_meta(
            edges=len(free) + len(blocked), blocked=len(blocked))))
    inflated = rings(roadmap.get("inflated_zones")) if isinstance(roadmap, Mapping) else []
    if inflated:
        entities.append(_entity("inflated_zones", ts, lines=[
            _line(r, 0.0, NFZ_EDGE, kind=LinePrimitiveLineType.LineLoop, thickness_px=1.0, alpha_scale=0.5)
            for r in inflated]))
    candidates = candidate_lines(details.get("candidates"))
    if candidates:
        entities.append(_entity("candidates", ts, lines=[
            _line(c, 0.5 * altitude_m, CANDIDATE_COLOR, thickness_px=1.0) for c in candidates]))
    for uid, pts in step_points(details.get("steps"), list(plan.uavs)).items():
        rgba = colors.get(uid, NEUTRAL)
        d = 0.6
        entities.append(_entity(f"steps:{uid}", ts, spheres=[
            SpherePrimitive(pose=_pose(float(x), float(y), altitude_m), size=Vector3(x=d, y=d, z=d),
                            color=color(rgba)) for x, y in pts]))
    rects = rings(details.get("zones_used"))
    if rects:
        entities.append(_entity("zones_used", ts, lines=[
            _line(r, 0.5 * altitude_m, ZONES_USED_COLOR, kind=LinePrimitiveLineType.LineLoop)
            for r in rects]))
    return SceneUpdate(deletions=_delete_all(ts), entities=entities)
