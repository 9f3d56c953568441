"""Edge and path costs (thesis Eq. 1-4, ``c_assign.m`` and the cost update).

An edge costs its length (Eq. 1), times 1e30 when it touches an inflated no-fly zone (Eq. 2),
plus ``threat_penalty`` times the POK of every inflated threat range it touches (Eq. 3),
exactly as ``c_assign.m`` combines them. Shortened, filleted paths are re-costed the same way
without the no-fly-zone term (they are checked to clear the zones instead).
"""

from __future__ import annotations

import numpy as np
import shapely

from cosim.planners.decoupled.obstacles import DIRECT_PAIRS, Obstacles, segments_within, threat_penalty
from cosim.planners.path import Path

#: Eq. 2's factor on the length of an edge through an inflated no-fly zone.
NFZ_FACTOR = 1e30


def edge_costs(a_m: np.ndarray, b_m: np.ndarray, obst: Obstacles, penalty: float
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Costs of the segments ``a_m[i]`` to ``b_m[i]``.

    Returns
    -------
    cost : ndarray
        Eq. 4's total cost per edge (metres-equivalent).
    length_m : ndarray
        Eq. 1's length per edge, metres.
    nfz : ndarray of bool
        Whether the edge touches an inflated no-fly zone.
    """
    a = np.asarray(a_m, dtype=float).reshape(-1, 2)
    b = np.asarray(b_m, dtype=float).reshape(-1, 2)
    length = np.linalg.norm(b - a, axis=1)
    nfz = obst.inflated.blocked(a, b)
    cost = np.where(nfz, length * NFZ_FACTOR, length)
    if not obst.threats.empty and len(a):
        cost = cost + _segment_threat_penalty(a, b, obst, penalty)
    return cost, length, nfz


def _segment_threat_penalty(a: np.ndarray, b: np.ndarray, obst: Obstacles, penalty: float) -> np.ndarray:
    """Eq. 3's penalty per segment: :func:`threat_penalty` of the segments' lines.

    Few segment-threat pairs are tested in numpy with GEOS's distance (as the direct test
    of :meth:`ZoneSet.hits`); the penalties are added threat by threat, the order in which
    ``threat_penalty`` adds them, so the sums are the same.
    """
    ranges = obst.threats.radii_m
    if len(a) * len(ranges) > DIRECT_PAIRS:
        return threat_penalty(obst, shapely.linestrings(np.stack([a, b], axis=1)), penalty)
    out = np.zeros(len(a))
    if ranges.max() <= 0:
        return out
    hit = segments_within(a, b, obst.threats.centres_m, ranges)
    for t in range(len(ranges)):
        out = out + np.where(hit[:, t], penalty * obst.threat_pok[t], 0.0)
    return out


def path_costs(paths: list[Path], obst: Obstacles, penalty: float,
               lines: list | None = None) -> np.ndarray:
    """The updated cost of each path: its length plus Eq. 3's threat penalty.

    ``lines`` may give the paths as shapely lines already (arcs sampled).
    """
    lengths = np.array([p.length_m for p in paths], dtype=float)
    if obst.threats.empty or not paths:
        return lengths
    if lines is None:
        lines = [p.linestring(arc_step_m=0.25) for p in paths]
    return lengths + threat_penalty(obst, np.array(lines, dtype=object), penalty)
