"""Frozen records of a scenario, in SI units in the local frame (x east, y north, metres).

These are the only objects the planners, the flight layer and the recorder see of a
scenario file. Replanning builds a new :class:`Scenario` with
:func:`dataclasses.replace` (the current positions, the remaining targets), so every
planner takes a snapshot of the world and nothing else.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Union

import shapely
from shapely.geometry import Point, Polygon
from shapely.geometry.base import BaseGeometry

from cosim.scenario.wind import Wind

Vec2 = tuple[float, float]

#: Vertices used when a circle must be a polygon (shapely ``quad_segs`` per quarter).
CIRCLE_QUAD_SEGS = 32


@dataclass(frozen=True)
class Origin:
    """Geodetic anchor of the local frame's (0, 0)."""

    lat_deg: float = 0.0
    lon_deg: float = 0.0
    ground_m: float = 0.0


@dataclass(frozen=True)
class Battlefield:
    """The rectangular field, metres."""

    xmin_m: float
    ymin_m: float
    xmax_m: float
    ymax_m: float

    @property
    def width_m(self) -> float:
        return self.xmax_m - self.xmin_m

    @property
    def height_m(self) -> float:
        return self.ymax_m - self.ymin_m

    @property
    def diagonal_m(self) -> float:
        return math.hypot(self.width_m, self.height_m)

    def contains(self, p: Vec2) -> bool:
        return self.xmin_m <= p[0] <= self.xmax_m and self.ymin_m <= p[1] <= self.ymax_m

    def polygon(self, margin_m: float = 0.0) -> Polygon:
        return shapely.box(self.xmin_m - margin_m, self.ymin_m - margin_m,
                           self.xmax_m + margin_m, self.ymax_m + margin_m)


@dataclass(frozen=True)
class Uav:
    """A UAV at release: position (m) and velocity (m/s) in the local frame.

    ``bank_rad`` is its bank, radians, positive right wing down (turning right): 0 in a
    scenario (released wings level); a UAV's bank when the mission replans from its state.
    ``roll_rate_rps`` is the bank's rate of change, rad/s (positive rolling right): 0 in a
    scenario; a UAV's when the mission replans, caught mid-roll.
    """

    id: str
    position_m: Vec2
    velocity_mps: Vec2
    bank_rad: float = 0.0
    roll_rate_rps: float = 0.0

    @property
    def speed_mps(self) -> float:
        return math.hypot(*self.velocity_mps)

    @property
    def course_rad(self) -> float:
        """Course, radians clockwise from north, in [0, 2*pi)."""
        return math.atan2(self.velocity_mps[0], self.velocity_mps[1]) % (2 * math.pi)


@dataclass(frozen=True)
class Target:
    """A target to visit. ``appears_s`` > 0 makes it a pop-up, unknown before then."""

    id: str
    position_m: Vec2
    value: float = 100.0
    appears_s: float = 0.0
    #: Life-cycle state at the start: "unclassified" (default) or "classified".
    state: str = "unclassified"


@dataclass(frozen=True)
class CircleZone:
    """A circular no-fly zone."""

    id: str
    center_m: Vec2
    radius_m: float
    appears_s: float = 0.0

    @property
    def site_m(self) -> Vec2:
        """The point the Voronoi roadmap is built around."""
        return self.center_m

    @property
    def equivalent_radius_m(self) -> float:
        return self.radius_m

    def geometry(self, inflate: float = 1.0) -> Polygon:
        """The zone as a shapely polygon, its radius multiplied by ``inflate``.

        The polygon is inscribed in the circle (128 vertices, at most 0.03 % of the radius
        inside it); use :meth:`signed_distance_m` for exact metrics.
        """
        return Point(self.center_m).buffer(self.radius_m * inflate, quad_segs=CIRCLE_QUAD_SEGS)

    def signed_distance_m(self, p: Vec2) -> float:
        """Distance from ``p`` to the true boundary; negative inside (the depth)."""
        return math.hypot(p[0] - self.center_m[0], p[1] - self.center_m[1]) - self.radius_m


@dataclass(frozen=True)
class PolygonZone:
    """A polygonal no-fly zone (simple polygon, vertices in order)."""

    id: str
    vertices_m: tuple[Vec2, ...]
    appears_s: float = 0.0

    @cached_property
    def polygon(self) -> Polygon:
        # Built once: the flight loop asks for it at every guidance tick.
        return Polygon(self.vertices_m)

    @property
    def site_m(self) -> Vec2:
        c = self.polygon.centroid
        return (c.x, c.y)

    @property
    def equivalent_radius_m(self) -> float:
        """Radius of the circle of the same area."""
        return math.sqrt(self.polygon.area / math.pi)

    def geometry(self, inflate: float = 1.0) -> Polygon:
        """The zone as a shapely polygon, grown for ``inflate`` > 1.

        A circle inflated by a factor k grows by (k - 1) * r; a polygon is grown by the same
        margin with r its equivalent radius (mitred corners, so the shape stays a polygon).
        """
        poly = self.polygon
        if inflate == 1.0:
            return poly
        return poly.buffer((inflate - 1.0) * self.equivalent_radius_m, join_style="mitre")

    def signed_distance_m(self, p: Vec2) -> float:
        poly = self.polygon
        pt = Point(p)
        d = poly.exterior.distance(pt)
        return -d if poly.contains(pt) else d


Zone = Union[CircleZone, PolygonZone]


@dataclass(frozen=True)
class Threat:
    """A threat (SAM or AAA site): it may fire at a UAV inside ``range_m``."""

    id: str
    position_m: Vec2
    range_m: float
    pok: float
    type: str | None = None
    appears_s: float = 0.0

    def geometry(self, inflate: float = 1.0) -> Polygon:
        return Point(self.position_m).buffer(self.range_m * inflate, quad_segs=CIRCLE_QUAD_SEGS)

    def signed_distance_m(self, p: Vec2) -> float:
        return math.hypot(p[0] - self.position_m[0], p[1] - self.position_m[1]) - self.range_m


@dataclass(frozen=True)
class DecoupledOptions:
    """Options of the partially decoupled planner (defaults: the thesis's values).

    Attributes
    ----------
    min_turn_radius_m : float
        Fillet radius at every corner, metres.
    split_segments : int
        Parts each roadmap edge is split into before line-of-sight shortening.
    inflate : float
        Factor on zone radii and threat ranges for the planner's safety margin.
    threat_penalty : float
        Cost added per unit POK when an edge crosses an inflated threat range (Eq. 3).
    allocation : str
        ``"one-per-uav"`` (the thesis's MMKP) or ``"multi"`` (several targets in sequence).
    objective : str
        ``"min-sum"`` (the thesis) or ``"min-max"`` (completion time of the slowest UAV).
    max_tasks_per_uav : int
        For ``allocation: multi``: the longest target sequence one UAV may fly.
    border_margin_m : float
        Enlargement of the box around all objects that carries the 16 border nodes of the
        Voronoi roadmap (``vrn_diag_gen.m``: 25 m).
    connect_vertices : int
        Roadmap vertices each UAV start and target is joined to (``connect_vrn.m``: 3).
    turn_in : bool
        Begin each path at the UAV's course: a straight roll-in for the roll time, then a
        minimum-radius turn onto the first leg (the thesis ignores the initial heading:
        ``false``).
    roll_in_s : float or None
        Roll time before that turn, seconds; ``None``: the aircraft's bank limit over its
        roll-rate limit (``autopilot.yaml``).
    roadmap : str
        ``"voronoi"`` (the thesis's roadmap) or ``"visibility"`` (the tangent graph of the
        inflated zones: exact shortest paths up to the fillets).
    tighten : bool
        Pull each line-of-sight path taut around the zones after the greedy shortening
        (beyond the thesis, whose greedy jumps stop at the roadmap's nodes): each corner
        moves to the apex of the tangents from its neighbours to the circles it goes round
        (a search of corner moves where zones are polygons).
    """

    min_turn_radius_m: float = 6.5
    split_segments: int = 10
    inflate: float = 1.15
    threat_penalty: float = 100.0
    allocation: str = "one-per-uav"
    objective: str = "min-sum"
    max_tasks_per_uav: int = 3
    border_margin_m: float = 25.0
    connect_vertices: int = 3
    turn_in: bool = True
    tighten: bool = True
    roll_in_s: float | None = None
    roadmap: str = "voronoi"


@dataclass(frozen=True)
class CombinedOptions:
    """Options of the combined MILP planner (defaults: the thesis's Appendix D).

    Attributes
    ----------
    formulation : str
        ``"thesis"`` (Appendix C exactly) or ``"improved"``.
    time_steps : int
        Number of time steps Nt.
    dt_s : float
        Time step, seconds.
    mass_kg, vmax_mps, fmax_n : float
        Point-mass model and its speed and force limits.
    polygon_sides : int
        Sides M of the speed and force polygons (Eq. 14-15).
    epsilon : float
        Weight of the sum of completion times in the objective (Eq. 22).
    visits : int
        Visits g per target (Eq. 18): 1 visit, 3 classify-attack-assess.
    big_m : float or None
        Big-M of Eq. 16-17; ``None`` derives it from the field (the thesis used 1e5).
    time_limit_s : float
        Solver time limit, seconds; the best solution and its gap are reported.
    one_target_per_uav : bool
        (improved) Each UAV visits at most one target, as in the allocation.
    vmin_mps : float or None
        (improved) Minimum speed, since a fixed-wing aircraft cannot hover.
    threat_cost : float
        (improved) Objective cost per time step inside a threat's range, per unit POK.
    tie_break : float
        Above 0, among the plans optimal for the objective the shortest is returned, then the
        one of least force effort (two more solves, so that the plan does not depend on which
        equal optimum HiGHS finds first; its value is not used as a weight). 0 returns
        HiGHS's pick.
    warm_start : bool
        (improved) Start HiGHS from the decoupled plan.
    max_nodes : int or None
        Branch-and-bound node limit of each HiGHS solve. A plan stopped by it is the same on
        every machine, while one stopped by ``time_limit_s`` depends on the machine's speed.
    turn_radius_m : float or None
        (improved) The aircraft's tightest turn radius at ``vmax_mps``: each step's change of
        velocity is limited to what that turn allows at any speed (the envelope's
        ``min_turn_radius_m``, measured at cruise; with ``vmin_mps`` its ``min_speed_mps``).
    separation_m : float or None
        (improved) Keep every pair of UAVs at least this far apart at every step (Richards &
        How's pairwise constraints), metres.
    """

    formulation: str = "thesis"
    time_steps: int = 3
    dt_s: float = 1.0
    mass_kg: float = 0.085
    vmax_mps: float = 13.41
    fmax_n: float = 2.35
    polygon_sides: int = 10
    epsilon: float = 0.001
    visits: int = 1
    big_m: float | None = None
    time_limit_s: float = 60.0
    one_target_per_uav: bool = False
    vmin_mps: float | None = None
    threat_cost: float = 0.0
    tie_break: float = 1e-4
    warm_start: bool = True
    max_nodes: int | None = None
    turn_radius_m: float | None = None
    separation_m: float | None = None


@dataclass(frozen=True)
class MissionOptions:
    """The dynamic mission of the thesis (Chapter 2.2), flown by ``cosim fly``.

    With ``dynamic: false`` (the default) a run is the thesis's comparison: plan once, fly,
    stop after the last target. With ``dynamic: true`` the mission goes on until every target
    is destroyed or dismissed, or no UAV is left, and every event replans.

    Attributes
    ----------
    dynamic : bool
        Run the dynamic mission.
    sensor_radius_m : float
        A UAV passing within this distance of a target classifies, attacks or assesses it, m.
    p_misidentify : float
        Chance that a classified target turns out misidentified and is dismissed (thesis: 0.1).
    p_survive_attack : float
        Chance that an attacked target survives, found at the assessment (thesis: 0.15).
    threats_fire : str
        ``"once"`` (the thesis: a threat fires at the first UAV in range, then is inactive) or
        ``"always"`` (it fires at every UAV that enters its range).
    time_limit_s : float
        Simulated-time limit of the whole mission, s.
    replan_planner : str or None
        Planner for the replans; ``None``: the one the run was started with.
    replan_turn_in : bool
        Decoupled replans start each path with a minimum-radius turn from the aircraft's
        course at that moment (``planner.decoupled.turn_in`` for every replan; the first plan
        keeps the scenario's setting). Without it a replan ignores the heading of an aircraft
        in flight: a UAV that must revisit the target it has just passed is given a path of a
        metre or less, passes its end at once and replans again, tick after tick, until it has
        drifted out of the sensor radius.
    after : str
        What a UAV does after its last target in a static run: ``"stop"`` (the thesis's
        comparison), ``"loiter"`` or ``"return"`` (to ``base``). ``cosim fly --after`` overrides it.
    """

    dynamic: bool = False
    sensor_radius_m: float = 2.0
    p_misidentify: float = 0.1
    p_survive_attack: float = 0.15
    threats_fire: str = "once"
    time_limit_s: float = 600.0
    replan_planner: str | None = None
    replan_turn_in: bool = True
    after: str = "stop"


@dataclass(frozen=True)
class PlannerOptions:
    decoupled: DecoupledOptions = field(default_factory=DecoupledOptions)
    combined: CombinedOptions = field(default_factory=CombinedOptions)


@dataclass(frozen=True)
class Scenario:
    """A whole scenario: the field, the actors and the planners' options."""

    name: str
    battlefield: Battlefield
    altitude_m: float
    aircraft: str
    uavs: tuple[Uav, ...]
    targets: tuple[Target, ...]
    nfz: tuple[Zone, ...] = ()
    threats: tuple[Threat, ...] = ()
    description: str = ""
    origin: Origin = field(default_factory=Origin)
    planner: PlannerOptions = field(default_factory=PlannerOptions)
    mission: MissionOptions = field(default_factory=MissionOptions)
    wind: Wind | None = None
    base_m: Vec2 | None = None
    source: Path | None = field(default=None, compare=False)
    #: Absolute path of the aircraft folder (``aircraft/<name>``), resolved at load time.
    aircraft_dir: Path | None = field(default=None, compare=False)

    @property
    def home_m(self) -> Vec2:
        """Where UAVs return: ``base`` if given, else the field's origin (0, 0)."""
        return self.base_m if self.base_m is not None else (0.0, 0.0)

    def uav(self, uav_id: str) -> Uav:
        for u in self.uavs:
            if u.id == uav_id:
                return u
        raise KeyError(uav_id)

    def target(self, target_id: str) -> Target:
        for t in self.targets:
            if t.id == target_id:
                return t
        raise KeyError(target_id)

    def zones_geometry(self, inflate: float = 1.0) -> BaseGeometry:
        """Union of all no-fly zones as one shapely geometry."""
        return shapely.union_all([z.geometry(inflate) for z in self.nfz])
