"""Point-to-segment distances in numpy, as GEOS computes them (the direct zone tests).

On small snapshots a vectorised evaluation of GEOS's ``Distance::pointToSegment`` beats
building shapely lines; the values are those of ``shapely.distance`` (tested), so a
borderline case comes out as in the shapely test it stands in for.
"""

from __future__ import annotations

import numpy as np


def segments_within(a_m: np.ndarray, b_m: np.ndarray, centres_m: np.ndarray,
                    radii_m: np.ndarray) -> np.ndarray:
    """Is circle ``c``'s centre within its radius of segment ``a_m[s]``-``b_m[s]``?

    The same test as ``shapely.dwithin(line, centre, radius)`` (see :func:`within`).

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
    return within(a_m[..., 0, None], a_m[..., 1, None], b_m[..., 0, None], b_m[..., 1, None],
                  centres_m[:, 0], centres_m[:, 1], radii_m)


def polylines_within(polylines_m: list[np.ndarray], centres_m: np.ndarray, radii_m: np.ndarray) -> np.ndarray:
    """Is circle ``c``'s centre within its radius of polyline ``g`` (each of >= 2 points)?

    As ``shapely.dwithin`` of the polylines' lines (their distance is the least over their
    segments), with the distance of :func:`point_segment_distance`.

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
    q = points_m
    # Each polyline's first point and first segment (in Python: a few numbers).
    first, seg_first = [], []
    at = seg = 0
    for c in counts:
        first.append(at)
        seg_first.append(seg)
        at += c
        seg += c - 1
    # Segment starts: every point but each polyline's last; ends: every point but its first.
    keep = np.ones(len(q), dtype=bool)
    keep[[f + c - 1 for f, c in zip(first, counts)]] = False
    a = q[keep]
    keep[:] = True
    keep[first] = False
    b = q[keep]
    h = within(a[:, 0, None], a[:, 1, None], b[:, 0, None], b[:, 1, None],
               centres_m[:, 0], centres_m[:, 1], radii_m)
    return np.logical_or.reduceat(h, seg_first, axis=0)


def within(ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray, px: np.ndarray,
           py: np.ndarray, radius: np.ndarray) -> np.ndarray:
    """Is point ``p`` within ``radius`` of segment ``a``-``b`` (all broadcast together)?

    The test of ``shapely.dwithin`` (distance <= radius) with the distance of
    :func:`point_segment_distance`.
    """
    return point_segment_distance(ax, ay, bx, by, px, py) <= radius


def point_segment_distance(ax: np.ndarray, ay: np.ndarray, bx: np.ndarray, by: np.ndarray,
                           px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """Distance from point ``p`` to segment ``a``-``b`` (all broadcast together), metres.

    GEOS's ``Distance::pointToSegment`` evaluated in the same order, so that the values
    are those of ``shapely.distance`` and a borderline case comes out as in the shapely test
    it replaces.
    """
    dx, dy = bx - ax, by - ay
    ex, ey = px - ax, py - ay
    len2 = dx * dx + dy * dy
    safe = np.where(len2 > 0, len2, 1.0)
    r = (ex * dx + ey * dy) / safe
    # GEOS's s = ((ay - py) dx - (ax - px) dy) / len2: the same value up to its sign, which
    # the absolute value drops (IEEE negation and subtraction are exact mirror images).
    inner = np.abs(ex * dy - ey * dx) / safe * np.sqrt(len2)
    da = np.sqrt(ex * ex + ey * ey)
    fx, fy = px - bx, py - by
    db = np.sqrt(fx * fx + fy * fy)
    # A zero-length segment has r = 0: it is its point. Otherwise GEOS's three cases by the
    # projection.
    return np.where(r <= 0.0, da, np.where(r >= 1.0, db, inner))
