"""What the decoupled planner must avoid: no-fly zones and threat ranges, tested with shapely.

Three sets are kept: the inflated zones (the safety margin every roadmap edge and
line-of-sight shortcut must clear), the true zones (what a fillet arc must never enter) and
the inflated threat ranges (a cost, Eq. 3, but blocking for line of sight as in the thesis).
Circles are tested exactly, as the thesis does (``PC < radius``): a shapely distance from the
geometry to the centre (numpy's for a segment clearly in or out), the candidate centres
those within each geometry's bounding box grown by the radius (numpy comparisons); polygons
with an STRtree ``intersects`` query.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely import STRtree
from shapely.geometry import Point

from cosim.scenario.model import CIRCLE_QUAD_SEGS, CircleZone, Scenario, Threat, Zone

__all__ = ["Obstacles", "ZoneSet", "build_obstacles", "known_objects", "lines_of", "threat_penalty", "zone_geometry"]

#: Growth of the true zones for the fillet check (relative, plus absolute metres), covering
#: the chords of sampled arcs and rounding.
TRUE_ZONE_GUARD = 1e-3
TRUE_ZONE_GUARD_M = 2e-3
#: A segment's numpy distance this close to a circle's radius goes to shapely's exact test, metres.
SEGMENT_AMBIGUITY_M = 1e-6
#: Segments tested together by :meth:`ZoneSet.blocked`. Their candidate pairs (a long
#: segment's box takes in tens of circles, and each pair gets ten float temporaries) set a
#: swarm plan's peak memory: 4096 took 114 MB at 100 x 100 x 30 zones, 1024 takes 107 MB.
SEGMENT_CHUNK = 1024
#: (geometry, circle) pairs compared at once by :meth:`ZoneSet._box_pairs`.
PAIR_CHUNK = 1 << 16


@dataclass(frozen=True)
class ZoneSet:
    """Circles and polygons to test geometries against, each mapped to an owner index.

    Attributes
    ----------
    circle_owner : ndarray of int
        Owner (zone or threat index) of each circle.
    centres_m : ndarray, shape (C, 2)
    radii_m : ndarray, shape (C,)
    poly_owner : ndarray of int
    polygons : ndarray of shapely Polygon
    """

    circle_owner: np.ndarray
    centres_m: np.ndarray
    radii_m: np.ndarray
    poly_owner: np.ndarray
    polygons: np.ndarray
    _cache: dict = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self) -> None:
        for p in self.polygons:
            shapely.prepare(p)

    def _tree(self) -> STRtree:
        """The polygons' tree, built on first use."""
        if "p" not in self._cache:
            self._cache["p"] = STRtree(self.polygons)
        return self._cache["p"]

    @property
    def points(self) -> np.ndarray:
        """The circle centres as shapely points, made on first use."""
        if "points" not in self._cache:
            self._cache["points"] = (shapely.points(self.centres_m) if len(self.centres_m)
                                     else np.array([], dtype=object))
        return self._cache["points"]

    @property
    def empty(self) -> bool:
        return len(self.radii_m) == 0 and len(self.polygons) == 0

    def circle_pairs(self, geoms: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(geometry, circle) index pairs where a geometry comes within a circle's radius
        (``radii`` of shape (C,), or (G, C) for a radius per geometry and circle).

        Candidates from :meth:`_box_pairs`; the exact ``shapely.dwithin`` test keeps those
        within each pair's own radius.
        """
        if not len(self.radii_m) or not len(geoms) or radii.max() <= 0:
            return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
        gi, ci, rad = self._box_pairs(shapely.bounds(geoms), radii)
        keep = shapely.dwithin(geoms[gi], self.points[ci], rad)
        return gi[keep], ci[keep]

    def _box_pairs(self, bounds: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(geometry, circle) candidate pairs and their radii: the centres inside each
        geometry's bounding box (``bounds``: xmin, ymin, xmax, ymax) grown by the pair's radius.

        Every circle the geometry comes within is among them. Four numpy comparisons per
        pair, geometries in chunks of :data:`PAIR_CHUNK` pairs: an STRtree envelope query
        cost more than this (building the query boxes alone was 14 % of a swarm plan) with the
        few tens of circles a snapshot has.
        """
        c = self.centres_m
        rows = max(1, PAIR_CHUNK // max(len(c), 1))
        gis, cis, rads = [], [], []
        for at in range(0, len(bounds), rows):
            bd = bounds[at:at + rows]
            rad = radii[None, :] if radii.ndim == 1 else radii[at:at + rows]
            near = ((c[None, :, 0] >= bd[:, 0:1] - rad) & (c[None, :, 0] <= bd[:, 2:3] + rad)
                    & (c[None, :, 1] >= bd[:, 1:2] - rad) & (c[None, :, 1] <= bd[:, 3:4] + rad))
            gi, ci = np.nonzero(near)
            gis.append(gi + at)
            cis.append(ci)
            rads.append(_pick(radii, gi + at, ci))
        if not gis:
            return np.zeros(0, dtype=int), np.zeros(0, dtype=int), np.zeros(0)
        return np.concatenate(gis), np.concatenate(cis), np.concatenate(rads)

    def segment_circle_pairs(self, a: np.ndarray, b: np.ndarray, radii: np.ndarray
                             ) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`circle_pairs` of the segments ``a[i]``-``b[i]`` without making lines for
        the clear cases: numpy's distance from each candidate centre to its segment decides
        the pairs more than :data:`SEGMENT_AMBIGUITY_M` from the radius (float error is
        about 1e-12 m at these coordinates), ``shapely.dwithin`` the rest, so the pairs are
        those of the exact test."""
        if not len(self.radii_m) or not len(a) or radii.max() <= 0:
            return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
        gi, ci, rad = self._box_pairs(np.hstack([np.minimum(a, b), np.maximum(a, b)]), radii)
        dist = _segment_distance(a, b, self.centres_m[ci], gi)
        keep = dist < rad - SEGMENT_AMBIGUITY_M
        unsure = np.flatnonzero(np.abs(dist - rad) <= SEGMENT_AMBIGUITY_M)
        if len(unsure):
            lines = shapely.linestrings(np.stack([a[gi[unsure]], b[gi[unsure]]], axis=1))
            keep[unsure] = shapely.dwithin(lines, self.points[ci[unsure]], rad[unsure])
        return gi[keep], ci[keep]

    def arc_circle_pairs(self, centre_m: np.ndarray, radius_m: np.ndarray, start_rad: np.ndarray,
                         sweep_rad: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(arc, circle) index pairs where arc ``i`` (centre, radius, start angle and signed
        sweep as in :class:`cosim.planners.path.Arc`) comes within a circle's radius
        (``radii`` as for :meth:`circle_pairs`).

        Exact in closed form (:func:`_arc_distance`), not a sampled arc: the candidates are
        the centres within the bounding box of the arc's whole circle grown by the radius
        (which holds the arc's)."""
        if not len(self.radii_m) or not len(centre_m) or radii.max() <= 0:
            return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
        reach = np.asarray(radius_m, dtype=float)[:, None]
        gi, ci, rad = self._box_pairs(np.hstack([centre_m - reach, centre_m + reach]), radii)
        dist = _arc_distance(centre_m[gi], radius_m[gi], start_rad[gi], sweep_rad[gi], self.centres_m[ci])
        keep = dist <= rad
        return gi[keep], ci[keep]

    def triangle_circle_pairs(self, a: np.ndarray, v: np.ndarray, b: np.ndarray, radii: np.ndarray
                              ) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`circle_pairs` of the triangles ``a[i]``-``v[i]``-``b[i]``, decided like
        :meth:`segment_circle_pairs`: numpy's distance from each candidate centre to its
        triangle (zero inside, else to the nearest side) where it is more than
        :data:`SEGMENT_AMBIGUITY_M` from the radius, ``shapely.dwithin`` the rest."""
        if not len(self.radii_m) or not len(a) or radii.max() <= 0:
            return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
        pts = np.stack([a, v, b], axis=1)
        gi, ci, rad = self._box_pairs(np.hstack([pts.min(axis=1), pts.max(axis=1)]), radii)
        c = self.centres_m[ci]
        pa, pv, pb = a[gi], v[gi], b[gi]
        dist = np.minimum(np.minimum(_segment_distance(pa, pv, c), _segment_distance(pv, pb, c)),
                          _segment_distance(pb, pa, c))
        # Inside: on the same side of all three sides (either orientation).
        s1, s2, s3 = _cross(pa, pv, c), _cross(pv, pb, c), _cross(pb, pa, c)
        inside = ((s1 >= 0) & (s2 >= 0) & (s3 >= 0)) | ((s1 <= 0) & (s2 <= 0) & (s3 <= 0))
        dist[inside] = 0.0
        keep = dist < rad - SEGMENT_AMBIGUITY_M
        unsure = np.flatnonzero(np.abs(dist - rad) <= SEGMENT_AMBIGUITY_M)
        if len(unsure):
            tri = shapely.polygons(np.stack([pa[unsure], pv[unsure], pb[unsure], pa[unsure]], axis=1))
            keep[unsure] = shapely.dwithin(tri, self.points[ci[unsure]], rad[unsure])
        return gi[keep], ci[keep]

    def polygon_pairs(self, geoms: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(geometry, polygon) index pairs that intersect."""
        if not len(self.polygons) or not len(geoms):
            return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
        gi, pi = self._tree().query(geoms, predicate="intersects")
        return gi, pi

    def _radii(self, radii_m: np.ndarray | None) -> np.ndarray:
        """Radii as given: shape (C,) for all geometries, or (G, C)."""
        return self.radii_m if radii_m is None else np.asarray(radii_m, dtype=float)

    def hits(self, geoms: np.ndarray, radii_m: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Pairs (geometry index, owner index) where a geometry touches a circle or polygon.

        ``radii_m`` replaces the circles' radii for this test (line of sight with shrunk
        threat ranges): shape (C,), or (G, C) for a radius per geometry and circle.
        """
        geoms = np.asarray(geoms, dtype=object).reshape(-1)
        gc, ci = self.circle_pairs(geoms, self._radii(radii_m))
        gp, pi = self.polygon_pairs(geoms)
        return (np.concatenate([gc, gp]).astype(int),
                np.concatenate([self.circle_owner[ci], self.poly_owner[pi]]).astype(int))

    def touched(self, geoms: np.ndarray, radii_m: np.ndarray | None = None) -> np.ndarray:
        """Boolean per geometry: does it touch any member?"""
        geoms = np.asarray(geoms, dtype=object).reshape(-1)
        out = np.zeros(len(geoms), dtype=bool)
        gi, _ = self.hits(geoms, radii_m)
        out[gi] = True
        return out

    def blocked(self, a_m: np.ndarray, b_m: np.ndarray, radii_m: np.ndarray | None = None,
                rows: np.ndarray | None = None) -> np.ndarray:
        """Boolean per segment ``a_m[i]``-``b_m[i]``: does it touch any member?

        ``radii_m`` as for :meth:`hits`; with ``rows``, segment ``i`` takes the radii of row
        ``rows[i]`` of a (R, C) ``radii_m`` (no radius row per segment is made for the whole
        batch).
        """
        return self.blocked_pairs(a_m, b_m, radii_m, rows)[0]

    def blocked_pairs(self, a_m: np.ndarray, b_m: np.ndarray, radii_m: np.ndarray | None = None,
                      rows: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`blocked`, and the (segment, circle) index pairs where a segment comes
        within a circle (:meth:`segment_circle_pairs`)."""
        a = np.asarray(a_m, dtype=float).reshape(-1, 2)
        b = np.asarray(b_m, dtype=float).reshape(-1, 2)
        out = np.zeros(len(a), dtype=bool)
        seg, circ = [np.zeros(0, dtype=int)], [np.zeros(0, dtype=int)]
        if len(a) == 0 or self.empty:
            return out, seg[0], circ[0]
        radii = self._radii(radii_m)
        # In chunks: the candidate pairs of a whole batch (tens per segment) would set the
        # plan's peak memory.
        for at in range(0, len(a), SEGMENT_CHUNK):
            part = slice(at, at + SEGMENT_CHUNK)
            if radii.ndim == 1:
                rad = radii
            else:
                rad = radii[part] if rows is None else radii[rows[part]]
            gi, ci = self.segment_circle_pairs(a[part], b[part], rad)
            out[at + gi] = True
            seg.append(at + gi)
            circ.append(ci)
        if len(self.polygons):
            gp, _ = self.polygon_pairs(shapely.linestrings(np.stack([a, b], axis=1)))
            out[gp] = True
        return out, np.concatenate(seg), np.concatenate(circ)


def _segment_distance(a: np.ndarray, b: np.ndarray, c: np.ndarray, seg: np.ndarray | None = None) -> np.ndarray:
    """Distance from each point ``c[i]`` to the segment ``a[j]``-``b[j]``, ``j = seg[i]`` (by
    default ``i``), metres. Each segment's own terms (its direction and squared length)
    are computed once and taken per point."""
    dx, dy = b[:, 0] - a[:, 0], b[:, 1] - a[:, 1]
    L2 = dx * dx + dy * dy
    L2 = np.where(L2 > 0, L2, 1.0)
    ax, ay = a[:, 0], a[:, 1]
    if seg is not None:
        dx, dy, L2, ax, ay = dx[seg], dy[seg], L2[seg], ax[seg], ay[seg]
    wx, wy = c[:, 0] - ax, c[:, 1] - ay
    t = (wx * dx + wy * dy) / L2
    np.clip(t, 0.0, 1.0, out=t)
    wx -= t * dx
    wy -= t * dy
    return np.sqrt(wx * wx + wy * wy)


def _arc_distance(o: np.ndarray, r: np.ndarray, start: np.ndarray, sweep: np.ndarray, c: np.ndarray
                  ) -> np.ndarray:
    """Distance from each point ``c[i]`` to the arc of centre ``o[i]``, radius ``r[i]``, start
    angle ``start[i]`` and signed sweep ``sweep[i]`` (radians), metres.

    The circle's point nearest ``c`` is the one in the direction of ``c`` from the centre, at
    ``|d - r|`` (``d`` the distance of ``c`` from the centre; every point when ``d = 0``), and the
    distance to the circle's points grows with their angle from that direction: so the
    nearest point of the arc is that one when its direction lies within the sweep, else the
    nearer end.
    """
    wx, wy = c[:, 0] - o[:, 0], c[:, 1] - o[:, 1]
    d = np.hypot(wx, wy)
    turn = np.where(sweep >= 0, 1.0, -1.0)
    within = np.mod((np.arctan2(wy, wx) - start) * turn, 2 * np.pi) <= np.abs(sweep)
    end = start + sweep
    d0 = np.hypot(wx - r * np.cos(start), wy - r * np.sin(start))
    d1 = np.hypot(wx - r * np.cos(end), wy - r * np.sin(end))
    return np.where(within | (d == 0), np.abs(d - r), np.minimum(d0, d1))


def _cross(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """z of (b - a) x (c - a) per row: which side of the line a-b each c lies on."""
    return (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])


def _pick(radii: np.ndarray, g: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Radius of circle ``c`` for geometry ``g`` (radii of shape (C,) or (G, C))."""
    return radii[c] if radii.ndim == 1 else radii[g, c]


def _zone_sets(zones: tuple[Zone, ...], margins_m: list[float], true_margins_m: list[float]
               ) -> tuple[ZoneSet, ZoneSet]:
    """The zones grown by ``margins_m`` and by ``true_margins_m`` (metres, per zone); the two
    sets share their owner and centre arrays, which only the radii and polygons tell apart."""
    circles = [(k, z) for k, z in enumerate(zones) if isinstance(z, CircleZone)]
    polys = [k for k, z in enumerate(zones) if not isinstance(z, CircleZone)]
    owner, poly_owner = np.array([k for k, _ in circles], dtype=int), np.array(polys, dtype=int)
    centres = np.array([z.center_m for _, z in circles], dtype=np.float64).reshape(-1, 2)

    def grown(margins: list[float]) -> ZoneSet:
        radii = np.array([z.radius_m + margins[k] for k, z in circles], dtype=np.float64)
        return ZoneSet(owner, centres, radii,
                       poly_owner, np.array([zone_geometry(zones[k], margins[k]) for k in polys], dtype=object))

    return grown(margins_m), grown(true_margins_m)


@dataclass(frozen=True)
class Obstacles:
    """Obstacle geometry of one planning snapshot.

    Attributes
    ----------
    zone_ids : tuple of str
    inflated, true : ZoneSet
        The zones grown by the safety margin, and the true zones (grown by the guard only).
    margins_m : tuple of float
        Safety margin of each zone (metres): inflated = true zone grown by its margin.
    threat_ids : tuple of str
    threat_xy_m : ndarray, shape (T, 2)
    threat_range_m : ndarray, shape (T,)
        Inflated threat ranges, metres.
    threat_pok : ndarray, shape (T,)
    threats : ZoneSet
        The inflated threat ranges.
    los : ZoneSet
        Inflated zones and threat ranges together (line of sight); its circles are the
        circular zones first, then the threats (see :meth:`los_radii`).
    notes : tuple of str
        Margins that had to be reduced (a UAV or target inside a zone's margin).
    """

    zone_ids: tuple[str, ...]
    inflated: ZoneSet
    true: ZoneSet
    margins_m: tuple[float, ...]
    threat_ids: tuple[str, ...]
    threat_xy_m: np.ndarray
    threat_range_m: np.ndarray
    threat_pok: np.ndarray
    threats: ZoneSet
    los: ZoneSet
    notes: tuple[str, ...] = ()

    def los_radii(self, threat_ranges_m: np.ndarray) -> np.ndarray:
        """Circle radii of :attr:`los` with the given (possibly shrunk) threat ranges."""
        return np.concatenate([self.inflated.radii_m, np.asarray(threat_ranges_m, dtype=float)])


def zone_geometry(zone: Zone, margin_m: float) -> shapely.Polygon:
    """The zone grown by ``margin_m`` metres (a circle as a 128-gon, for drawing)."""
    if isinstance(zone, CircleZone):
        return Point(zone.center_m).buffer(zone.radius_m + margin_m, quad_segs=CIRCLE_QUAD_SEGS)
    poly = zone.polygon
    return poly if margin_m <= 0 else poly.buffer(margin_m, join_style="mitre")


def build_obstacles(zones: tuple[Zone, ...], threats: tuple[Threat, ...], inflate: float,
                    terminals_m: np.ndarray, terminal_names: list[str]) -> Obstacles:
    """Obstacles for one snapshot.

    Parameters
    ----------
    zones, threats
        The known no-fly zones and threats.
    inflate : float
        Factor on zone radii and threat ranges (the thesis: 1.15); a polygon grows by the
        same margin as the circle of equal area.
    terminals_m : ndarray, shape (K, 2)
        UAV starts, targets and the base: a zone's margin is reduced where one of them lies
        inside it (such a point could never be left or reached otherwise).
    terminal_names : list of str
        Names of the terminals, for the notes.
    """
    notes, margins = [], []
    pts = shapely.points(np.asarray(terminals_m, dtype=float).reshape(-1, 2))
    for z in zones:
        margin = (inflate - 1.0) * z.equivalent_radius_m
        if len(pts) and margin > 0:
            # Distance of each terminal from the zone's boundary (negative inside a circle).
            if isinstance(z, CircleZone):
                d = shapely.distance(Point(z.center_m), pts) - z.radius_m
            else:
                d = shapely.distance(zone_geometry(z, 0.0), pts)
            k = int(np.argmin(d))
            if d[k] < margin:
                margin = max(0.995 * float(d[k]), 0.0)
                notes.append(f"safety margin of {z.id} reduced to {margin:.2f} m: "
                             f"{terminal_names[k]} lies within the inflated zone")
        margins.append(margin)
    # The guard never exceeds the margin, so that no terminal lies inside a guarded true zone.
    guards = [TRUE_ZONE_GUARD * z.equivalent_radius_m + TRUE_ZONE_GUARD_M for z in zones]
    txy = np.array([t.position_m for t in threats], dtype=float).reshape(-1, 2)
    trange = np.array([t.range_m * inflate for t in threats], dtype=float)
    tset = ZoneSet(np.arange(len(threats)), txy, trange, np.zeros(0, dtype=int), np.array([], dtype=object))
    inflated, true = _zone_sets(zones, margins, [min(g, m) for g, m in zip(guards, margins, strict=True)])
    los = ZoneSet(np.concatenate([inflated.circle_owner, np.arange(-1, -1 - len(threats), -1)]),
                  np.concatenate([inflated.centres_m, txy]), np.concatenate([inflated.radii_m, trange]),
                  inflated.poly_owner, inflated.polygons)
    return Obstacles(
        zone_ids=tuple(z.id for z in zones),
        inflated=inflated,
        true=true,
        margins_m=tuple(margins),
        threat_ids=tuple(t.id for t in threats),
        threat_xy_m=txy,
        threat_range_m=trange,
        threat_pok=np.array([t.pok for t in threats], dtype=float),
        threats=tset,
        los=los,
        notes=tuple(notes),
    )


def lines_of(polylines_m: list[np.ndarray]) -> np.ndarray:
    """Each polyline (shape (n, 2), n >= 1) as a shapely line, in one call; a one-point
    polyline is a zero-length line at that point."""
    pts = [q if len(q) > 1 else np.vstack([q, q]) for q in (np.asarray(p, dtype=float).reshape(-1, 2)
                                                             for p in polylines_m)]
    if not pts:
        return np.array([], dtype=object)
    return shapely.linestrings(np.concatenate(pts), indices=np.repeat(np.arange(len(pts)), [len(q) for q in pts]))


def known_objects(scenario: Scenario, known_at_s: float) -> tuple[tuple[Zone, ...], tuple[Threat, ...]]:
    """Zones and threats known at ``known_at_s`` (pop-ups appear later)."""
    zones = tuple(z for z in scenario.nfz if z.appears_s <= known_at_s)
    threats = tuple(t for t in scenario.threats if t.appears_s <= known_at_s)
    return zones, threats


def threat_penalty(obst: Obstacles, geoms: np.ndarray, penalty: float) -> np.ndarray:
    """Eq. 3's penalty, ``penalty * POK`` per threat range each geometry touches."""
    geoms = np.asarray(geoms, dtype=object).reshape(-1)
    out = np.zeros(len(geoms))
    if obst.threats.empty or len(geoms) == 0:
        return out
    gi, ti = obst.threats.hits(geoms)
    np.add.at(out, gi, penalty * obst.threat_pok[ti])
    return out
