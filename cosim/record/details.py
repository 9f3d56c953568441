"""Defensive readers of ``plan.details``: the shapes a planner shows of its work, as points.

A plan's ``details`` are the planner's own (their keys are optional and still evolving), so
each reader accepts the several forms a planner may give (Paths, point arrays, shapely
geometry, mappings and lists of them) and returns finite 2-D points, or nothing, never
raising: what it does not recognise is left out of the drawing
(:func:`cosim.record.scene.plan_update`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from itertools import pairwise
from typing import Any

import numpy as np
import shapely
from shapely.geometry.base import BaseGeometry

from cosim.planners.path import Path

#: How deep the readers look into nested mappings and lists (details are shallow; a
#: self-referencing one must not recurse without end).
_MAX_DEPTH = 4


def path_points(path: Any) -> np.ndarray | None:
    """A path's points, (N, 2) m: a :class:`~cosim.planners.path.Path` sampled at most 0.5 m
    apart along its arcs (its lines by their ends), else ``path`` read as points; ``None`` for an
    empty Path or anything that is not points."""
    if isinstance(path, Path):
        if not path.segments:
            return None
        return path.sample(line_step_m=None, arc_step_m=0.5)
    return _points(path)


def _points(obj: Any) -> np.ndarray | None:
    """``obj`` as an (N, 2) float array of finite points, or ``None`` if it is not one."""
    if isinstance(obj, Path):
        return path_points(obj)
    if isinstance(obj, BaseGeometry):
        obj = obj.exterior.coords if hasattr(obj, "exterior") else getattr(obj, "coords", None)
        if obj is None:
            return None
    if isinstance(obj, (str, bytes, Mapping)) or obj is None:
        return None
    try:
        arr = np.asarray(obj, dtype=float)
    except (TypeError, ValueError):
        return None
    if arr.ndim != 2 or arr.shape[0] == 0 or arr.shape[1] not in (2, 3):
        return None
    arr = arr[:, :2]
    return arr if np.isfinite(arr).all() else None


def _polylines(obj: Any, depth: int = 0) -> list[np.ndarray]:
    """Every polyline found in ``obj``: Paths, point arrays, or mappings/lists of them."""
    if obj is None or depth > _MAX_DEPTH:
        return []
    inner = getattr(obj, "path", None)
    if isinstance(inner, Path):  # e.g. a candidate record holding its path
        obj = inner
    pts = _points(obj)
    if pts is not None:
        return [pts] if len(pts) >= 2 else []
    if isinstance(obj, Mapping):
        items: Iterable[Any] = obj.values()
    elif isinstance(obj, (list, tuple)):
        items = obj
    else:
        return []
    return [p for item in items for p in _polylines(item, depth + 1)]


Segment = tuple[tuple[float, float], tuple[float, float]]


def _indexed_segments(e: np.ndarray, verts: Any, flags: Any) -> tuple[list[Segment], list[Segment]]:
    """(free, blocked) edges given as vertex index pairs, with an optional flag per edge."""
    v = _points(verts)
    if v is None:
        return [], []
    blocked_flags = (list(flags) if isinstance(flags, (list, tuple, np.ndarray))
                     and len(flags) == len(e) else [False] * len(e))
    free: list[Segment] = []
    blocked: list[Segment] = []
    for (a, b), is_blocked in zip(e, blocked_flags, strict=True):  # equal by construction
        if 0 <= a < len(v) and 0 <= b < len(v):
            seg = ((float(v[a][0]), float(v[a][1])), (float(v[b][0]), float(v[b][1])))
            flag = bool(is_blocked) if isinstance(is_blocked, (bool, np.bool_)) else False
            (blocked if flag else free).append(seg)
    return free, blocked


def roadmap_segments(obj: Any) -> tuple[list[Segment], list[Segment]]:
    """(free, blocked) edges of a roadmap.

    Given as ``vertices`` + ``edges`` (index pairs; an index out of range, e.g. Voronoi's -1
    for an infinite ridge, drops that edge) with an optional ``edge_blocked`` flag per edge,
    as ``edges`` of point pairs, or as polylines.
    """
    if obj is None:
        return [], []
    verts = edges = flags = None
    if isinstance(obj, Mapping):
        verts, edges, flags = obj.get("vertices"), obj.get("edges"), obj.get("edge_blocked")
    if edges is not None:
        try:
            e = np.asarray(edges)
        except (TypeError, ValueError):
            e = None
        if e is not None and e.ndim == 2 and e.shape[1] == 2 and e.size and np.issubdtype(e.dtype, np.integer):
            return _indexed_segments(e, verts, flags)
        if e is not None and e.ndim == 3 and e.shape[1] == 2 and e.shape[2] >= 2:
            e = e.astype(float)
            return [((float(a[0]), float(a[1])), (float(b[0]), float(b[1])))
                    for a, b in e if np.isfinite(a[:2]).all() and np.isfinite(b[:2]).all()], []
        obj = edges
    segs: list[Segment] = []
    for line in _polylines(obj):
        segs += [((float(a[0]), float(a[1])), (float(b[0]), float(b[1]))) for a, b in pairwise(line)]
    return segs, []


#: Keys of a candidate record holding its path, the one to draw first: the decoupled planner
#: keeps each candidate's Dijkstra path, its shortened and its filleted version.
_CANDIDATE_KEYS = ("filleted", "path", "waypoints", "shortened", "raw")


def candidate_lines(obj: Any) -> list[np.ndarray]:
    """One polyline per candidate path: records as mappings (see :data:`_CANDIDATE_KEYS`),
    or Paths / point arrays / mappings and lists of them."""
    if isinstance(obj, (list, tuple)) and obj and all(isinstance(c, Mapping) for c in obj):
        out = []
        for c in obj:
            key = next((k for k in _CANDIDATE_KEYS if c.get(k) is not None), None)
            lines = _polylines(c[key]) if key else _polylines(c)
            out += lines[:1] if key else lines
        return out
    return _polylines(obj)


def step_points(obj: Any, uav_ids: list[str]) -> dict[str, np.ndarray]:
    """Per-UAV time-step points: a mapping by UAV id, or a sequence in the plan's UAV order."""
    out: dict[str, np.ndarray] = {}
    if obj is None:
        return out
    if isinstance(obj, Mapping):
        pairs: Iterable[tuple[Any, Any]] = obj.items()
    else:
        try:
            seq = list(obj)
        except TypeError:
            return out
        pairs = zip(uav_ids, seq, strict=False)  # a list of steps may cover only the first UAVs
    for uid, val in pairs:
        pts = _points(val)
        if pts is not None:
            out[str(uid)] = pts
    return out


def rings(obj: Any, depth: int = 0) -> list[np.ndarray]:
    """Closed outlines: shapely polygons, (xmin, ymin, xmax, ymax) boxes, dicts, point rings."""
    if obj is None or depth > _MAX_DEPTH:
        return []
    if isinstance(obj, BaseGeometry):
        return [np.asarray(g.exterior.coords)[:, :2] for g in shapely.get_parts(obj)
                if hasattr(g, "exterior")]
    if isinstance(obj, Mapping):
        box = _box_from_mapping(obj)
        if box is not None:
            return [box]
        return [r for v in obj.values() for r in rings(v, depth + 1)]
    if isinstance(obj, (str, bytes)):
        return []
    try:
        arr = np.asarray(obj, dtype=float)
    except (TypeError, ValueError):
        arr = None
    if arr is not None and arr.ndim == 1 and arr.shape == (4,) and np.isfinite(arr).all():
        x0, y0, x1, y1 = arr
        return [np.array([(x0, y0), (x1, y0), (x1, y1), (x0, y1)])]
    if arr is not None and arr.ndim == 2 and arr.shape[1] in (2, 3) and arr.shape[0] >= 3:
        return [arr[:, :2]] if np.isfinite(arr).all() else []
    if isinstance(obj, (list, tuple)) or (arr is not None and arr.ndim >= 2):
        return [r for v in obj for r in rings(v, depth + 1)]
    return []


def _box_from_mapping(m: Mapping[str, Any]) -> np.ndarray | None:
    vals: dict[str, float] = {}
    for key in ("xmin", "ymin", "xmax", "ymax"):
        for k in (key, f"{key}_m"):
            v = m.get(k)
            if isinstance(v, (int, float)) and math.isfinite(v):
                vals[key] = float(v)
                break
        else:
            return None
    x0, y0, x1, y1 = vals["xmin"], vals["ymin"], vals["xmax"], vals["ymax"]
    return np.array([(x0, y0), (x1, y0), (x1, y1), (x0, y1)])
