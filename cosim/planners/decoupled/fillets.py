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

import math

import numpy as np
import shapely

from cosim.planners.decoupled import fillet_geometry
from cosim.planners.decoupled.distances import points_within
from cosim.planners.decoupled.fillet_geometry import (
    bisector_moves,
    build_lists,
    build_path,
    clean_polyline,
    clean_polylines,  # noqa: F401 (part of this module's API)
    cleaned_lists,
    short_leg_notes,
)
from cosim.planners.decoupled.obstacles import DIRECT_PAIRS, Obstacles
from cosim.planners.decoupled.path_samples import arc_samples
from cosim.planners.path import Arc, Path

#: The point-by-point cleaning, the reference of clean_polyline (under its old name here).
_clean_polyline_loop = fillet_geometry._clean_polyline_loop
#: Outward corner moves tried for a detour, as multiples of the turn radius.
DETOUR_STEPS = (0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0)
#: Detour steps built and tested together, smallest first.
DETOUR_BATCH = 4


def _arc_line(arc: Arc) -> shapely.LineString:
    return shapely.linestrings(arc.sample(min(0.25, max(arc.length_m / 4, 1e-3))))


def _near_zone(arcs: list[Arc], obst: Obstacles) -> np.ndarray:
    """Whether each arc can touch a true zone at all (a conservative test).

    A sampled arc (points on the arc and chords between them) stays in the disc of its
    circle, so an arc whose circle is clear of every zone's circle, and whose circle's
    bounding box misses every polygon's bounding box, cannot enter a zone. The slack keeps
    the test conservative against rounding (math.hypot and np.hypot may differ in the last
    bit: an arc so near the limit is farther than the slack from the zone, and the exact
    test it is spared would find it clear).
    """
    t = obst.true
    centres = list(zip(t.centres_m.tolist(), t.radii_m.tolist()))
    boxes = t.polygon_bounds.tolist() if len(t.polygons) else []
    out = []
    for a in arcs:
        cx, cy = a.center_m
        r = a.radius_m
        slack = 1e-9 * (1.0 + r) + 1e-6
        near = any(math.hypot(cx - zx, cy - zy) <= r + zr + slack for (zx, zy), zr in centres)
        if not near and boxes:
            lox, loy, hix, hiy = cx - (r + slack), cy - (r + slack), cx + (r + slack), cy + (r + slack)
            near = any(lox <= b[2] and hix >= b[0] and loy <= b[3] and hiy >= b[1] for b in boxes)
        out.append(near)
    return np.array(out, dtype=bool)


def _arc_hits(arcs: list[Arc], obst: Obstacles) -> tuple[np.ndarray, np.ndarray]:
    """(arc index, zone index) pairs where a sampled arc touches a true zone.

    As ``obst.true.hits`` on the arcs' sampled lines. When the true zones are circles only
    and the problem is small (where ``hits`` tests every pair directly), the sampled lines
    are made from the arcs' samples in one call and tested against the circles in one
    ``shapely.dwithin`` (:func:`.distances.points_within`); the pairs come in the same order,
    arc by arc and circle by circle.
    """
    t = obst.true
    if len(t.polygons) or not len(t.radii_m) or len(arcs) * len(t.radii_m) > DIRECT_PAIRS:
        return t.hits(np.array([_arc_line(a) for a in arcs], dtype=object))
    pts, counts = arc_samples(arcs, first_arc_steps(arcs))
    per_arc = points_within(pts, counts, t.centres_m, t.radii_m)
    gi, ci = np.nonzero(per_arc)
    return gi, t.circle_owner[ci]


def _arc_zone(arc: Arc | None, obst: Obstacles) -> int | None:
    """Index of a true zone the arc enters, or ``None``."""
    if arc is None or obst.true.empty or not _near_zone([arc], obst)[0]:
        return None
    _, zone = _arc_hits([arc], obst)
    return int(zone[0]) if len(zone) else None


def _bad_arcs(arcs: list[Arc | None], obst: Obstacles) -> list[tuple[int, int]]:
    """(corner, zone) for every arc that enters a true zone, tested in one call."""
    idx = [j for j, a in enumerate(arcs) if a is not None]
    if not idx or obst.true.empty:
        return []
    # Only arcs near some zone are sampled and tested.
    near = _near_zone([arcs[j] for j in idx], obst)  # type: ignore[misc]
    idx = [j for j, ok in zip(idx, near) if ok]
    if not idx:
        return []
    gi, zi = _arc_hits([arcs[j] for j in idx], obst)  # type: ignore[misc]
    first: dict[int, int] = {}
    for g, z in zip(gi, zi):
        first.setdefault(idx[int(g)], int(z))
    return sorted(first.items())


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
    p = clean_polyline(points_m)
    notes: list[str] = []
    if len(p) < 3:
        return Path.polyline(p), notes, p
    radii = np.full(len(p) - 2, float(radius_m))
    path, arcs, used = build_path(p, radii)
    return _resolve(p, radii, path, arcs, used, radius_m, obst)


def _resolve(p: np.ndarray, radii: np.ndarray, path: Path, arcs: list[Arc | None], used: np.ndarray,
             radius_m: float, obst: Obstacles, known: dict[Arc, int | None] | None = None
             ) -> tuple[Path, list[str], np.ndarray]:
    """The rest of :func:`fillet` from its first fillets of the cleaned polyline ``p``.

    Detours and reduced radii until no arc enters a true zone, then the notes of corners
    flown below ``radius_m`` because their legs are too short. On a small snapshot every
    arc test here is the direct (elementwise) one, so each arc's answer is kept
    (:class:`ArcZones`, seeded with ``known``) and a detour's steps are tried together
    (:func:`_detour_many`); the answers are those of the arc-by-arc tests.
    """
    t = obst.true
    memo = None
    if (not len(t.polygons) and len(t.radii_m)
            and (len(radii) + 3 * len(DETOUR_STEPS)) * len(t.radii_m) <= DIRECT_PAIRS):
        memo = ArcZones(obst, known)
    notes: list[str] = []
    for _ in range(3 * len(radii) + 2):
        bad = _bad_arcs(arcs, obst) if memo is None else memo.bad(arcs)
        if not bad:
            break
        j, z = bad[0]
        v = p[j + 1]
        zid = obst.zone_ids[z]
        fresh = None
        if memo is None:
            moved = _detour(p, radii, j, obst)
        else:
            found = _detour_many(p, radii, j, obst, memo)
            moved, fresh = (None, None) if found is None else (found[:2], found[2])
        if moved is not None:
            extra = moved[0]
            p = moved[1]
            notes.append(f"fillet at ({v[0]:.1f}, {v[1]:.1f}) m would enter {zid}: corner moved "
                         f"{extra:.2f} m outward (detour)")
        else:
            r = _largest_clear_radius(p, radii, j, obst)
            radii[j] = r
            notes.append(f"fillet at ({v[0]:.1f}, {v[1]:.1f}) m would enter {zid}: turn radius "
                         f"reduced to {r:.2f} m (below the {radius_m:g} m minimum)")
        # A detour found by _detour_many comes built already, exactly as here.
        path, arcs, used = fresh if fresh is not None else build_path(p, radii)
    else:
        # Out of attempts: the corners whose arcs still enter a zone stay sharp (their legs
        # clear the inflated zones, so the corner itself is outside every zone).
        for j, z in (_bad_arcs(arcs, obst) if memo is None else memo.bad(arcs)):
            radii[j] = 0.0
            v = p[j + 1]
            notes.append(f"fillet at ({v[0]:.1f}, {v[1]:.1f}) m would enter {obst.zone_ids[z]}: "
                         "flown as a sharp corner")
        path, arcs, used = build_path(p, radii)
    notes.extend(short_leg_notes(p, radii, used, radius_m))
    return path, notes, p


class ArcZones:
    """The first true zone each arc enters (``None``: none), tested when first asked for and
    kept, for the arcs of one path's resolution (the same arcs come back after each change).

    An arc's answer is :func:`_bad_arcs`' for it: the pre-filter, then :func:`_arc_hits`'
    first zone. Only where those tests are direct, so that the answer does not depend on
    the other arcs tested in the same call.
    """

    def __init__(self, obst: Obstacles, known: dict[Arc, int | None] | None = None) -> None:
        self.obst = obst
        self.zone: dict[Arc, int | None] = dict(known or {})

    def of(self, arcs: list[Arc | None]) -> list[int | None]:
        """The zone of each arc (``None`` for no arc), the unknown ones tested in one call."""
        todo = list(dict.fromkeys(a for a in arcs if a is not None and a not in self.zone))
        if todo:
            near = _near_zone(todo, self.obst)
            sel = [a for a, ok in zip(todo, near) if ok]
            for a, ok in zip(todo, near):
                if not ok:
                    self.zone[a] = None
            if sel:
                gi, zi = _arc_hits(sel, self.obst)
                first: dict[int, int] = {}
                for g, z in zip(gi.tolist(), zi.tolist()):
                    first.setdefault(g, z)
                for i, a in enumerate(sel):
                    self.zone[a] = first.get(i)
        return [None if a is None else self.zone[a] for a in arcs]

    def bad(self, arcs: list[Arc | None]) -> list[tuple[int, int]]:
        """:func:`_bad_arcs` of ``arcs``: (corner, zone) of every arc entering a zone."""
        return [(j, z) for j, z in enumerate(self.of(arcs)) if z is not None]


def fillet_many(polylines_m: list[np.ndarray], radius_m: float,
                obst: Obstacles) -> list[tuple[Path, list[str], np.ndarray]]:
    """:func:`fillet` of every polyline, the first arc test of all of them in one call.

    Most paths' first fillets clear every zone, so one zone test of all their arcs
    replaces one per path (its fixed cost dominates on small snapshots). Only when that
    batch takes the direct numpy test (circles only, few pairs; the per-path tests would
    take it too, and it is elementwise, so the answers are the same) is it batched; a path
    with an arc entering a zone resumes :func:`fillet` from its first fillets, and every
    path goes through :func:`fillet` when the batch is not taken.

    Parameters
    ----------
    polylines_m : list of ndarray, shape (n, 2)
    radius_m : float
    obst : Obstacles

    Returns
    -------
    list of (Path, list of str, ndarray)
        As :func:`fillet` of each polyline.
    """
    done, built = first_fillets(polylines_m, radius_m)
    return fillets_from(done, built, polylines_m, radius_m, obst)


#: A polyline's first fillets: (index, cleaned polyline, radii, path, arcs, radii used).
Built = tuple[int, np.ndarray, list[float], Path, list[Arc | None], np.ndarray]


def first_fillets(polylines_m: list[np.ndarray], radius_m: float
                  ) -> tuple[list[tuple[Path, list[str], np.ndarray] | None], list[Built]]:
    """Cleaned polylines and their fillets at ``radius_m``, all built together.

    Returns the final result of each polyline too short for a corner (``None`` for the
    others) and the first fillets of the others.
    """
    done: list[tuple[Path, list[str], np.ndarray] | None] = [None] * len(polylines_m)
    todo = []
    for k, (p, q) in enumerate(cleaned_lists(polylines_m)):
        if len(p) < 3:
            done[k] = (Path.polyline(p), [], p)
        else:
            todo.append((k, p, q, [float(radius_m)] * (len(p) - 2)))
    first = build_lists([t[2] for t in todo], [t[3] for t in todo])
    return done, [(k, p, radii, path, arcs, used) for (k, p, _, radii), (path, arcs, used) in zip(todo, first)]


def first_arcs(built: list[Built], obst: Obstacles) -> tuple[list[Arc], list[int]] | None:
    """The first fillets' arcs that need the zone test, with the index (into ``built``) of
    the path each belongs to; ``None`` when the test is not batched (see
    :func:`fillet_many`)."""
    t = obst.true
    tested = [a for b in built for a in b[4] if a is not None]
    if (t.empty or not tested or len(t.polygons) or not len(t.radii_m)
            or len(tested) * len(t.radii_m) > DIRECT_PAIRS):
        return None
    owner = [r for r, b in enumerate(built) for a in b[4] if a is not None]
    sel = [i for i, ok in enumerate(_near_zone(tested, obst).tolist()) if ok]
    return [tested[i] for i in sel], [owner[i] for i in sel]


def _first_zones(arcs: list[Arc], gi: list[int], zi: list[int]) -> dict[Arc, int | None]:
    """Each arc's first zone from :func:`_arc_hits`' pairs (``None``: it enters none)."""
    first: dict[int, int] = {}
    for g, z in zip(gi, zi):
        first.setdefault(g, z)
    return {a: first.get(i) for i, a in enumerate(arcs)}


def first_arc_steps(arcs: list[Arc]) -> list[float]:
    """The sampling step of each arc in its zone test, metres."""
    return [min(0.25, max(a.length_m / 4, 1e-3)) for a in arcs]


def fillets_from(done: list[tuple[Path, list[str], np.ndarray] | None], built: list[Built],
                 polylines_m: list[np.ndarray], radius_m: float, obst: Obstacles,
                 hit: list[bool] | None = None, known: dict[Arc, int | None] | None = None
                 ) -> list[tuple[Path, list[str], np.ndarray]]:
    """The rest of :func:`fillet_many` from :func:`first_fillets`.

    ``hit`` may say which built paths have a first arc entering a true zone (the batched
    test of :func:`first_arcs`' arcs, done elsewhere, with ``known`` the first zone each of
    those arcs enters, see :func:`_first_zones`); otherwise it is done here.
    """
    out = list(done)
    if hit is None:
        found = first_arcs(built, obst)
        if found is None:
            for k, _, _, _, _, _ in built:
                out[k] = fillet(polylines_m[k], radius_m, obst)
            return out  # type: ignore[return-value]
        arcs, owner = found
        hit = [False] * len(built)
        known = {}
        if arcs:
            gi, zi = _arc_hits(arcs, obst)
            for g in gi.tolist():
                hit[owner[g]] = True
            known = _first_zones(arcs, gi.tolist(), zi.tolist())
    for r, (k, p, radii, path, arcs, used) in enumerate(built):
        if hit[r]:
            # Resumed from the fillets already built: what fillet would do next.
            out[k] = _resolve(p, np.array(radii), path, arcs, used, radius_m, obst, known)
        else:
            out[k] = (path, short_leg_notes(p, radii, used, radius_m), p)
    return out  # type: ignore[return-value]


def _detour_steps(p: np.ndarray, radii: np.ndarray, j: int
                  ) -> tuple[list[float], list[float], list[float], list[tuple[float, float]]] | None:
    """Corner ``j``'s neighbours, and the distances and points of its outward detour steps
    (along the bisector away from the turn), or ``None`` for a straight corner."""
    r = float(radii[j])
    deltas = [k * r for k in DETOUR_STEPS]
    found = bisector_moves(p, j, deltas)
    return None if found is None else (found[0], found[1], deltas, found[2])


def _detour(p: np.ndarray, radii: np.ndarray, j: int, obst: Obstacles) -> tuple[float, np.ndarray] | None:
    """Move corner ``j`` outward until its arc clears the true zones, or ``None``."""
    steps = _detour_steps(p, radii, j)
    if steps is None:
        return None
    a, c, deltas, moved = steps
    infl = obst.inflated
    if 2 * len(moved) * len(infl.radii_m) <= DIRECT_PAIRS:
        # Both legs of every step in one call: it takes the direct (elementwise) test, as
        # each step's own call would, so the same steps are blocked.
        starts = np.array([x for w in moved for x in (a, w)])
        ends = np.array([x for w in moved for x in (w, c)])
        step_blocked = infl.blocked(starts, ends).reshape(-1, 2).any(axis=1)
    else:
        step_blocked = None
    for s, (delta, w) in enumerate(zip(deltas, moved)):
        q = p.copy()
        q[j + 1] = w
        if step_blocked is not None:
            if step_blocked[s]:
                continue
        elif infl.blocked(np.array([a, q[j + 1]]), np.array([q[j + 1], c])).any():
            continue
        _, arcs, _ = build_path(q, radii)
        if _all_clear(arcs[max(0, j - 1):j + 2], obst):
            return delta, q
    return None


def _detour_many(p: np.ndarray, radii: np.ndarray, j: int, obst: Obstacles, memo: ArcZones
                 ) -> tuple[float, np.ndarray, tuple[Path, list[Arc | None], np.ndarray]] | None:
    """:func:`_detour` with every step built in one batch and their arcs tested in one call
    (through ``memo``); the first step whose legs and arcs are clear, as :func:`_detour`
    finds it, with its fillets."""
    steps = _detour_steps(p, radii, j)
    if steps is None:
        return None
    a, c, deltas, moved = steps
    infl = obst.inflated
    if 2 * len(moved) * len(infl.radii_m) > DIRECT_PAIRS:
        found = _detour(p, radii, j, obst)
        return None if found is None else (found[0], found[1], build_path(found[1], radii))
    # Both legs of every step in one call, as in _detour: step s's legs are rows 2s, 2s + 1.
    legs = np.array([(*a, *w, *w, *c) for w in moved], dtype=float).reshape(-1, 4)
    blocked = infl.blocked(legs[:, :2], legs[:, 2:]).tolist()
    free = [s for s in range(len(moved)) if not (blocked[2 * s] or blocked[2 * s + 1])]
    rows, rad = p.tolist(), radii.tolist()
    # The small moves first: most detours end there, and the larger ones are only built
    # when none of those clears.
    for steps in (free[:DETOUR_BATCH], free[DETOUR_BATCH:]):
        built = build_lists([rows[:j + 1] + [list(moved[s])] + rows[j + 2:] for s in steps], [rad] * len(steps))
        windows = [b[1][max(0, j - 1):j + 2] for b in built]
        memo.of([x for w in windows for x in w])
        for s, b, w in zip(steps, built, windows):
            if all(z is None for z in memo.of(w)):
                q = p.copy()
                q[j + 1] = moved[s]
                return deltas[s], q, b
    return None


def _all_clear(arcs: list[Arc | None], obst: Obstacles) -> bool:
    """Whether no arc enters a true zone: ``all(_arc_zone(a, obst) is None for a in arcs)``.

    The arcs are tested in one call when that call takes the direct numpy test (circles
    only, few pairs), as each single-arc call would; the test is elementwise, so the answer
    is the same. Otherwise arc by arc.
    """
    t = obst.true
    live = [a for a in arcs if a is not None]
    if not live or t.empty:
        return True
    if len(t.polygons) or not len(t.radii_m) or len(live) * len(t.radii_m) > DIRECT_PAIRS:
        return all(_arc_zone(a, obst) is None for a in arcs)
    near = _near_zone(live, obst)
    if not near.any():
        return True
    gi, _ = _arc_hits([a for a, ok in zip(live, near) if ok], obst)
    return len(gi) == 0


def _largest_clear_radius(p: np.ndarray, radii: np.ndarray, j: int, obst: Obstacles) -> float:
    """Bisection for the largest radius at corner ``j`` whose arc clears the true zones."""
    lo, hi = 0.0, float(radii[j])
    trial = radii.copy()
    for _ in range(20):
        mid = 0.5 * (lo + hi)
        trial[j] = mid
        _, arcs, _ = build_path(p, trial)
        if _arc_zone(arcs[j], obst) is None:
            lo = mid
        else:
            hi = mid
    return lo
