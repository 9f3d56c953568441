"""Zone tests of segments and polylines against circles, with shapely.

Circular zones and threat ranges are tested exactly (``shapely.dwithin`` of the segment or
polyline and the circle's centre), not as polygons. The helpers take coordinates as numpy
arrays (the planner's small snapshots keep them so) and build the shapely geometries in one
vectorised call each: one line per segment (or per polyline) and one point per circle, the
result broadcast over both.
"""

from __future__ import annotations

import numpy as np
import shapely


def segments_within(a_m: np.ndarray, b_m: np.ndarray, centres_m: np.ndarray,
                    radii_m: np.ndarray) -> np.ndarray:
    """Is circle ``c``'s centre within its radius of segment ``a_m[s]``-``b_m[s]``?

    Parameters
    ----------
    a_m, b_m : ndarray, shape (..., 2)
        Segment ends, metres.
    centres_m : ndarray, shape (C, 2)
    radii_m : ndarray, broadcastable to shape (..., C)

    Returns
    -------
    ndarray of bool, shape (..., C)
    """
    lines = shapely.linestrings(np.stack([a_m, b_m], axis=-2))
    return shapely.dwithin(lines[..., None], shapely.points(centres_m), radii_m)


def polylines_within(polylines_m: list[np.ndarray], centres_m: np.ndarray, radii_m: np.ndarray) -> np.ndarray:
    """Is circle ``c``'s centre within its radius of polyline ``g`` (each of >= 2 points)?

    Returns
    -------
    ndarray of bool, shape (G, C)
    """
    return points_within(np.vstack(polylines_m), [len(q) for q in polylines_m], centres_m, radii_m)


def points_within(points_m: np.ndarray, counts: list[int], centres_m: np.ndarray,
                  radii_m: np.ndarray) -> np.ndarray:
    """:func:`polylines_within` of polylines given one after the other in ``points_m``.

    Parameters
    ----------
    points_m : ndarray, shape (N, 2)
    counts : list of int
        Points of each polyline (each >= 2), in order.
    centres_m : ndarray, shape (C, 2)
    radii_m : ndarray, broadcastable to shape (C,)

    Returns
    -------
    ndarray of bool, shape (G, C)
    """
    lines = shapely.linestrings(points_m, indices=np.repeat(np.arange(len(counts)), counts))
    return shapely.dwithin(lines[:, None], shapely.points(centres_m)[None, :], radii_m)


def _lines(ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray) -> np.ndarray:
    """Segments ``a``-``b`` as shapely lines (the four coordinate arrays broadcast)."""
    shape = np.broadcast_shapes(np.shape(ax), np.shape(ay), np.shape(bx), np.shape(by))
    c = np.empty(shape + (2, 2))
    c[..., 0, 0], c[..., 0, 1], c[..., 1, 0], c[..., 1, 1] = ax, ay, bx, by
    return shapely.linestrings(c)


def _points(px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Points ``p`` as shapely points (the two coordinate arrays broadcast)."""
    c = np.empty(np.broadcast_shapes(np.shape(px), np.shape(py)) + (2,))
    c[..., 0], c[..., 1] = px, py
    return shapely.points(c)


def within(ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray, px: np.ndarray,
           py: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Is point ``p`` within ``radius`` of segment ``a``-``b`` (``shapely.dwithin``; the
    segment and the point arrays broadcast together)?"""
    return shapely.dwithin(_lines(ax, ay, bx, by), _points(px, py), radius)


def point_segment_distance(ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray,
                           px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Distance from point ``p`` to segment ``a``-``b`` (``shapely.distance``; broadcast as
    :func:`within`), metres."""
    return shapely.distance(_lines(ax, ay, bx, by), _points(px, py))
