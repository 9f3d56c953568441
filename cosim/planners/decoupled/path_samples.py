"""Points of many planned paths at once: ``Path.sample(line_step_m=None, arc_step_m=step)``.

A snapshot's paths are sampled twice, every 0.25 m along their arcs for the final zone check
and every metre for their waypoints; sampling path by path costs a Python loop over every
point (:mod:`cosim.planners.path`). Here the arcs of all paths are sampled in one batch
(:func:`.fillet_geometry.arc_samples`) and the line ends are computed in Python with the
operations of ``Line.sample``; the points are those of ``Path.sample``, bit for bit.
"""

from __future__ import annotations

import numpy as np

from cosim.planners.decoupled.fillet_geometry import arc_samples
from cosim.planners.path import Arc, Line, Path


def sample_paths(paths: list[Path], arc_step_m: float) -> tuple[np.ndarray, list[int]]:
    """Every path's ``sample(line_step_m=None, arc_step_m=arc_step_m)``, one after the other.

    Parameters
    ----------
    paths : list of Path
    arc_step_m : float
        Largest step along an arc, metres.

    Returns
    -------
    points : ndarray, shape (N, 2)
        The paths' points, path after path.
    counts : list of int
        Points of each path.
    """
    arcs = [s for p in paths for s in p.segments if isinstance(s, Arc)]
    pts, n_pts = arc_samples(arcs, [arc_step_m] * len(arcs)) if arcs else (np.zeros((0, 2)), [])
    line_rows: list[tuple[float, float]] = []
    line_dst: list[int] = []
    src: list[int] = []
    dst: list[int] = []
    counts: list[int] = []
    pos = a = at = 0
    for path in paths:
        first = pos
        for i, s in enumerate(path.segments):
            # A segment after the first drops its first point (the previous segment's end).
            if isinstance(s, Line):
                # Line.sample: start + f (end - start) at f = 0 and 1.
                sx, sy = float(s.start_m[0]), float(s.start_m[1])
                dx, dy = float(s.end_m[0]) - sx, float(s.end_m[1]) - sy
                if i == 0:
                    line_rows.append((sx + 0.0 * dx, sy + 0.0 * dy))
                    line_dst.append(pos)
                    pos += 1
                line_rows.append((sx + 1.0 * dx, sy + 1.0 * dy))
                line_dst.append(pos)
                pos += 1
            else:
                n, k = n_pts[a], 0 if i == 0 else 1
                src.extend(range(at + k, at + n))
                dst.extend(range(pos, pos + n - k))
                pos += n - k
                at += n
                a += 1
        counts.append(pos - first)
    out = np.empty((pos, 2))
    if line_rows:
        out[line_dst] = line_rows
    if src:
        out[dst] = pts[src]
    return out, counts


def waypoints_of(paths: list[Path], arc_step_m: float = 1.0) -> dict[Path, np.ndarray]:
    """``path.waypoints(arc_step_m)`` of every path, sampled in one batch.

    Returns
    -------
    dict
        Path -> its waypoints, shape (n, 2) (equal paths share one entry).
    """
    unique = list(dict.fromkeys(paths))
    pts, counts = sample_paths(unique, arc_step_m)
    ends = np.cumsum(counts).tolist()
    return {p: pts[e - c:e] for p, e, c in zip(unique, ends, counts)}
