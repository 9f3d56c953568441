"""No-fly zones and threat ranges as convex pieces the MILP can avoid face by face.

A point is outside a convex piece when it lies on the outer side of at least one face
(Eq. 16 generalised from a rectangle's four faces to any convex polygon's faces). A zone is
one or more convex pieces; a point is outside the zone when it is outside every piece.

* ``thesis``: a circle becomes Chapter 4's three rectangles *inscribed* in it, with corners
  at 30, 45 and 60 degrees (Appendix D: nfz1 16.4 17.5 21.6 20.5, nfz2 17.5 16.4 20.5 21.6,
  nfz3 16.88 16.88 21.12 21.12 for the circle of radius 3 at (19, 19)). The thesis had no
  polygon zones; here a polygon zone is split into convex pieces and each piece is avoided
  through its own faces, which is Eq. 16 applied to a non-rectangular face set. Like the
  thesis, this is checked at the time steps only.
* ``improved``: a circle becomes a regular polygon *circumscribing* it (its faces touch the
  circle, so no point outside the polygon is inside the circle); a polygon zone is used as
  given, split into convex pieces when it is not convex.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import Polygon
from shapely.geometry.polygon import orient

from cosim.scenario.model import CircleZone, PolygonZone, Zone

#: Corner angles (degrees) of the thesis's three rectangles inscribed in a circle.
THESIS_RECTANGLE_ANGLES_DEG = (30.0, 60.0, 45.0)


@dataclass(frozen=True)
class ConvexPiece:
    """A convex polygon as half-planes: the point p is inside when ``normals @ p < offsets``.

    Attributes
    ----------
    zone_id : str
        The zone (or threat) this piece belongs to.
    normals : ndarray, shape (K, 2)
        Outward unit normals of the faces.
    offsets_m : ndarray, shape (K,)
        ``normals[k] @ v`` for any vertex v on face k, metres.
    vertices_m : ndarray, shape (K, 2)
        The vertices counter-clockwise, for drawing.
    """

    zone_id: str
    normals: np.ndarray
    offsets_m: np.ndarray
    vertices_m: np.ndarray

    @property
    def faces(self) -> int:
        return int(len(self.offsets_m))

    def contains(self, p: tuple[float, float], tol_m: float = 0.0) -> bool:
        """Whether ``p`` is strictly inside the piece (by more than ``tol_m``)."""
        return bool(np.all(self.normals @ np.asarray(p, float) < self.offsets_m - tol_m))


def rectangle(zone_id: str, xmin_m: float, ymin_m: float, xmax_m: float, ymax_m: float) -> ConvexPiece:
    """An axis-aligned rectangle with Eq. 16's face order: +X, -X, +Y, -Y."""
    normals = np.array([[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])
    offsets = np.array([xmax_m, -xmin_m, ymax_m, -ymin_m])
    verts = np.array([[xmin_m, ymin_m], [xmax_m, ymin_m], [xmax_m, ymax_m], [xmin_m, ymax_m]])
    return ConvexPiece(zone_id, normals, offsets, verts)


def thesis_rectangles(zone: CircleZone) -> list[ConvexPiece]:
    """The three rectangles inscribed in ``zone`` with corners at 30, 60 and 45 degrees."""
    cx, cy = zone.center_m
    out = []
    for a in THESIS_RECTANGLE_ANGLES_DEG:
        hx = zone.radius_m * math.cos(math.radians(a))
        hy = zone.radius_m * math.sin(math.radians(a))
        out.append(rectangle(zone.id, cx - hx, cy - hy, cx + hx, cy + hy))
    return out


def circumscribed(zone_id: str, center_m: tuple[float, float], radius_m: float, sides: int) -> ConvexPiece:
    """The regular ``sides``-gon whose faces are tangent to the circle (apothem = radius)."""
    k = np.arange(sides)
    ang = 2.0 * math.pi * k / sides
    normals = np.column_stack((np.cos(ang), np.sin(ang)))
    normals[np.abs(normals) < 1e-15] = 0.0  # cos(pi/2) is 6e-17, not 0: keep the matrix sparse
    c = np.asarray(center_m, float)
    offsets = normals @ c + radius_m
    # Vertex between faces k and k+1, at the circumradius r / cos(pi / sides).
    va = ang + math.pi / sides
    rv = radius_m / math.cos(math.pi / sides)
    verts = c + rv * np.column_stack((np.cos(va), np.sin(va)))
    return ConvexPiece(zone_id, normals, offsets, verts)


def convex_from_polygon(zone_id: str, poly: Polygon) -> ConvexPiece:
    """Half-planes of a convex shapely polygon (collinear vertices dropped)."""
    poly = orient(poly.simplify(0.0), sign=1.0)
    v = np.asarray(poly.exterior.coords)[:-1]
    e = np.roll(v, -1, axis=0) - v
    length = np.hypot(e[:, 0], e[:, 1])
    keep = length > 1e-12
    v, e, length = v[keep], e[keep], length[keep]
    # Counter-clockwise boundary: the outward normal of edge (dx, dy) is (dy, -dx).
    normals = np.column_stack((e[:, 1], -e[:, 0])) / length[:, None]
    offsets = np.einsum("ij,ij->i", normals, v)
    return ConvexPiece(zone_id, normals, offsets, v)


def _is_convex(poly: Polygon, rel_tol: float = 1e-9) -> bool:
    return poly.convex_hull.area - poly.area <= rel_tol * max(poly.area, 1e-12)


def convex_decomposition(poly: Polygon) -> list[Polygon]:
    """Convex pieces whose union is ``poly``.

    Constrained Delaunay triangles of the polygon, then adjacent pieces merged greedily
    while their union stays convex (Hertel-Mehlhorn style): fewer pieces, fewer binaries.
    """
    if _is_convex(poly):
        return [poly]
    tris = list(shapely.get_parts(shapely.constrained_delaunay_triangles(poly)))
    pieces = [t for t in tris if t.area > 1e-12]
    merged = True
    while merged:
        merged = False
        for i in range(len(pieces)):
            for j in range(i + 1, len(pieces)):
                shared = pieces[i].boundary.intersection(pieces[j].boundary)
                if shared.length <= 1e-9:
                    continue
                u = shapely.union(pieces[i], pieces[j])
                if isinstance(u, Polygon) and _is_convex(u):
                    pieces[i] = u
                    del pieces[j]
                    merged = True
                    break
            if merged:
                break
    return pieces


def zone_pieces(zone: Zone, formulation: str, circle_sides: int) -> list[ConvexPiece]:
    """The convex pieces the MILP avoids for ``zone`` under ``formulation``."""
    if isinstance(zone, CircleZone):
        if formulation == "thesis":
            return thesis_rectangles(zone)
        return [circumscribed(zone.id, zone.center_m, zone.radius_m, circle_sides)]
    assert isinstance(zone, PolygonZone)
    return [convex_from_polygon(zone.id, p) for p in convex_decomposition(zone.polygon)]


def expand(piece: ConvexPiece, margin_m: float) -> ConvexPiece:
    """``piece`` with every face moved out by ``margin_m`` (a safety margin for the solver's tolerances)."""
    if margin_m == 0.0:
        return piece
    poly = Polygon(piece.vertices_m).buffer(margin_m, join_style="mitre")
    out = convex_from_polygon(piece.zone_id, poly)
    return out
