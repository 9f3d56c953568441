"""The final check of filleted paths (no true zone entered, legs clear of the inflated
zones) and their updated cost (length plus Eq. 3's threat penalty), from the fillets'
arrays: a path is made only when asked for."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from cosim.planners.decoupled.costs import path_costs
from cosim.planners.decoupled.fillets import Filleted, fillet_many
from cosim.planners.decoupled.obstacles import Obstacles
from cosim.planners.decoupled.pieces import Pieces, concat_pieces, pieces_of, touched
from cosim.planners.path import Path, Segment

#: Largest step between the points of a sampled arc in the polygon check, metres.
CHECK_ARC_STEP_M = 0.25


@dataclass(frozen=True)
class Checked:
    """One polyline filleted after its lead and checked.

    Attributes
    ----------
    make_path : callable
        Makes the path (lead segments, then the fillets' lines and arcs).
    notes : list of str
        The fillet notes.
    points_m : ndarray
        The polyline filleted.
    bad : bool
        Whether the check failed.
    length_m : float
        The path's length (:attr:`Path.length_m`, the same sum).
    cost : float
        Length plus Eq. 3's threat penalty.
    """

    make_path: Callable[[], Path]
    notes: list[str]
    points_m: np.ndarray
    bad: bool
    length_m: float
    cost: float


def _joined(lead: tuple[Segment, ...], f: Filleted) -> Callable[[], Path]:
    return lambda: Path(lead + f.path().segments) if lead else f.path()


def fillet_and_check(polylines_m: list[np.ndarray], leads: list[tuple[Segment, ...]], radius_m: float,
                     obst: Obstacles, penalty: float) -> list[Checked]:
    """:func:`.fillets.fillet_many` of the polylines, each path after its lead segments (the
    roll-in and turn of :mod:`.start`, or none), then the check and cost of those paths
    (:func:`check_and_cost`) with their filleted polylines, from the fillets' arrays."""
    if not polylines_m:
        return []
    done = fillet_many(polylines_m, radius_m, obst)
    makers = [_joined(lead, f) for lead, f in zip(leads, done, strict=True)]
    pc, lengths = _pieces_and_lengths(leads, done)
    bad, costs = check_and_cost(pc, lengths, obst, penalty, makers, [f.points_m for f in done])
    return [Checked(m, list(f.notes), f.points_m, bool(b), float(n), float(c))
            for m, f, b, n, c in zip(makers, done, bad, lengths, costs, strict=True)]


def _pieces_and_lengths(leads: list[tuple[Segment, ...]], done: list[Filleted]) -> tuple[Pieces, np.ndarray]:
    """Every path's lines and arcs (its lead's, then its fillets'), and its length summed as
    :attr:`Path.length_m` sums it: segment by segment in order (a row of lead lengths, then
    the fillet slots, zeros where there is no segment, accumulated left to right)."""
    n = len(done)
    parts = [pieces_of(leads)]
    lead_len = [[s.length_m for s in lead] for lead in leads]
    width = max((len(x) for x in lead_len), default=0)
    slots: list[tuple[int, np.ndarray]] = []
    for fl in {id(f.fillets): f.fillets for f in done}.values():
        rows = [q for q, f in enumerate(done) if f.fillets is fl]
        polyline_of = np.full(len(fl.polys), -1)
        polyline_of[[done[q].index for q in rows]] = rows
        parts.append(fl.pieces(polyline_of, n))
        slots.extend((q, fl.slot_length_m[fl.slot_at[done[q].index]:fl.slot_at[done[q].index + 1]]) for q in rows)
    span = max((len(row) for _, row in slots), default=0)
    table = np.zeros((n, width + span))
    for q, x in enumerate(lead_len):
        table[q, :len(x)] = x
    for q, row in slots:
        table[q, width:width + len(row)] = row
    lengths = np.add.accumulate(table, axis=1)[:, -1] if table.shape[1] else np.zeros(n)
    return concat_pieces(parts, n), lengths


def check_and_cost(pc: Pieces, lengths_m: np.ndarray, obst: Obstacles, penalty: float,
                   makers: list[Callable[[], Path]], polylines: list[np.ndarray] | None = None
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Whether each path (its lines and arcs ``pc``) touches a true zone (circles exactly,
    :mod:`.pieces`; polygons against the path made by ``makers`` with its arcs sampled every
    :data:`CHECK_ARC_STEP_M`), and its cost (:func:`.costs.path_costs`).

    ``polylines`` (each path's filleted polyline) adds the test of their legs against the
    inflated zones: a path with a leg through an inflated zone counts as touching.
    """
    bad = touched(obst.true, pc,
                  lambda: np.array([m().linestring(arc_step_m=CHECK_ARC_STEP_M) for m in makers], dtype=object))
    if polylines is not None:
        a = np.concatenate([q[:-1] for q in polylines] + [np.zeros((0, 2))])
        b = np.concatenate([q[1:] for q in polylines] + [np.zeros((0, 2))])
        owner = np.arange(len(polylines)).repeat([max(len(q) - 1, 0) for q in polylines])
        bad[owner[obst.inflated.blocked(a, b)]] = True
    return bad, path_costs(lengths_m, obst, penalty, pc)
