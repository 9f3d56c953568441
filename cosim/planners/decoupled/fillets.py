"""Fillets at the corners of a shortened path (``fillet_path.m``), kept out of the true zones.

At a corner turning by ``theta`` the circle of radius ``R`` touches both legs ``R tan(theta/2)``
from the vertex (the law-of-cosines construction of ``fillet_path.m``: its ``alpha`` is the
interior angle ``pi - theta``). The thesis replaced the corner by the chord between the two
tangent points; here the arc itself is part of the path, so what is flown is what is costed.

Two things the thesis did not handle are resolved and reported:

- legs too short for two neighbouring tangent lengths: the tangent lengths are shared in
  proportion and the turn radius at those corners is reduced;
- an arc that would enter a true no-fly zone (the arc cuts the corner towards the zone the
  path turns around): the corner is first moved outward along its bisector (a flyable detour
  whose new legs still clear the inflated zones); only if no such detour exists is the turn
  radius reduced until the arc clears the zone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import shapely

from cosim.planners.decoupled.fillet_geometry import (
    Fillets,
    bisector_moves,
    build_path,
    clean_polylines,
    fillet_batch,
    short_leg_notes,
)
from cosim.planners.decoupled.obstacles import Obstacles
from cosim.planners.decoupled.pieces import Pieces, arcs_pieces, zone_hits
from cosim.planners.path import Arc, Path

#: Outward corner moves tried for a detour, as multiples of the turn radius.
DETOUR_STEPS = (0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0)
#: Longest chord step of an arc in its polygon test, metres (a quarter of the arc at most).
ARC_TEST_STEP_M = 0.25


def _arc_points(arc: Arc) -> np.ndarray:
    """The arc sampled for its polygon test."""
    return arc.sample(min(ARC_TEST_STEP_M, max(arc.length_m / 4, 1e-3)))


def _bad_arcs(arcs: list[Arc | None], obst: Obstacles) -> list[tuple[int, int]]:
    """(corner, zone) for every arc that enters a true zone (the first zone found for it)."""
    return _bad_arcs_many([arcs], obst)[0]


def _bad_arcs_many(arc_lists: list[list[Arc | None]], obst: Obstacles) -> list[list[tuple[int, int]]]:
    """:func:`_bad_arcs` of each list of arcs, all arcs tested in one query: exactly against
    the circles (:mod:`.pieces`), sampled (:func:`_arc_points`) against the polygons."""
    idx = [(q, j) for q, arcs in enumerate(arc_lists) for j, a in enumerate(arcs) if a is not None]
    out: list[list[tuple[int, int]]] = [[] for _ in arc_lists]
    if not idx or obst.true.empty:
        return out
    flat: list[Arc] = [arc_lists[q][j] for q, j in idx]  # type: ignore[misc]
    gi, zi = zone_hits(obst.true, arcs_pieces(flat), lambda: _arc_lines(flat))
    first: dict[tuple[int, int], int] = {}
    # Sorted by arc, then zone: the first pair of an arc names its first zone.
    for g, z in zip(gi.tolist(), zi.tolist(), strict=True):
        first.setdefault(idx[g], z)
    for (q, j), z in sorted(first.items()):
        out[q].append((j, z))
    return out


def _arc_lines(arcs: list[Arc]) -> np.ndarray:
    """The arcs sampled (:func:`_arc_points`) as shapely lines, for the polygon test."""
    pts = [_arc_points(a) for a in arcs]
    return shapely.linestrings(np.concatenate(pts), indices=np.repeat(np.arange(len(pts)), [len(p) for p in pts]))


def fillet(points_m: np.ndarray, radius_m: float, obst: Obstacles) -> tuple[Path, list[str], np.ndarray]:
    """Fillet every corner of a shortened polyline at ``radius_m``, clear of the true zones.

    Parameters
    ----------
    points_m : ndarray, shape (n, 2)
        The shortened polyline (its legs clear the inflated zones).
    radius_m : float
        Minimum turn radius, metres.
    obst : Obstacles

    Returns
    -------
    path : Path
    notes : list of str
        Detours and reduced turn radii, in words.
    points : ndarray
        The polyline finally filleted (with any detour corners).
    """
    f = fillet_many([points_m], radius_m, obst)[0]
    return f.path(), list(f.notes), f.points_m


@dataclass(frozen=True)
class Filleted:
    """One polyline filleted: row ``index`` of the batch ``fillets`` (its path made on
    demand), the notes on it and the polyline finally filleted (with any detour corners)."""

    fillets: Fillets
    index: int
    notes: tuple[str, ...]
    points_m: np.ndarray

    def path(self) -> Path:
        return self.fillets.path(self.index)


def fillet_many(polylines_m: list[np.ndarray], radius_m: float, obst: Obstacles) -> list[Filleted]:
    """:func:`fillet` of every polyline; the first zone test of all their arcs together
    (most need no other), the paths kept as one batch's arrays (:class:`.Fillets`)."""
    cleaned = clean_polylines(polylines_m)
    radii = [np.full(max(len(p) - 2, 0), float(radius_m)) for p in cleaned]
    fl = fillet_batch(cleaned, radii)
    notes: list[list[str]] = []
    redo = []
    for k, bad in enumerate(_bad_corners(fl, obst)):
        if bad:
            redo.append(k)
            # The rounds move corners and set radii: the polyline is built again below.
            nts, cleaned[k] = _resolved(cleaned[k], radii[k], bad, radius_m, obst)
        else:
            c0, c1 = int(fl.corner_at[k]), int(fl.corner_at[k + 1])
            nts = short_leg_notes(cleaned[k], radii[k], fl.radius_m[c0:c1], radius_m)
        notes.append(nts)
    refs = [(fl, k) for k in range(len(cleaned))]
    if redo:
        again = fillet_batch([cleaned[k] for k in redo], [radii[k] for k in redo])
        for i, k in enumerate(redo):
            refs[k] = (again, i)
    return [Filleted(f, i, tuple(n), p) for (f, i), n, p in zip(refs, notes, cleaned, strict=True)]


def _bad_corners(fl: Fillets, obst: Obstacles) -> list[list[tuple[int, int]]]:
    """:func:`_bad_arcs` of every polyline of a batch, from its arrays (Arc objects made only
    for a polygon test)."""
    out: list[list[tuple[int, int]]] = [[] for _ in fl.polys]
    arcs = np.flatnonzero(fl.arc_on)
    if not len(arcs) or obst.true.empty:
        return out
    pc = Pieces(len(arcs), np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0, dtype=int), fl.centre_m[arcs],
                fl.radius_m[arcs], fl.start_rad[arcs], fl.sweep_rad[arcs], np.arange(len(arcs)))
    gi, zi = zone_hits(obst.true, pc, lambda: _arc_lines([fl.arc(int(c)) for c in arcs]))  # type: ignore[misc]
    owner = np.repeat(np.arange(len(fl.polys)), np.diff(fl.corner_at))
    first: dict[int, int] = {}
    # Sorted by arc, then zone: the first pair of an arc names its first zone.
    for g, z in zip(gi.tolist(), zi.tolist(), strict=True):
        first.setdefault(int(arcs[g]), z)
    for c, z in sorted(first.items()):
        k = int(owner[c])
        out[k].append((c - int(fl.corner_at[k]), z))
    return out


def _resolved(p: np.ndarray, radii: np.ndarray, bad: list[tuple[int, int]], radius_m: float,
              obst: Obstacles) -> tuple[list[str], np.ndarray]:
    """The rounds of :func:`fillet` after the first build of a polyline's path (``bad``, not
    empty: its arcs that enter a true zone): the notes and the polyline finally filleted,
    with ``radii`` (changed in place) the radii wanted at its corners."""
    notes: list[str] = []
    used = np.zeros(0)
    # Each round resolves the first corner whose arc enters a zone: a detour keeps its radius
    # (and every later round sees the new polyline), a bisection reduces it.
    for _ in range(3 * len(radii) + 2):
        if not bad:
            break
        j, z = bad[0]
        v = p[j + 1]
        zid = obst.zone_ids[z]
        moved = _detour(p, radii, j, obst)
        if moved is not None:
            extra, p = moved
            notes.append(f"fillet at ({v[0]:.1f}, {v[1]:.1f}) m would enter {zid}: corner moved "
                         f"{extra:.2f} m outward (detour)")
        else:
            r = _largest_clear_radius(p, radii, j, obst)
            radii[j] = r
            notes.append(f"fillet at ({v[0]:.1f}, {v[1]:.1f}) m would enter {zid}: turn radius "
                         f"reduced to {r:.2f} m (below the {radius_m:g} m minimum)")
        _, arcs, used = build_path(p, radii)
        bad = _bad_arcs(arcs, obst)
    else:
        # Out of attempts: the corners whose arcs still enter a zone stay sharp (their legs
        # clear the inflated zones, so the corner itself is outside every zone).
        for j, z in bad:
            radii[j] = 0.0
            v = p[j + 1]
            notes.append(f"fillet at ({v[0]:.1f}, {v[1]:.1f}) m would enter {obst.zone_ids[z]}: "
                         "flown as a sharp corner")
        _, _, used = build_path(p, radii)
    notes.extend(short_leg_notes(p, radii, used, radius_m))
    return notes, p


def _detour(p: np.ndarray, radii: np.ndarray, j: int, obst: Obstacles) -> tuple[float, np.ndarray] | None:
    """Move corner ``j`` outward along its bisector, the smallest of :data:`DETOUR_STEPS`
    whose two new legs clear the inflated zones and whose arcs (this corner's and its
    neighbours') clear the true zones; ``None`` if no step does."""
    r = float(radii[j])
    deltas = [k * r for k in DETOUR_STEPS]
    found = bisector_moves(p, j, deltas)
    if found is None:
        return None
    a, c, moved = found
    n = len(moved)
    legs_blocked = obst.inflated.blocked(np.vstack([np.repeat(a[None], n, 0), moved]),
                                         np.vstack([moved, np.repeat(c[None], n, 0)]))
    step_blocked = legs_blocked[:n] | legs_blocked[n:]
    for delta, w, blocked in zip(deltas, moved, step_blocked.tolist(), strict=True):
        if blocked:
            continue
        q = p.copy()
        q[j + 1] = w
        _, arcs, _ = build_path(q, radii)
        if not _bad_arcs(arcs[max(0, j - 1):j + 2], obst):
            return delta, q
    return None


def _largest_clear_radius(p: np.ndarray, radii: np.ndarray, j: int, obst: Obstacles) -> float:
    """Bisection for the largest radius at corner ``j`` whose arc clears the true zones."""
    lo, hi = 0.0, float(radii[j])
    trial = radii.copy()
    for _ in range(20):
        mid = 0.5 * (lo + hi)
        trial[j] = mid
        _, arcs, _ = build_path(p, trial)
        if _bad_arcs([arcs[j]], obst):
            hi = mid
        else:
            lo = mid
    return lo
