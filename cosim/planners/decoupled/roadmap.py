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


#: Up to this many rows (or ridges), the roadmap's bookkeeping runs on Python tuples.
SMALL_ROWS = 256


def unique_rows(x: np.ndarray, return_inverse: bool = False
                ) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """``np.unique(x, axis=0)`` for an (n, 2) array, by a lexicographic sort.

    The same rows in the same (lexicographic) order and the same inverse, without the
    structured-array machinery that makes ``np.unique(axis=0)`` slow on small arrays. A few
    rows are sorted as Python tuples (the same order; equal rows, -0.0 and 0.0 included,
    keep their first occurrence, as the stable sort does).
    """
    x = np.asarray(x)
    if len(x) == 0:
        return (x.copy(), np.zeros(0, dtype=np.intp)) if return_inverse else x.copy()
    if len(x) <= SMALL_ROWS:
        rows, keys = _unique_tuples(x.tolist())
        u = np.array(keys, dtype=x.dtype).reshape(-1, 2)
        return (u, np.array(_positions(rows, keys), dtype=np.intp)) if return_inverse else u
    order = np.lexsort((x[:, 1], x[:, 0]))
    s = x[order]
    new = np.empty(len(s), dtype=bool)
    new[0] = True
    new[1:] = (s[1:, 0] != s[:-1, 0]) | (s[1:, 1] != s[:-1, 1])
    if not return_inverse:
        return s[new]
    inverse = np.empty(len(x), dtype=np.intp)
    inverse[order] = np.cumsum(new) - 1
    return s[new], inverse


def _unique_tuples(rows: list[list[float]]) -> tuple[list[tuple[float, float]], list[tuple[float, float]]]:
    """The rows as tuples, and :func:`unique_rows` of them on Python tuples: the distinct
    rows in lexicographic order (equal rows, -0.0 and 0.0 included, keep their first
    occurrence)."""
    rows_t = [tuple(r) for r in rows]
    return rows_t, sorted(set(rows_t))


def _positions(rows: list[tuple[float, float]], keys: list[tuple[float, float]]) -> list[int]:
    """The index of each row among ``keys`` (:func:`unique_rows`'s inverse)."""
    index = {k: i for i, k in enumerate(keys)}
    return [index[r] for r in rows]


def zone_sites(zone: Zone) -> np.ndarray:
    """Voronoi sites of one zone: a circle's centre; a polygon's boundary points."""
    if isinstance(zone, CircleZone):
        return np.array([zone.center_m], dtype=float)
    poly = zone.polygon
    step = max(poly.length * POLYGON_SITE_SHARE, 1e-6)
    ring = shapely.segmentize(poly.exterior, step)
    return np.asarray(ring.coords, dtype=float)[:-1]


def _object_rows(zones: tuple[Zone, ...], threats: tuple[Threat, ...]) -> list[list[float]]:
    """The Voronoi sites of the zones (:func:`zone_sites`) and of the threats, as rows
    ``[x, y]`` (metres): the floats the arrays would hold."""
    rows = []
    for z in zones:
        if isinstance(z, CircleZone):
            rows.append([float(z.center_m[0]), float(z.center_m[1])])
        else:
            rows.extend(zone_sites(z).tolist())
    rows.extend([float(t.position_m[0]), float(t.position_m[1])] for t in threats)
    return rows


def _box(rows: list[list[float]], margin_m: float) -> tuple[list[float], list[float]]:
    """Corners ``min - margin`` and ``max + margin`` of the rows' bounding box, metres."""
    xs, ys = [r[0] for r in rows], [r[1] for r in rows]
    return [min(xs) - margin_m, min(ys) - margin_m], [max(xs) + margin_m, max(ys) + margin_m]


def border_nodes(points_m: list[list[float]], margin_m: float) -> list[tuple[float, float]]:
    """The 16 border nodes of ``vrn_diag_gen.m``: four on each edge of the enlarged box.

    As in the thesis, the nodes sit at a quarter, half, three quarters and all of each edge
    (the corner at the minimum is not used, the one at the maximum is shared).

    Parameters
    ----------
    points_m : list of [x, y]
        The objects and terminals the box encloses, metres.
    margin_m : float
        Enlargement of the box, metres.

    Returns
    -------
    list of (x, y)
        The nodes, metres, in the thesis's order, the shared corner twice (and more repeats
        in a degenerate box): the roadmap's sites go through :func:`unique_rows`, which keeps
        the first of equal rows.
    """
    (x0, y0), (x1, y1) = _box(points_m, margin_m)
    # lo + (hi - lo) * f for f = 1/4 .. 1, as numpy evaluates it.
    xs = [x0 + (x1 - x0) * f for f in (0.25, 0.5, 0.75, 1.0)]
    ys = [y0 + (y1 - y0) * f for f in (0.25, 0.5, 0.75, 1.0)]
    return ([(x0, y) for y in ys] + [(x1, y) for y in ys] + [(x, y0) for x in xs]
            + [(x, y1) for x in xs])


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
    rows = _object_rows(zones, threats)
    box = rows + np.asarray(terminals_m, dtype=float).reshape(-1, 2).tolist()
    sites = unique_rows(np.round(np.array(rows + border_nodes(box, margin_m), dtype=float), 9))
    try:
        vor = Voronoi(sites)
    except QhullError as exc:
        raise NoPlanError(f"the Voronoi roadmap could not be built ({str(exc).splitlines()[0]})") from None
    # Cocircular sites (the symmetric border nodes) give repeated vertices: merge them as the
    # thesis does (unique at 1e-6 m), then drop the zero-length and repeated ridges.
    rounded = np.round(vor.vertices, 6)
    if len(vor.ridge_vertices) <= SMALL_ROWS:
        rows, verts = _unique_tuples(rounded.tolist())
        return _small_roadmap(sites, verts, _positions(rows, verts), vor.ridge_vertices)
    verts, inverse = unique_rows(rounded, return_inverse=True)
    ridges = np.asarray(vor.ridge_vertices, dtype=int).reshape(-1, 2)
    ridges = ridges[(ridges >= 0).all(axis=1)]
    inverse = inverse.reshape(-1)
    e = inverse[ridges]
    e = np.sort(e[e[:, 0] != e[:, 1]], axis=1)
    e = unique_rows(e)
    used = np.unique(e)
    remap = np.full(len(verts), -1)
    remap[used] = np.arange(len(used))
    return Roadmap(sites_m=sites, vertices_m=verts[used], edges=remap[e].reshape(-1, 2))


def _small_roadmap(sites: np.ndarray, verts: list[tuple[float, float]], inverse: list[int],
                   ridges: list) -> Roadmap:
    """The end of :func:`build_roadmap` on Python tuples, for a few ridges: the finite
    ridges between distinct merged vertices (``verts``, each Voronoi vertex's index among
    them in ``inverse``), each once with its smaller end first, in lexicographic order; the
    vertices they use, renumbered in order."""
    pairs = set()
    for i, j in ridges:
        if i >= 0 and j >= 0:
            a, b = inverse[i], inverse[j]
            if a != b:
                pairs.add((a, b) if a < b else (b, a))
    e = sorted(pairs)
    used = sorted({x for pair in e for x in pair})
    remap = {u: k for k, u in enumerate(used)}
    return Roadmap(sites_m=sites, vertices_m=np.array([verts[u] for u in used], dtype=float).reshape(-1, 2),
                   edges=np.array([(remap[a], remap[b]) for a, b in e], dtype=int).reshape(-1, 2))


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
    pairs = []
    for i in range(len(pts)):
        free = order[i][~hit[i]][:k]
        if len(free) < k:
            free = np.concatenate([free, order[i][hit[i]][: k - len(free)]])
        pairs.extend((i, int(j)) for j in free)
    return np.array(pairs, dtype=int).reshape(-1, 2)
