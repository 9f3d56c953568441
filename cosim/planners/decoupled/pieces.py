"""The lines and arcs of many paths as arrays, and the zones they come within.

A filleted path is lines and circular arcs, so its distance to a circle's centre is exact in
closed form: a line's with numpy (shapely within :data:`.obstacles.SEGMENT_AMBIGUITY_M` of the
radius, :meth:`.obstacles.ZoneSet.segment_circle_pairs`), an arc's from its own circle
(:meth:`.obstacles.ZoneSet.arc_circle_pairs`). No arc is sampled for the circles, so the test
is exact where a chord test was off by up to a chord's sagitta (0.25 m chords on a 30 m
turn: 0.26 mm, inside the true zones' guard). Polygons have no such form: they are tested
with shapely against the lines the caller samples.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from cosim.planners.decoupled.obstacles import SEGMENT_CHUNK, ZoneSet
from cosim.planners.path import Arc, Line, Segment


@dataclass(frozen=True)
class Pieces:
    """The segments of ``n`` geometries (each a sequence of lines and arcs), as arrays.

    Attributes
    ----------
    n : int
        How many geometries.
    line_a_m, line_b_m : ndarray, shape (L, 2)
        Each line's start and end, metres.
    line_of : ndarray of int, shape (L,)
        The geometry each line belongs to.
    arc_centre_m : ndarray, shape (A, 2)
    arc_radius_m, arc_start_rad, arc_sweep_rad : ndarray, shape (A,)
        Each arc as in :class:`cosim.planners.path.Arc` (metres, radians, signed sweep).
    arc_of : ndarray of int, shape (A,)
        The geometry each arc belongs to.
    """

    n: int
    line_a_m: np.ndarray
    line_b_m: np.ndarray
    line_of: np.ndarray
    arc_centre_m: np.ndarray
    arc_radius_m: np.ndarray
    arc_start_rad: np.ndarray
    arc_sweep_rad: np.ndarray
    arc_of: np.ndarray


def pieces_of(geoms: Sequence[Sequence[Segment]]) -> Pieces:
    """The lines and arcs of each geometry (a path's segments, or a single arc)."""
    lines: list[tuple[float, float, float, float]] = []
    line_of: list[int] = []
    arcs: list[tuple[float, float, float, float, float]] = []
    arc_of: list[int] = []
    for g, segs in enumerate(geoms):
        for s in segs:
            if isinstance(s, Line):
                lines.append((*s.start_m, *s.end_m))
                line_of.append(g)
            else:
                arcs.append((*s.center_m, s.radius_m, s.start_angle_rad, s.sweep_rad))
                arc_of.append(g)
    ln = np.array(lines, dtype=float).reshape(-1, 4)
    ar = np.array(arcs, dtype=float).reshape(-1, 5)
    return Pieces(len(geoms), ln[:, :2], ln[:, 2:], np.array(line_of, dtype=int),
                  ar[:, :2], ar[:, 2], ar[:, 3], ar[:, 4], np.array(arc_of, dtype=int))


def concat_pieces(parts: Sequence[Pieces], n: int) -> Pieces:
    """The pieces of ``parts`` together, as ``n`` geometries (their owner indices kept)."""
    return Pieces(n, *(np.concatenate([getattr(p, f) for p in parts]) for f in (
        "line_a_m", "line_b_m", "line_of", "arc_centre_m", "arc_radius_m", "arc_start_rad", "arc_sweep_rad", "arc_of")))


def zone_hits(zs: ZoneSet, pc: Pieces, polygon_lines: Callable[[], np.ndarray] | None = None
              ) -> tuple[np.ndarray, np.ndarray]:
    """Distinct (geometry, owner) pairs, sorted, where a geometry touches a member of ``zs``
    (comes within a circle's radius, intersects a polygon).

    ``polygon_lines`` gives the geometries as shapely lines (arcs sampled), called only when
    ``zs`` has polygons.
    """
    geo = [np.zeros(0, dtype=int)]
    own = [np.zeros(0, dtype=int)]
    if len(zs.radii_m):
        # In chunks: the candidate pairs of a whole batch would set the plan's peak memory.
        for at in range(0, len(pc.line_of), SEGMENT_CHUNK):
            part = slice(at, at + SEGMENT_CHUNK)
            gi, ci = zs.segment_circle_pairs(pc.line_a_m[part], pc.line_b_m[part], zs.radii_m)
            geo.append(pc.line_of[part][gi])
            own.append(zs.circle_owner[ci])
        for at in range(0, len(pc.arc_of), SEGMENT_CHUNK):
            part = slice(at, at + SEGMENT_CHUNK)
            gi, ci = zs.arc_circle_pairs(pc.arc_centre_m[part], pc.arc_radius_m[part], pc.arc_start_rad[part],
                                         pc.arc_sweep_rad[part], zs.radii_m)
            geo.append(pc.arc_of[part][gi])
            own.append(zs.circle_owner[ci])
    if len(zs.polygons) and polygon_lines is not None and pc.n:
        gp, pi = zs.polygon_pairs(polygon_lines())
        geo.append(gp)
        own.append(zs.poly_owner[pi])
    g, o = np.concatenate(geo), np.concatenate(own)
    if not len(g):
        return g, o
    # Owners may be negative (the threats of the line-of-sight set): offset before combining.
    lo = int(o.min())
    width = int(o.max()) - lo + 1
    key = np.unique(g * width + (o - lo))
    return key // width, key % width + lo


def touched(zs: ZoneSet, pc: Pieces, polygon_lines: Callable[[], np.ndarray] | None = None) -> np.ndarray:
    """Boolean per geometry: does it touch any member of ``zs`` (:func:`zone_hits`)?"""
    out = np.zeros(pc.n, dtype=bool)
    out[zone_hits(zs, pc, polygon_lines)[0]] = True
    return out


def arcs_pieces(arcs: Sequence[Arc]) -> Pieces:
    """Each arc as a geometry of its own."""
    return pieces_of([(a,) for a in arcs])
