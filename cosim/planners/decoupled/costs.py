"""Edge and path costs (thesis Eq. 1-4, ``c_assign.m`` and the cost update).

An edge costs its length (Eq. 1), times 1e30 when it touches an inflated no-fly zone (Eq. 2),
plus ``threat_penalty`` times the POK of every inflated threat range it touches (Eq. 3),
exactly as ``c_assign.m`` combines them. Shortened, filleted paths are re-costed the same way
without the no-fly-zone term (they are checked to clear the zones instead).
"""

from __future__ import annotations

import numpy as np
import shapely

from cosim.planners.decoupled.obstacles import Obstacles, threat_penalty
from cosim.planners.decoupled.pieces import Pieces, zone_hits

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
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    nfz = obst.inflated.touched(lines) if len(a) else np.zeros(0, dtype=bool)
    cost = np.where(nfz, length * NFZ_FACTOR, length) + threat_penalty(obst, lines, penalty)
    return cost, length, nfz


def path_costs(lengths_m: np.ndarray, obst: Obstacles, penalty: float, pieces: Pieces) -> np.ndarray:
    """The updated cost of each path: its length ``lengths_m`` plus Eq. 3's threat penalty
    (``penalty`` times the POK of every inflated threat range the path touches, its lines and
    arcs ``pieces`` tested exactly: :mod:`.pieces`)."""
    lengths = np.asarray(lengths_m, dtype=float)
    if obst.threats.empty or not len(lengths):
        return lengths
    gi, ti = zone_hits(obst.threats, pieces)
    extra = np.zeros(len(lengths))
    np.add.at(extra, gi, penalty * obst.threat_pok[ti])
    return lengths + extra
