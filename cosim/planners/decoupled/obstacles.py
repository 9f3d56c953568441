"""What the decoupled planner must avoid: no-fly zones and threat ranges, tested with shapely.

Three sets are kept: the inflated zones (the safety margin every roadmap edge and
line-of-sight shortcut must clear), the true zones (what a fillet arc must never enter) and
the inflated threat ranges (a cost, Eq. 3, but blocking for line of sight as in the thesis).
Circles are tested exactly, as the thesis does (``PC < radius``): a shapely distance from the
geometry to the centre, candidates found with an STRtree ``dwithin`` query; polygons with a
prepared shapely ``intersects``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely import STRtree
from shapely.geometry import Point

from cosim.planners.decoupled.distances import (
    point_segment_distance,
    points_within,
    polylines_within,
    segments_within,
    within,
)
from cosim.scenario.model import CIRCLE_QUAD_SEGS, CircleZone, Scenario, Threat, Zone

__all__ = ["DIRECT_PAIRS", "Obstacles", "ZoneSet", "build_obstacles", "known_objects", "point_segment_distance",
           "points_within", "polylines_within", "segments_within", "threat_penalty", "within", "zone_geometry"]

#: Growth of the true zones for the fillet check (relative, plus absolute metres), covering
#: the chords of sampled arcs and rounding.
TRUE_ZONE_GUARD = 1e-3
TRUE_ZONE_GUARD_M = 2e-3
#: Up to this many geometry-circle pairs are tested directly rather than through the tree.
DIRECT_PAIRS = 4096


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

    def _tree(self, key: str) -> STRtree:
        """The circle-centre (``"c"``) or polygon (``"p"``) tree, built on first use."""
        if key not in self._cache:
            self._cache[key] = STRtree(self.points if key == "c" else self.polygons)
        return self._cache[key]

    @property
    def polygon_bounds(self) -> np.ndarray:
        """Bounding boxes of the polygons, shape (P, 4): xmin, ymin, xmax, ymax."""
        if "bounds" not in self._cache:
            self._cache["bounds"] = shapely.bounds(self.polygons).reshape(-1, 4)
        return self._cache["bounds"]

    @property
    def points(self) -> np.ndarray:
        """The circle centres as shapely points, made on first use (the direct tests of small
        snapshots make their own, see :mod:`.distances`)."""
        if "points" not in self._cache:
            self._cache["points"] = (shapely.points(self.centres_m) if len(self.centres_m)
                                     else np.array([], dtype=object))
        return self._cache["points"]

    @property
    def empty(self) -> bool:
        return len(self.radii_m) == 0 and len(self.polygons) == 0

    def _circle_pairs(self, geoms: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(geometry, circle) index pairs within the radii (shape (C,) or (G, C))."""
        if not len(self.radii_m) or not len(geoms) or radii.max() <= 0:
            return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
        if len(geoms) * len(self.radii_m) <= DIRECT_PAIRS:
            # Few pairs: one vectorised dwithin over all of them beats a tree query.
            return np.nonzero(shapely.dwithin(geoms[:, None], self.points[None, :], radii))
        gi, ci = self._tree("c").query(geoms, predicate="dwithin", distance=float(radii.max()))
        keep = shapely.dwithin(geoms[gi], self.points[ci], _pick(radii, gi, ci))
        return gi[keep], ci[keep]

    def _polygon_pairs(self, geoms: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(geometry, polygon) index pairs that intersect."""
        if not len(self.polygons) or not len(geoms):
            return np.zeros(0, dtype=int), np.zeros(0, dtype=int)
        gi, pi = self._tree("p").query(geoms)
        keep = shapely.intersects(self.polygons[pi], geoms[gi])
        return gi[keep], pi[keep]

    def _radii(self, n: int, radii_m: np.ndarray | None) -> np.ndarray:
        """Radii as given: shape (C,) for all geometries, or (n, C)."""
        return self.radii_m if radii_m is None else np.asarray(radii_m, dtype=float)

    def hits(self, geoms: np.ndarray, radii_m: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Pairs (geometry index, owner index) where a geometry touches a circle or polygon.

        ``radii_m`` replaces the circles' radii for this test (line of sight with shrunk
        threat ranges): shape (C,), or (G, C) for a radius per geometry and circle.
        """
        geoms = np.asarray(geoms, dtype=object).reshape(-1)
        gc, ci = self._circle_pairs(geoms, self._radii(len(geoms), radii_m))
        gp, pi = self._polygon_pairs(geoms)
        return (np.concatenate([gc, gp]).astype(int),
                np.concatenate([self.circle_owner[ci], self.poly_owner[pi]]).astype(int))

    def touched(self, geoms: np.ndarray, radii_m: np.ndarray | None = None) -> np.ndarray:
        """Boolean per geometry: does it touch any member?"""
        geoms = np.asarray(geoms, dtype=object).reshape(-1)
        out = np.zeros(len(geoms), dtype=bool)
        gi, _ = self.hits(geoms, radii_m)
        out[gi] = True
        return out

    def blocked(self, a_m: np.ndarray, b_m: np.ndarray, radii_m: np.ndarray | None = None) -> np.ndarray:
        """Boolean per segment ``a_m[i]``-``b_m[i]``: does it touch any member?"""
        a = np.asarray(a_m, dtype=float).reshape(-1, 2)
        b = np.asarray(b_m, dtype=float).reshape(-1, 2)
        if len(a) == 0 or self.empty:
            return np.zeros(len(a), dtype=bool)
        if len(a) * len(self.radii_m) > DIRECT_PAIRS:
            return self.touched(shapely.linestrings(np.stack([a, b], axis=1)), radii_m)
        # Few pairs: every segment against every circle in one dwithin call (no tree),
        # then the polygons, if any.
        radii = self._radii(len(a), radii_m)
        out = np.zeros(len(a), dtype=bool)
        if len(self.radii_m) and radii.max() > 0:
            out = segments_within(a, b, self.centres_m, radii).any(axis=1)
        # Without polygons there is nothing to add (and no arrays to make for it).
        return (out | self.polygons_blocked(a, b)) if len(self.polygons) else out

    def polygons_blocked(self, a_m: np.ndarray, b_m: np.ndarray) -> np.ndarray:
        """Boolean per segment: does it intersect a polygon member (shapely)?"""
        out = np.zeros(len(a_m), dtype=bool)
        if len(self.polygons) and len(a_m):
            gp, _ = self._polygon_pairs(shapely.linestrings(np.stack([a_m, b_m], axis=1)))
            out[gp] = True
        return out


    def region_members(self, regions: np.ndarray, radii_m: np.ndarray | None = None) -> list:
        """Which members touch which region: ``[(is_circle, region idx, member idx), ...]``
        (reusable by :meth:`blocked_grouped` while the regions do not change)."""
        regions = np.asarray(regions, dtype=object).reshape(-1)
        gi, ci = self._circle_pairs(regions, self._radii(len(regions), radii_m))
        gp, pi = self._polygon_pairs(regions)
        return [(True, gi, ci), (False, gp, pi)]

    def blocked_grouped(self, a_m: np.ndarray, b_m: np.ndarray, group: np.ndarray,
                        regions: np.ndarray, radii_m: np.ndarray | None = None,
                        members: list | None = None) -> np.ndarray:
        """Like :meth:`blocked`, for segments in groups whose region contains them.

        Only the members touching a group's region (e.g. the convex hull of the points its
        segments join) are tested against that group's segments, which keeps long, numerous
        segments in a large field cheap.

        Parameters
        ----------
        a_m, b_m : ndarray, shape (S, 2)
        group : ndarray of int, shape (S,)
            Region index of each segment.
        regions : ndarray of shapely geometry, shape (G,)
            Each must contain all segments of its group.
        radii_m : ndarray, shape (C,) or (G, C), optional
            Circle radii, per region if 2-D.
        members : list, optional
            :meth:`region_members` of these regions, if already known.
        """
        a = np.asarray(a_m, dtype=float).reshape(-1, 2)
        b = np.asarray(b_m, dtype=float).reshape(-1, 2)
        out = np.zeros(len(a), dtype=bool)
        if len(a) == 0 or self.empty:
            return out
        group = np.asarray(group, dtype=int)
        radii = self._radii(0, radii_m)
        if len(a) * len(self.radii_m) <= DIRECT_PAIRS and members is None:
            # Small problems: testing every segment directly is cheaper than the regions.
            return self.blocked(a, b, radii if radii.ndim == 1 else radii[group])
        regions = np.asarray(regions, dtype=object).reshape(-1)
        order = np.argsort(group, kind="stable")
        counts = np.bincount(group, minlength=len(regions))
        first = np.concatenate([[0], np.cumsum(counts)[:-1]])
        found = self.region_members(regions, radii) if members is None else members
        work = []
        for circle, gi, mi in found:
            if len(gi) == 0:
                continue
            n = counts[gi]
            rep = np.repeat(np.arange(len(gi)), n)
            offs = np.arange(len(rep)) - np.repeat(np.cumsum(n) - n, n)
            work.append((circle, gi[rep], mi[rep], order[first[gi][rep] + offs]))
        if not work:
            return out
        # Lines only for the segments that meet an obstacle's region.
        mask = np.zeros(len(a), dtype=bool)
        for w in work:
            mask[w[3]] = True
        need = np.flatnonzero(mask)
        slot = np.full(len(a), -1)
        slot[need] = np.arange(len(need))
        lines = shapely.linestrings(np.stack([a[need], b[need]], axis=1))
        for circle, g, mi, seg in work:
            ln = lines[slot[seg]]
            if circle:
                hit = shapely.dwithin(ln, self.points[mi], _pick(radii, g, mi))
            else:
                hit = shapely.intersects(self.polygons[mi], ln)
            out[seg[hit]] = True
        return out


def _pick(radii: np.ndarray, g: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Radius of circle ``c`` for geometry ``g`` (radii of shape (C,) or (G, C))."""
    return radii[c] if radii.ndim == 1 else radii[g, c]


def _zone_sets(zones: tuple[Zone, ...], margins_m: list[float], true_margins_m: list[float]
               ) -> tuple[ZoneSet, ZoneSet]:
    """The zones grown by ``margins_m`` and by ``true_margins_m`` (metres, per zone); the two
    sets share their owner and centre arrays, which only the radii and polygons tell apart."""
    circles = [k for k, z in enumerate(zones) if isinstance(z, CircleZone)]
    polys = [k for k, z in enumerate(zones) if not isinstance(z, CircleZone)]
    owner, poly_owner = np.array(circles, dtype=int), np.array(polys, dtype=int)
    centres = np.array([zones[k].center_m for k in circles], dtype=float).reshape(-1, 2)

    def grown(margins: list[float]) -> ZoneSet:
        return ZoneSet(owner, centres, np.array([zones[k].radius_m + margins[k] for k in circles], dtype=float),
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


#: Relative slack of :func:`_all_clear`'s box test (far above any rounding of the distances).
_CLEAR_SLACK = 1e-6


def _all_clear(zone: Zone, margin_m: float, points_m: list[list[float]]) -> bool:
    """Whether every point is certainly outside ``zone`` grown by ``margin_m`` (a circle's
    bounding box with some slack: a point outside it is farther than the margin, so the
    shapely distances need not be taken). Polygons are always measured."""
    if not isinstance(zone, CircleZone):
        return False
    (cx, cy), reach = zone.center_m, (zone.radius_m + margin_m) * (1.0 + _CLEAR_SLACK) + _CLEAR_SLACK
    return all(abs(x - cx) > reach or abs(y - cy) > reach for x, y in points_m)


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
    xy = np.asarray(terminals_m, dtype=float).reshape(-1, 2)
    rows = xy.tolist()
    pts = None
    for z in zones:
        margin = (inflate - 1.0) * z.equivalent_radius_m
        if rows and margin > 0 and not _all_clear(z, margin, rows):
            if pts is None:
                pts = shapely.points(xy)
            d = shapely.distance(zone_geometry(z, 0.0) if not isinstance(z, CircleZone)
                                 else Point(z.center_m), pts)
            if isinstance(z, CircleZone):
                d = d - z.radius_m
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
    inflated, true = _zone_sets(zones, margins, [min(g, m) for g, m in zip(guards, margins)])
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
