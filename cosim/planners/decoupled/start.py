"""The state-aware start (issue #16): a path that begins at the released position and course.

The aircraft is released wings level on its course, at its cruise speed whatever speed the
scenario gives (:func:`.aircraft_data.flight_velocities`): the path is planned at the speed that is flown.
Before it can fly a minimum-radius turn it must roll to the turn's bank, which at the
autopilot's roll-rate limit takes ``t_roll = bank limit / roll-rate limit``
(``autopilot.yaml``: 1.29 rad / 2.09 rad/s = 0.62 s for the mav85): the path starts with a
straight *roll-in* of ``speed * t_roll`` along the course (8.3 m at the mav85's 13.41 m/s).
Planned at a slower given speed (s3's 9.06 m/s: 5.6 m) the turn came 2.7 m early for the
aircraft, which was still rolling in at its start and peaked 1.16 m off the turn's exit
instead of 0.54 m. (A clothoid would be the exact shape; flown by the L1 follower it gained
little over the straight roll-in, 0.44 against 0.54 m on a 100 deg turn, and lost on others.)
The follower rolls in over its curvature preview's window centred its entry delay ahead
(``guidance.yaml``), so the roll-in is never shorter than that delay plus half the window,
from which the follower's roll ends where the arc begins: the zagi's 0.33 + 0.53 / 2 s is
longer than its 0.56 s rate-limited roll (the mav85's 0.52 s is not): at 0.56 s a zagi
entering m1's 330 deg re-attack loops reached the turn's bank 0.35 s into the arc, at its
bank limit with 2 deg to spare, and came 1.2-1.4 m outside it.
Then a minimum-radius arc, left or right, ends on the tangent line to the path's first
corner; of the two turns (on the taut polyline, and on the line-of-sight one whose corner has
room to spare) the shortest total that keeps the roll-in and the arc out of the true zones and
the new leg out of the inflated ones is taken.

Rolling out of the arc takes the roll time too, and the aircraft keeps turning meanwhile: it
drifts off the new leg towards the turn's inside by about ``(speed * t_roll)**2 / (6 R)``
(a linear roll-out begun at the arc's end; 1.75 m for the mav85, an upper bound: the L1
follower rolls out ahead of the end and peaks 0.5-0.8 m off on s2-s5). A taut first leg
grazes the inflated zone it goes around, whose margin (0.45 m for a 3 m zone) that drift can
exceed, so the new leg must clear the inflated circles grown by it (:func:`roll_out_drift_m`).

An aircraft already banked (a replan or the path home mid-mission) rolls from its bank, at
the same rate (:func:`_roll`): banked towards the turn, its current turn goes on for the rest
of the roll; banked away from it, it first rolls out through wings level, still turning the
other way, then rolls in. Each side's turn thus starts where that side's roll ends, and the
shorter total is taken as before.

A banked aircraft also goes on with its turn for the delay of a turn's exit behind its
command (:func:`.aircraft_data.turn_exit_delay_s`, measured in JSBSim by the guidance design: zagi 0.37 s,
mav85 0.16 s) before its turn rate starts to fall: the follower leads every other roll-out
by that delay, but a new path's cannot be commanded before the path exists. Banked away from
the turn, the roll-out waits for it; banked towards it, the arc's end comes no sooner.
Without it a zagi reversing out of a 48 deg turn on m1 turned 22 deg on instead of the 9 deg
of the roll-out alone and came 4.2-6.2 m off the new path's turn; banked at the turn's bank
with the target dead ahead, its zero-length arc left it 7.0 m off (tests/sim/test_replan_banked.py).

A turn onto the first leg below :data:`MIN_TURN_RAD` is not flown as an arc (a mission
replanned from a UAV already on course gave arcs of 0.0001-0.08 m, shorter than a guidance
tick's travel, which the follower reported as skipped, and a zero sweep whose sign the path
manager took for a 180 deg kink): the first leg takes the arc's place, and the straight
roll-in before it, which runs along it, with it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from itertools import pairwise

import numpy as np
import shapely

from cosim.physics import G_MPS2
from cosim.planners.decoupled.obstacles import Obstacles, ZoneSet, lines_of
from cosim.planners.path import Arc, Line, Segment

#: Smallest turn onto the first leg flown as an arc, radians (half a degree: the follower takes
#: up a smaller heading difference within its L1 distance, 23 m for the zagi, at most 0.1 m
#: off; the arc it replaces is 0.26 m long at the zagi's 30 m radius, under a guidance tick's
#: 0.45 m of travel).
MIN_TURN_RAD = math.radians(0.5)
#: Smallest bank a start is planned from as banked, radians (a degree: over the zagi's roll
#: and turn delay, 0.93 s, it turns the course by under 0.3 deg, less than MIN_TURN_RAD;
#: planned as banked, a mission's UAVs flying their legs at a hundredth of a degree started
#: with arcs of 10^4-10^5 m radius, roll-outs a millimetre long, and loops round a corner
#: straight ahead that the held hundredth of a degree had just turned past).
MIN_BANK_RAD = math.radians(1.0)
#: Sampling step of the lead's arc in its zone test, metres.
LEAD_TEST_STEP_M = 0.25
#: Largest bank a state is taken at, radians (80 deg: beyond any bank limit, short of the
#: vertical, where a coordinated turn has no radius).
MAX_BANK_RAD = math.radians(80.0)


@dataclass(frozen=True)
class Lead:
    """The start of a path: the roll-in and the turn onto the first leg.

    Attributes
    ----------
    segments : tuple of Segment
        The roll (a line from wings level; arcs at the current turn's curvature when banked,
        see :func:`_roll`; none when its length is 0) and the arc onto the first leg.
    rest_m : ndarray, shape (n, 2)
        The polyline the path goes on with, from the arc's end (or the roll-in's) on.
    roll_in_m : float
        Length of the roll, metres.
    turn_rad : float
        Signed course change of the arc, radians (positive to the left).
    """

    segments: tuple[Segment, ...]
    rest_m: np.ndarray
    roll_in_m: float
    turn_rad: float

    @property
    def length_m(self) -> float:
        return sum(s.length_m for s in self.segments)

    def note(self) -> str:
        if self.turn_rad == 0.0:
            return f"path starts with a {self.roll_in_m:.1f} m roll-out onto its first leg"
        side = "left" if self.turn_rad > 0 else "right"
        return (f"path starts with a {self.roll_in_m:.1f} m roll-in and a {math.degrees(abs(self.turn_rad)):.0f} deg "
                f"turn to the {side} from the initial course")


def roll_out_drift_m(speed_mps: float, roll_s: float, radius_m: float) -> float:
    """Drift off a straight leg after a turn of ``radius_m`` while rolling out at a constant
    roll rate over ``roll_s``, metres: the heading rate falls linearly from ``speed / R`` to 0,
    so the heading overshoots by ``speed * roll_s / (2 R)`` and the track leaves the leg by
    ``(speed * roll_s)**2 / (6 R)``."""
    return (speed_mps * roll_s) ** 2 / (6.0 * radius_m) if radius_m > 0 else 0.0


def _rotated(h: np.ndarray, angle_rad: float) -> np.ndarray:
    """Direction ``h`` turned by ``angle_rad`` (positive to the left, counter-clockwise)."""
    c, s = math.cos(angle_rad), math.sin(angle_rad)
    return np.array([h[0] * c - h[1] * s, h[0] * s + h[1] * c])


def _held_turn(start: np.ndarray, h: np.ndarray, side: float, curvature_per_m: float,
               length_m: float) -> tuple[Segment, np.ndarray, np.ndarray]:
    """``length_m`` flown at ``curvature_per_m`` (>= 0) towards ``side`` (+1 left, -1 right):
    a line when it is 0. Returns the segment, its end point and end direction."""
    if curvature_per_m < 1e-9:
        end = start + length_m * h
        return Line(tuple(start), tuple(end)), end, h
    radius = 1.0 / curvature_per_m
    c = start + radius * side * np.array([-h[1], h[0]])
    sweep = side * length_m / radius
    arc = Arc((float(c[0]), float(c[1])), float(radius), math.atan2(start[1] - c[1], start[0] - c[0]), float(sweep))
    return arc, np.array(arc.end_m), _rotated(h, sweep)


def _roll(p0: np.ndarray, h: np.ndarray, speed_mps: float, radius_m: float, roll_s: float, side: float,
          bank_rad: float, exit_delay_s: float = 0.0) -> tuple[tuple[Segment, ...], np.ndarray, np.ndarray]:
    """The roll onto a minimum-radius turn to ``side`` (+1 left, -1 right) from the bank
    ``bank_rad`` (positive right wing down, i.e. turning right): its segments, end point and
    end direction.

    The roll to the turn's bank ``atan(speed**2 / (g R))`` from wings level takes ``roll_s``;
    from another bank, the same rate. Rolling in, the curvature the roll starts at is kept
    (wings level: today's straight roll-in; banked towards ``side``: the current turn goes on
    for the rest of the roll), for ``exit_delay_s`` at least (the turn rate's delay behind a
    roll-out, see the module: the arc's end may come no sooner). Banked the other way, the
    current turn first goes on for ``exit_delay_s``, then the aircraft rolls to wings level,
    still turning the other way: an arc that turns the course as much as that linear
    roll-out does (``g T (-ln cos phi0) / (V phi0)`` over its time ``T``); then the straight
    roll-in. A turn held at more than the minimum-radius turn's bank is planned at that
    turn's curvature (no arc tighter than the plan's radius).
    """
    g_v2 = G_MPS2 / speed_mps ** 2
    full_rad = math.atan(radius_m ** -1 / g_v2) if radius_m > 0 else math.pi / 2
    towards = -side * bank_rad
    if towards >= 0.0:
        # The turn flown now goes on for the delay at least: banked at the turn's bank, the
        # arc's end (the roll-out) may come no sooner.
        rest = max(speed_mps * roll_s * max(0.0, 1.0 - towards / full_rad), speed_mps * exit_delay_s)
        if rest <= 0:
            return (), p0, h
        seg, p0, h = _held_turn(p0, h, side, g_v2 * math.tan(min(towards, full_rad)), rest)
        return (seg,), p0, h
    away = min(-towards, MAX_BANK_RAD)
    segs: list[Segment] = []
    if exit_delay_s > 0.0:
        seg, p0, h = _held_turn(p0, h, -side, g_v2 * math.tan(min(away, full_rad)), speed_mps * exit_delay_s)
        segs.append(seg)
    out_m = speed_mps * roll_s * away / full_rad
    seg, p0, h = _held_turn(p0, h, -side, g_v2 * -math.log(math.cos(away)) / away, out_m)
    segs.append(seg)
    if roll_s > 0:
        seg, p0, h = _held_turn(p0, h, side, 0.0, speed_mps * roll_s)
        segs.append(seg)
    return tuple(segs), p0, h


def _turn(q: np.ndarray, start: np.ndarray, h: np.ndarray, radius_m: float, s: float) -> Arc | None:
    """The minimum-radius arc to ``s`` (+1 left, -1 right) from ``start`` on course ``h``
    onto a tangent line through ``q`` (``None`` when its circle holds ``q``).

    In Python floats (a lead per corner of every path; numpy's calls cost more than the
    arithmetic), the same operations as numpy's on the vectors."""
    (qx, qy), (sx, sy), (hx, hy) = q.tolist(), start.tolist(), h.tolist()
    rs = radius_m * s
    cx, cy = sx + rs * -hy, sy + rs * hx
    dx, dy = qx - cx, qy - cy
    dist = math.sqrt(dx * dx + dy * dy)
    if dist <= radius_m * (1 + 1e-9):
        return None
    beta = math.atan2(dy, dx) - s * math.acos(radius_m / dist)
    beta0 = math.atan2(sy - cy, sx - cx)
    sweep = (beta - beta0) % (2 * math.pi) if s > 0 else -((beta0 - beta) % (2 * math.pi))
    return Arc((cx, cy), float(radius_m), beta0, float(sweep))


def side_lead(points_m: np.ndarray, velocity_mps: tuple[float, float], radius_m: float, roll_s: float,
              side: float, bank_rad: float = 0.0, exit_delay_s: float = 0.0) -> Lead | None:
    """The start of the polyline ``points_m`` (its first point the aircraft's position) with
    its turn to ``side`` (+1 left, -1 right): the roll (:func:`_roll`, from the bank
    ``bank_rad``, radians, positive right wing down, with the turn exit delay
    ``exit_delay_s``, seconds) and the minimum-radius arc onto the tangent line through the
    first corner. Not tested against the zones; ``None`` when the turn's circle holds the
    corner or the aircraft does not move."""
    p = np.asarray(points_m, dtype=float)
    roll = _rolled(p[0], velocity_mps, radius_m, roll_s, side, bank_rad, exit_delay_s) if len(p) >= 2 else None
    return None if roll is None else _lead_on(roll, p, radius_m, side)


#: A roll as :func:`_roll` gives it: its segments, end point and end direction.
Roll = tuple[tuple[Segment, ...], np.ndarray, np.ndarray]


def _rolled(p0: np.ndarray, velocity_mps: tuple[float, float], radius_m: float, roll_s: float, side: float,
            bank_rad: float, exit_delay_s: float = 0.0) -> Roll | None:
    """:func:`_roll` from the release point ``p0`` at ``velocity_mps`` (wings level below
    :data:`MIN_BANK_RAD`); ``None`` when the aircraft does not move."""
    v = np.asarray(velocity_mps, dtype=float)
    speed = float(np.hypot(*v))
    if not speed > 0:
        return None
    bank = bank_rad if abs(bank_rad) >= MIN_BANK_RAD else 0.0
    return _roll(np.asarray(p0, dtype=float), v / speed, speed, radius_m, roll_s, side, bank, exit_delay_s)


def _lead_on(roll: Roll, p: np.ndarray, radius_m: float, side: float) -> Lead | None:
    """The lead of the polyline ``p`` (at least two points) whose turn to ``side`` follows
    ``roll``; ``None`` when the turn's circle holds the first corner. A turn under
    :data:`MIN_TURN_RAD` (or a whole turn less than that) is left out, and a straight roll-in
    before it too (the first leg starts where that began): such a lead has ``turn_rad`` 0."""
    segs, start, h = roll
    arc = _turn(p[1], start, h, radius_m, side)
    if arc is None:
        return None
    rest = p.copy()
    # (a whole turn less a hair is the hair the other way: the course points at the corner)
    if min(abs(arc.sweep_rad), 2 * math.pi - abs(arc.sweep_rad)) < MIN_TURN_RAD:
        if segs and isinstance(segs[-1], Line):
            segs = segs[:-1]
        rest[0] = segs[-1].end_m if segs else p[0]
        return Lead(segs, rest, sum(sg.length_m for sg in segs), 0.0)
    rest[0] = arc.end_m
    return Lead(segs + (arc,), rest, sum(sg.length_m for sg in segs), arc.sweep_rad)


def _total_m(ld: Lead) -> float:
    """The lead's length plus the length of the polyline after it, metres."""
    return ld.length_m + sum(math.dist(a, b) for a, b in pairwise(ld.rest_m.tolist()))


def _candidates(points_m: np.ndarray, velocity_mps: tuple[float, float], radius_m: float, roll_s: float,
                bank_rad: float, rolls: dict[tuple[float, ...], Roll | None],
                exit_delay_s: float = 0.0) -> list[Lead] | None:
    """Both turns of one polyline, shortest total first (not yet tested against the zones);
    ``None`` when its course already points at the first corner (no turn needed: wings level,
    within :data:`MIN_TURN_RAD` of it, or the turn under that with no roll before it but a
    straight roll-in).
    ``rolls`` keeps each release state's rolls (a roll depends on the release point,
    velocity, bank and side alone), filled on first use."""
    p = np.asarray(points_m, dtype=float)
    vx, vy = float(velocity_mps[0]), float(velocity_mps[1])
    speed = float(np.hypot(vx, vy))
    if len(p) < 2 or not speed > 0:
        return []
    hx, hy = vx / speed, vy / speed
    (x0, y0), (x1, y1) = p[0].tolist(), p[1].tolist()
    rx, ry = x1 - x0, y1 - y0
    if abs(bank_rad) < MIN_BANK_RAD and abs(math.atan2(hx * ry - hy * rx, hx * rx + hy * ry)) < MIN_TURN_RAD:
        return None
    found = []
    for s in (1.0, -1.0):
        key = (x0, y0, vx, vy, bank_rad, s)
        if key not in rolls:
            rolls[key] = _rolled(p[0], velocity_mps, radius_m, roll_s, s, bank_rad, exit_delay_s)
        roll = rolls[key]
        ld = None if roll is None else _lead_on(roll, p, radius_m, s)
        if ld is not None and not ld.segments:
            return None  # no turn needed: the course points at the first corner
        if ld is not None:
            found.append(ld)
    found.sort(key=_total_m)
    return found


def leads_many(polylines_m: list[np.ndarray], velocities_mps: list[tuple[float, float]], radius_m: float,
               roll_s: float, obst: Obstacles, banks_rad: list[float] | None = None,
               exit_delay_s: float = 0.0) -> list[list[Lead]]:
    """Every flyable start of each polyline (its first point the release position) from its
    release velocity, shortest total first; the zone tests of all of them in one call each.

    A polyline gets an empty list when no turn fits (the corner inside both turn circles, or
    the roll-in, the arc or the new leg through a zone), and a lead without an arc when the
    course already points at the first corner. ``banks_rad`` (each aircraft's bank, radians,
    positive right wing down; default wings level) shapes the roll before each turn
    (:func:`_roll`, with the turn exit delay ``exit_delay_s``, seconds). Polylines from one
    release state (one UAV's paths) share their rolls: each is built and tested once.
    """
    banks = [0.0] * len(polylines_m) if banks_rad is None else banks_rad
    rolls: dict[tuple[float, ...], Roll | None] = {}
    cands = [_candidates(p, v, radius_m, roll_s, b, rolls, exit_delay_s)
             for p, v, b in zip(polylines_m, velocities_mps, banks, strict=True)]
    flat = [(k, ld) for k, c in enumerate(cands) if c for ld in c]
    ok = _clear_many([ld for _, ld in flat],
                     [roll_out_drift_m(float(np.hypot(*velocities_mps[k])), roll_s, radius_m) for k, _ in flat], obst)
    out: list[list[Lead]] = [[] if c is not None else [Lead((), np.asarray(p, dtype=float), 0.0, 0.0)]
                             for c, p in zip(cands, polylines_m, strict=True)]
    for (k, ld), good in zip(flat, ok, strict=True):
        if good:
            out[k].append(ld)
    return out


def _clear_many(leads: list[Lead], drifts_m: list[float], obst: Obstacles) -> list[bool]:
    """Whether each lead's roll-in and arc stay out of the true zones and its new first leg
    out of the inflated ones, their circles grown by the lead's roll-out drift (polygons as
    they are).

    The roll and the arc (the lead's last segment) are tested apart: a sampled line touches
    a zone when one of its pieces does (the arc starts where the roll ends), and the leads of
    one release state share their roll, tested once. An arc is sampled only where its turn
    circle's disc comes near a true zone (:func:`_arcs_near`): its samples lie on that circle,
    so the line through them stays in the disc.
    """
    if not leads:
        return []
    rolls: dict[tuple[Segment, ...], int] = {}
    # A lead's arc is its last segment; a lead whose turn was too small for one has none.
    with_arc = [q for q, ld in enumerate(leads) if ld.turn_rad != 0.0]
    roll_of = [ld.segments[:-1] if ld.turn_rad != 0.0 else ld.segments for ld in leads]
    of = [rolls.setdefault(r, len(rolls)) if r else -1 for r in roll_of]
    roll_lines = [np.vstack([s.sample(LEAD_TEST_STEP_M) for s in segs]) for segs in rolls]
    arcs: list[Arc] = [leads[q].segments[-1] for q in with_arc]  # type: ignore[misc]
    near_arcs = np.flatnonzero(_arcs_near(obst.true, arcs)).tolist()
    touched = obst.true.touched(lines_of(roll_lines + [arcs[i].sample(LEAD_TEST_STEP_M) for i in near_arcs]))
    rolled = np.asarray(of, dtype=int)
    bad = np.zeros(len(leads), dtype=bool)
    bad[rolled >= 0] = touched[rolled[rolled >= 0]]
    bad[[with_arc[i] for i in near_arcs]] |= touched[len(roll_lines):]
    grown = obst.inflated.radii_m[None, :] + np.asarray(drifts_m, dtype=float)[:, None]
    a = np.array([ld.rest_m[0] for ld in leads])
    b = np.array([ld.rest_m[1] for ld in leads])
    bad |= obst.inflated.blocked(a, b, grown)
    return (~bad).tolist()


#: Slack of :func:`_arcs_near`'s disc test, metres (rounding of the samples on the circle
#: is about 1e-13 m at these coordinates).
NEAR_SLACK_M = 1e-6


def _arcs_near(zs: ZoneSet, arcs: list[Arc]) -> np.ndarray:
    """Boolean per arc: may its sampled line touch a member of ``zs``?

    The samples lie on the arc's circle and the line through them inside its disc (a disc
    is convex), so the line stays more than a circle's radius from its centre when the
    disc does (centre distance above the two radii), and meets no polygon whose bounding
    box misses the disc's. False is certain; True only means "test it".
    """
    if not arcs:
        return np.zeros(0, dtype=bool)
    centre = np.array([a.center_m for a in arcs], dtype=float).reshape(-1, 2)
    reach = np.array([a.radius_m for a in arcs], dtype=float) + NEAR_SLACK_M
    near = np.zeros(len(arcs), dtype=bool)
    if len(zs.radii_m):
        gap = np.hypot(centre[:, None, 0] - zs.centres_m[None, :, 0], centre[:, None, 1] - zs.centres_m[None, :, 1])
        near |= (gap <= reach[:, None] + zs.radii_m[None, :]).any(axis=1)
    if len(zs.polygons):
        box = shapely.bounds(zs.polygons)
        near |= ((centre[:, None, 0] - reach[:, None] <= box[None, :, 2])
                 & (centre[:, None, 0] + reach[:, None] >= box[None, :, 0])
                 & (centre[:, None, 1] - reach[:, None] <= box[None, :, 3])
                 & (centre[:, None, 1] + reach[:, None] >= box[None, :, 1])).any(axis=1)
    return near
