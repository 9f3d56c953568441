"""The Voronoi roadmap (thesis section 2.1, ``vrn_diag_gen.m`` and ``connect_vrn.m``).

Sites are the no-fly-zone centres, the threat positions and 16 border nodes, four equally
spaced on each edge of the box around every object enlarged by 25 m. Polygonal zones add their
boundary (vertices and points along long edges), so the roadmap runs between polygons as well
as between circles. Infinite Voronoi ridges are dropped: the border nodes exist precisely so
that the useful part of the diagram is finite.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely
from scipy.spatial import QhullError, Voronoi

from cosim.errors import NoPlanError
from cosim.planners.decoupled.obstacles import Obstacles
from cosim.scenario.model import CircleZone, Threat, Zone

#: Polygon edges are split so that no site spacing exceeds this share of the perimeter.
POLYGON_SITE_SHARE = 1.0 / 12.0


@dataclass(frozen=True)
class Roadmap:
    """Voronoi vertices and the finite ridges between them.

    Attributes
    ----------
    sites_m : ndarray, shape (S, 2)
        The Voronoi sites (zones, threats, border nodes), metres.
    vertices_m : ndarray, shape (V, 2)
        Unique Voronoi vertices, metres.
    edges : ndarray of int, shape (E, 2)
        Ridges as pairs of indices into ``vertices_m``.
    """

    sites_m: np.ndarray
    vertices_m: np.ndarray
    edges: np.ndarray


def unique_rows_inverse(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct rows of an (n, 2) array in lexicographic order (``np.unique(axis=0)``
    by one lexsort), and each row's index among them."""
    x = np.asarray(x)
    if len(x) == 0:
        return x.copy(), np.zeros(0, dtype=np.intp)
    order = np.lexsort((x[:, 1], x[:, 0]))
    s = x[order]
    new = np.empty(len(s), dtype=bool)
    new[0] = True
    new[1:] = (s[1:, 0] != s[:-1, 0]) | (s[1:, 1] != s[:-1, 1])
    inverse = np.empty(len(x), dtype=np.intp)
    inverse[order] = np.cumsum(new) - 1
    return s[new], inverse


def zone_sites(zone: Zone) -> np.ndarray:
    """Voronoi sites of one zone: a circle's centre; a polygon's boundary points."""
    if isinstance(zone, CircleZone):
        return np.array([zone.center_m], dtype=float)
    poly = zone.polygon
    step = max(poly.length * POLYGON_SITE_SHARE, 1e-6)
    ring = shapely.segmentize(poly.exterior, step)
    return np.asarray(ring.coords, dtype=float)[:-1]


def _object_sites(zones: tuple[Zone, ...], threats: tuple[Threat, ...]) -> np.ndarray:
    """The Voronoi sites of the zones (:func:`zone_sites`) and of the threats, shape (S, 2), metres."""
    rows = [zone_sites(z) for z in zones] + [np.array([t.position_m], dtype=float) for t in threats]
    return np.concatenate(rows) if rows else np.zeros((0, 2))


def border_nodes(points_m: np.ndarray, margin_m: float) -> np.ndarray:
    """The 16 border nodes of ``vrn_diag_gen.m``: four on each edge of the enlarged box.

    As in the thesis, the nodes sit at a quarter, half, three quarters and all of each edge
    (the corner at the minimum is not used, the one at the maximum is shared, so it appears
    twice: the roadmap's sites go through :func:`unique_rows_inverse`).

    Parameters
    ----------
    points_m : ndarray, shape (K, 2)
        The objects and terminals the box encloses, metres.
    margin_m : float
        Enlargement of the box, metres.

    Returns
    -------
    ndarray, shape (16, 2)
        The nodes, metres, in the thesis's order.
    """
    p = np.asarray(points_m, dtype=float).reshape(-1, 2)
    (x0, y0), (x1, y1) = p.min(axis=0) - margin_m, p.max(axis=0) + margin_m
    f = np.array([0.25, 0.5, 0.75, 1.0])
    xs, ys = x0 + (x1 - x0) * f, y0 + (y1 - y0) * f
    return np.concatenate([np.column_stack([np.full(4, x0), ys]), np.column_stack([np.full(4, x1), ys]),
                           np.column_stack([xs, np.full(4, y0)]), np.column_stack([xs, np.full(4, y1)])])


def build_roadmap(zones: tuple[Zone, ...], threats: tuple[Threat, ...], terminals_m: np.ndarray,
                  margin_m: float = 25.0) -> Roadmap:
    """The Voronoi roadmap of ``zones`` and ``threats``.

    Parameters
    ----------
    zones, threats
        Known no-fly zones and threats.
    terminals_m : ndarray, shape (K, 2)
        UAV starts and targets (and the base): they set the border box with the objects.
    margin_m : float
        Enlargement of the box around all objects for the border nodes, metres.
    """
    objects = _object_sites(zones, threats)
    box = np.concatenate([objects, np.asarray(terminals_m, dtype=float).reshape(-1, 2)])
    # + 0.0 turns -0.0 into 0.0, so that equal sites compare equal.
    sites, _ = unique_rows_inverse(np.round(np.concatenate([objects, border_nodes(box, margin_m)]), 9) + 0.0)
    try:
        vor = Voronoi(sites)
    except QhullError as exc:
        raise NoPlanError(f"the Voronoi roadmap could not be built ({str(exc).splitlines()[0]})") from None
    # Cocircular sites (the symmetric border nodes) give repeated vertices: merge them as the
    # thesis does (unique at 1e-6 m), then drop the zero-length and repeated ridges.
    rounded = np.round(vor.vertices, 6) + 0.0
    verts, inverse = unique_rows_inverse(rounded)
    ridges = np.asarray(vor.ridge_vertices, dtype=int).reshape(-1, 2)
    ridges = ridges[(ridges >= 0).all(axis=1)]
    inverse = inverse.reshape(-1)
    e = inverse[ridges]
    e = np.sort(e[e[:, 0] != e[:, 1]], axis=1)
    e, _ = unique_rows_inverse(e)
    used = np.unique(e)
    remap = np.full(len(verts), -1)
    remap[used] = np.arange(len(used))
    return Roadmap(sites_m=sites, vertices_m=verts[used], edges=remap[e].reshape(-1, 2))


def connect(vertices_m: np.ndarray, points_m: np.ndarray, obst: Obstacles, k: int = 3) -> np.ndarray:
    """Connect each point to its ``k`` nearest roadmap vertices (``connect_vrn.m``).

    The thesis takes the three nearest vertices; here the nearest ones whose connecting line
    clears every inflated zone are preferred, and blocked ones fill up only where fewer than
    ``k`` are free (their edges then cost 1e30 times their length, as in Eq. 2).

    Returns
    -------
    ndarray of int, shape (M, 2)
        Pairs (point index, vertex index).
    """
    pts = np.asarray(points_m, dtype=float).reshape(-1, 2)
    if len(pts) == 0 or len(vertices_m) == 0:
        return np.zeros((0, 2), dtype=int)
    d = np.linalg.norm(pts[:, None, :] - vertices_m[None, :, :], axis=2)
    n_try = min(len(vertices_m), 4 * k)
    order = np.argsort(d, axis=1, kind="stable")[:, :n_try]
    a = np.repeat(pts, n_try, axis=0)
    b = vertices_m[order.reshape(-1)]
    hit = obst.inflated.blocked(a, b).reshape(len(pts), n_try)
    pairs: list[tuple[int, int]] = []
    for i in range(len(pts)):
        free = order[i][~hit[i]][:k]
        if len(free) < k:
            free = np.concatenate([free, order[i][hit[i]][: k - len(free)]])
        pairs.extend((i, int(j)) for j in free)
    return np.array(pairs, dtype=np.intp).reshape(-1, 2)
