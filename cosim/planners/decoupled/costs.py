"""Edge and path costs (thesis Eq. 1-4, ``c_assign.m`` and the cost update).

An edge costs its length (Eq. 1), times 1e30 when it touches an inflated no-fly zone (Eq. 2),
plus ``threat_penalty`` times the POK of every inflated threat range it touches (Eq. 3),
exactly as ``c_assign.m`` combines them. Shortened, filleted paths are re-costed the same way
without the no-fly-zone term (they are checked to clear the zones instead).
"""

from __future__ import annotations

import numpy as np
import shapely

from cosim.planners.decoupled.distances import segments_within
from cosim.planners.decoupled.obstacles import DIRECT_PAIRS, Obstacles, threat_penalty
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
    if direct_tests(len(a), obst):
        nfz, hit = segment_tests(a, b, obst)
        return costs_from_tests(length, nfz, hit, obst, penalty), length, nfz
    nfz = obst.inflated.blocked(a, b)
    cost = np.where(nfz, length * NFZ_FACTOR, length)
    if not obst.threats.empty and len(a):
        cost = cost + _segment_threat_penalty(a, b, obst, penalty)
    return cost, length, nfz


def direct_tests(n: int, obst: Obstacles) -> bool:
    """Whether :func:`edge_costs` of ``n`` segments takes the direct (numpy) zone and threat
    tests, which :func:`segment_tests` does in one call."""
    return (n * len(obst.inflated.radii_m) <= DIRECT_PAIRS
            and n * len(obst.threats.radii_m) <= DIRECT_PAIRS)


def segment_tests(a: np.ndarray, b: np.ndarray, obst: Obstacles) -> tuple[np.ndarray, np.ndarray | None]:
    """The inflated-zone and threat tests of :func:`edge_costs` on its direct path, in one call.

    ``obst.inflated.blocked`` tests the circles (when some radius is positive) and the
    polygons, :func:`_segment_threat_penalty` the threat ranges (when some range is
    positive); those tests are elementwise, so the circles of both go through one
    :func:`segments_within` (one ``shapely.dwithin`` call). Only for segments where :func:`direct_tests` holds
    (or batches of such segments, each of which would).

    Parameters
    ----------
    a, b : ndarray, shape (S, 2)
        Segment ends, metres.

    Returns
    -------
    nfz : ndarray of bool, shape (S,)
        The segment touches an inflated no-fly zone.
    threat_hit : ndarray of bool, shape (S, T), or None
        The segment touches each threat range (``None``: no range is positive).
    """
    inf, th = obst.inflated, obst.threats
    nfz = np.zeros(len(a), dtype=bool)
    if len(a) == 0:
        return nfz, None
    zones_on = bool(len(inf.radii_m) and inf.radii_m.max() > 0)
    threats_on = bool(len(th.radii_m) and th.radii_m.max() > 0)
    hit = None
    if zones_on or threats_on:
        sets = [z for z, on in ((inf, zones_on), (th, threats_on)) if on]
        h = segments_within(a, b, np.concatenate([z.centres_m for z in sets]),
                            np.concatenate([z.radii_m for z in sets]))
        nz = len(inf.radii_m) if zones_on else 0
        if zones_on:
            nfz = h[:, :nz].any(axis=1)
        if threats_on:
            hit = h[:, nz:]
    # Without polygons there is nothing to add (and no arrays to make for it).
    return (nfz | inf.polygons_blocked(a, b) if len(inf.polygons) else nfz), hit


def costs_from_tests(length: np.ndarray, nfz: np.ndarray, threat_hit: np.ndarray | None,
                     obst: Obstacles, penalty: float) -> np.ndarray:
    """Eq. 4's cost per edge from :func:`segment_tests`, as :func:`edge_costs` adds it up.

    Parameters
    ----------
    length : ndarray, shape (S,)
        Edge lengths, metres.
    nfz, threat_hit
        As :func:`segment_tests` returns them.
    """
    cost = np.where(nfz, length * NFZ_FACTOR, length)
    if obst.threats.empty or not len(length):
        return cost
    out = np.zeros(len(length))
    if threat_hit is not None:
        # Threat by threat, the order in which threat_penalty adds them.
        for t in range(threat_hit.shape[1]):
            out = out + np.where(threat_hit[:, t], penalty * obst.threat_pok[t], 0.0)
    return cost + out


def _segment_threat_penalty(a: np.ndarray, b: np.ndarray, obst: Obstacles, penalty: float) -> np.ndarray:
    """Eq. 3's penalty per segment: :func:`threat_penalty` of the segments' lines.

    Few segment-threat pairs are tested directly with ``shapely.dwithin`` (as in
    :meth:`ZoneSet.hits`); the penalties are added threat by threat, the order in which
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
