"""The scenario reduced to the numbers the MILP builders need.

Field bounds (the thesis's ``posmax``): Appendix D bounds every position to 0..70 m on a
50 m field that starts at 0. The thesis gives no rule; it is reconstructed here as
``[xmin, xmax + 20]`` (and the same for y), which is exactly 0..70 for the thesis field.
The improved formulation keeps a 20 m margin on every side instead, so a UAV at any edge
has room to turn (the 6.5 m turn radius fits well inside it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from cosim.errors import NoPlanError
from cosim.planners.combined.bounds import StepBoxes, polygon_vertex_speed, step_boxes
from cosim.planners.combined.discretise import PointMass, point_mass
from cosim.planners.combined.zones import ConvexPiece, circumscribed, expand, zone_pieces
from cosim.scenario.model import CombinedOptions, PolygonZone, Scenario

#: Margin beyond the battlefield's far edges (the reconstruction of ``posmax``), metres.
POSMAX_MARGIN_M = 20.0
#: Faces of the polygon that replaces a circle (zones and threat ranges) in ``improved``.
CIRCLE_SIDES = 8
#: Largest model the combined planner builds, columns and rows. Checked on a lower bound of
#: the size before anything is built (:func:`check_size`). At 200 targets, 4 UAVs and 20 steps
#: (19k columns, 71k rows) HiGHS found no plan in 20 s and overran its own time limit by
#: 14 s on a loaded 2-core machine; m1 at 30 steps (4.9k columns, 11.8k rows) is well inside.
MAX_MODEL_COLUMNS = 10_000
MAX_MODEL_ROWS = 50_000
#: Safety margin the improved formulation keeps from every zone face, metres: it absorbs
#: HiGHS's feasibility tolerance (1e-6 relative on rows scaled by the big-M).
ZONE_MARGIN_M = 0.01


@dataclass(frozen=True)
class Problem:
    """What the builders read.

    Attributes
    ----------
    uav_ids, target_ids : tuple of str
    p0_m, v0_mps : ndarray, shape (Nv, 2)
        Initial positions (m) and velocities (m/s).
    targets_m : ndarray, shape (Nw, 2)
    values : ndarray, shape (Nw,)
    pieces : tuple of ConvexPiece
        The zones as the formulation avoids them.
    threat_pieces : tuple of (ConvexPiece, float)
        Threat ranges (circumscribing polygons) with their POK (improved only).
    field_lo_m, field_hi_m : ndarray, shape (2,)
        Position bounds of the model.
    steps : int
        Nt.
    pm : PointMass
    boxes : StepBoxes
        Implied per-step bounds.
    options : CombinedOptions
    vmin_mps : float
        Speed floor of the improved formulation (0 for none).
    turn_accel_mps2 : float or None
        With ``turn_radius_m``: the lateral acceleration of the tightest turn,
        ``vmax^2 / turn_radius`` (:mod:`.state_rows`).
    """

    uav_ids: tuple[str, ...]
    target_ids: tuple[str, ...]
    p0_m: np.ndarray
    v0_mps: np.ndarray
    targets_m: np.ndarray
    values: np.ndarray
    pieces: tuple[ConvexPiece, ...]
    threat_pieces: tuple[tuple[ConvexPiece, float], ...]
    field_lo_m: np.ndarray
    field_hi_m: np.ndarray
    steps: int
    pm: PointMass
    boxes: StepBoxes
    options: CombinedOptions
    vmin_mps: float = 0.0
    turn_accel_mps2: float | None = None

    @property
    def nv(self) -> int:
        return len(self.uav_ids)

    @property
    def nw(self) -> int:
        return len(self.target_ids)

    @cached_property
    def visit_ub(self) -> np.ndarray:
        """:func:`visit_upper_bounds`, computed once per problem."""
        return visit_upper_bounds(self)

    @property
    def vmax_poly_mps(self) -> float:
        """Top speed the velocity polygon allows (its circumradius), m/s."""
        return polygon_vertex_speed(self.options.vmax_mps, self.options.polygon_sides)


def prepare(scenario: Scenario, options: CombinedOptions | None = None) -> Problem:
    """Reduce ``scenario`` to a :class:`Problem` for its combined options (or ``options``)."""
    o = options if options is not None else scenario.planner.combined
    bf = scenario.battlefield
    if o.formulation == "thesis":
        lo = np.array([bf.xmin_m, bf.ymin_m])
        hi = np.array([bf.xmax_m, bf.ymax_m]) + POSMAX_MARGIN_M
    else:
        lo = np.array([bf.xmin_m, bf.ymin_m]) - POSMAX_MARGIN_M
        hi = np.array([bf.xmax_m, bf.ymax_m]) + POSMAX_MARGIN_M
    pieces: list[ConvexPiece] = []
    for z in scenario.nfz:
        if z.appears_s > 0.0:
            continue  # a pop-up zone is unknown when this plan is made
        zp = zone_pieces(z, o.formulation, CIRCLE_SIDES)
        # A polygon split into convex pieces leaves a slit: a point on the line between two
        # pieces is beyond a face of each. Shortest paths find it (seen at 5 mm deep in a
        # wedge), so the pieces overlap by the margin in both formulations; the thesis's
        # own zones (Appendix D's rectangles) are kept exact.
        margin = ZONE_MARGIN_M if o.formulation == "improved" or (isinstance(z, PolygonZone) and len(zp) > 1) else 0.0
        pieces.extend(expand(piece, margin) for piece in zp)
    threats: list[tuple[ConvexPiece, float]] = []
    if o.formulation == "improved" and o.threat_cost > 0.0:
        for th in scenario.threats:
            if th.appears_s == 0.0 and th.pok > 0.0:
                threats.append((circumscribed(th.id, th.position_m, th.range_m, CIRCLE_SIDES), th.pok))
    pm = point_mass(float(o.dt_s), float(o.mass_kg))
    p0 = np.array([u.position_m for u in scenario.uavs], float)
    v0 = np.array([u.velocity_mps for u in scenario.uavs], float)
    known = [t for t in scenario.targets if t.appears_s == 0.0]
    boxes = step_boxes(p0, v0, o.time_steps, pm, o.vmax_mps, o.fmax_n, lo, hi)
    vmin, turn = _state_limits(o)
    return Problem(
        uav_ids=tuple(u.id for u in scenario.uavs),
        target_ids=tuple(t.id for t in known),
        p0_m=p0, v0_mps=v0,
        targets_m=np.array([t.position_m for t in known], float).reshape(-1, 2),
        values=np.array([t.value for t in known], float),
        pieces=tuple(pieces), threat_pieces=tuple(threats),
        field_lo_m=lo, field_hi_m=hi, steps=int(o.time_steps), pm=pm, boxes=boxes, options=o,
        vmin_mps=vmin, turn_accel_mps2=turn,
    )


def _state_limits(o: CombinedOptions) -> tuple[float, float | None]:
    """(speed floor, turn acceleration) of the improved formulation; see :class:`Problem`."""
    if o.formulation != "improved":
        return 0.0, None
    vmin = float(o.vmin_mps) if o.vmin_mps is not None else 0.0
    if o.turn_radius_m is None:
        return vmin, None
    return vmin, o.vmax_mps ** 2 / o.turn_radius_m


def size_lower_bound(pb: Problem) -> tuple[int, int]:
    """(columns, rows) the model has at least, counted from its main families.

    Per UAV and step, both formulations have a state and a force (6 columns), the dynamics
    (4 rows) and the speed and force polygons (2 M rows), a visit binary per target with
    four big-M rows (Eq. 17) and a binary and a row per zone face (Eq. 16). The improved
    formulation checks both ends of each segment (2 rows per face) and, with a minimum
    speed, adds M binaries and M + 1 rows. The rest of the model only adds to this.
    """
    o = pb.options
    m = o.polygon_sides
    faces = sum(pc.faces for pc in pb.pieces)
    cols, rows = 6 + pb.nw + faces, 4 + 2 * m + 4 * pb.nw + faces
    if o.formulation == "improved":
        rows += faces
        if pb.vmin_mps > 0.0:
            cols, rows = cols + m, rows + m + 1
    per_step = pb.nv * pb.steps
    return per_step * cols, per_step * rows


def check_size(pb: Problem) -> None:
    """Refuse (:class:`~cosim.errors.NoPlanError`) a model over :data:`MAX_MODEL_COLUMNS` or
    :data:`MAX_MODEL_ROWS`, before building it."""
    cols, rows = size_lower_bound(pb)
    if cols > MAX_MODEL_COLUMNS or rows > MAX_MODEL_ROWS:
        raise NoPlanError(
            f"the combined MILP would have at least {cols} columns and {rows} rows ({pb.nw} targets, "
            f"{pb.nv} UAVs, {pb.steps} steps), over its limit of {MAX_MODEL_COLUMNS} columns and "
            f"{MAX_MODEL_ROWS} rows; lower time_steps, plan fewer targets, or use the decoupled planner")


def reach_table(pb: Problem) -> np.ndarray:
    """Farthest distance (m) each UAV can be from its start after t = 1..Nt steps, shape (Nv, Nt).

    Speeds at the steps are bounded by the velocity polygon's circumradius and by the
    per-axis bounds (|v| <= sqrt(2) vmax); the first step starts from the UAV's own speed.
    """
    o = pb.options
    # Scalars in Python (same correctly rounded values as numpy's): this runs before every
    # model build, whose cost is per numpy call.
    top = min(pb.vmax_poly_mps, math.sqrt(2.0) * o.vmax_mps)
    speed0 = np.hypot(pb.v0_mps[:, 0], pb.v0_mps[:, 1])
    t_minus_1 = np.arange(pb.steps)                                  # t - 1 for t = 1..Nt
    # max_distance_m, vectorised: the first step averages the initial and the top speed.
    return o.dt_s * 0.5 * (speed0[:, None] + top) + t_minus_1[None, :] * o.dt_s * top


def visit_upper_bounds(pb: Problem) -> np.ndarray:
    """1 where target i may be visited by UAV p at step t (shape (Nw, Nv, Nt)), else 0.

    A visit is impossible when the target lies outside the UAV's implied box at that step
    or farther than the UAV can fly in t steps (:func:`reach_table`).
    """
    bx = pb.boxes
    w = pb.targets_m[:, None, None, :]
    inside = np.all((w >= bx.pos_lo_m[None, :, 1:, :] - 1e-9) & (w <= bx.pos_hi_m[None, :, 1:, :] + 1e-9), axis=-1)
    dist = np.hypot(*(pb.targets_m[:, None, :] - pb.p0_m[None, :, :]).transpose(2, 0, 1))
    return (inside & (dist[:, :, None] <= reach_table(pb)[None, :, :] + 1e-9)).astype(float)


def earliest_mission_end(visit_ub: np.ndarray) -> float:
    """A valid lower bound on tbar (steps): every target is visited, so the mission lasts at
    least until the first step at which the hardest target can be reached by anyone."""
    nw, _, nt = visit_ub.shape
    if nw == 0:
        return 0.0
    ok = np.any(visit_ub, axis=1)                                            # (nw, nt)
    first = np.where(np.any(ok, axis=1), np.argmax(ok, axis=1) + 1, nt)
    return float(first.max())


def piece_groups(pieces: tuple[ConvexPiece, ...]) -> list[tuple[int, list[int]]]:
    """Piece indices grouped by face count, so that each group's rows are built at once."""
    groups: dict[int, list[int]] = {}
    for j, pc in enumerate(pieces):
        groups.setdefault(pc.faces, []).append(j)
    return sorted(groups.items())
