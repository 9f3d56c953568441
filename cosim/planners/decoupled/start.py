"""The state-aware start (issue #16): a path that begins at the released position and course.

The aircraft is released wings level on its course. Before it can fly a minimum-radius turn
it must roll to the turn's bank, which at the autopilot's roll-rate limit takes
``t_roll = bank limit / roll-rate limit`` (``autopilot.yaml``: 1.29 rad / 3.49 rad/s = 0.37 s
for the mav85): the path starts with a straight *roll-in* of ``speed * t_roll`` along the
course. (A clothoid would be the exact shape; over the roll-in it leaves the straight line by
``speed * t_roll**2 * speed / (6 R)``, about 0.6 m for the mav85, on the inside of the turn,
where the guidance's capture takes it up.) Then a minimum-radius arc, left or right, ends on
the tangent line to the path's first corner; of the two turns (on the taut polyline, and on
the line-of-sight one whose corner has room to spare) the shortest total that keeps the
roll-in and the arc out of the true zones and the new leg out of the inflated ones is taken.

Rolling out of the arc takes the roll time too, and the aircraft keeps turning meanwhile: it
drifts off the new leg towards the turn's inside by about ``(speed * t_roll)**2 / (6 R)``
(linear roll-out; 0.63 m for the mav85, measured 0.64 m on s2). A taut first leg grazes the
inflated zone it goes around, whose margin (0.45 m for a 3 m zone) that drift can exceed, so
the new leg must clear the inflated circles grown by it (:func:`roll_out_drift_m`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from cosim.errors import FlightError
from cosim.planners.decoupled.obstacles import Obstacles, lines_of
from cosim.planners.path import Arc, Line, Segment
from cosim.scenario.model import Scenario

#: The autopilot's gains file in an aircraft folder (written by ``cosim.flight.design``).
GAINS_FILE = "autopilot.yaml"
#: Sampling step of the lead's arc in its zone test, metres.
LEAD_TEST_STEP_M = 0.25


@dataclass(frozen=True)
class Lead:
    """The start of a path: the roll-in and the turn onto the first leg.

    Attributes
    ----------
    segments : tuple of Segment
        The roll-in line (if its length is positive) and the arc (if the course must change).
    rest_m : ndarray, shape (n, 2)
        The polyline the path goes on with, from the arc's end (or the roll-in's) on.
    roll_in_m : float
        Length of the roll-in, metres.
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
        side = "left" if self.turn_rad > 0 else "right"
        return (f"path starts with a {self.roll_in_m:.1f} m roll-in and a {math.degrees(abs(self.turn_rad)):.0f} deg "
                f"turn to the {side} from the initial course")


def roll_time_s(scenario: Scenario) -> float:
    """Time to roll from wings level to the bank limit at the autopilot's roll-rate limit,
    seconds: ``planner.decoupled.roll_in_s`` if given, else from the aircraft's
    ``autopilot.yaml`` (``bank_limit_rad / bank_rate_rps``); 0 when the aircraft folder is
    not known (a scenario built in code without one)."""
    opts = scenario.planner.decoupled
    if opts.roll_in_s is not None:
        return float(opts.roll_in_s)
    if scenario.aircraft_dir is None:
        return 0.0
    # The flight layer (below the planners' users, above the planners) owns and validates the
    # gains file; the planner reads the two values it needs from the data, not the module.
    path = Path(scenario.aircraft_dir) / GAINS_FILE
    try:
        gains = yaml.safe_load(path.read_text(encoding="utf-8"))["gains"]
        return float(gains["bank_limit_rad"]) / float(gains["bank_rate_rps"])
    except (OSError, KeyError, TypeError, ValueError, ZeroDivisionError, yaml.YAMLError) as exc:
        raise FlightError(f"{path}: no roll time for the state-aware start ({exc}); give "
                            "planner.decoupled.roll_in_s or run python -m cosim.flight.design") from None


def roll_out_drift_m(speed_mps: float, roll_s: float, radius_m: float) -> float:
    """Drift off a straight leg after a turn of ``radius_m`` while rolling out at a constant
    roll rate over ``roll_s``, metres: the heading rate falls linearly from ``speed / R`` to 0,
    so the heading overshoots by ``speed * roll_s / (2 R)`` and the track leaves the leg by
    ``(speed * roll_s)**2 / (6 R)``."""
    return (speed_mps * roll_s) ** 2 / (6.0 * radius_m) if radius_m > 0 else 0.0


def _polyline_length(p: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum()) if len(p) > 1 else 0.0


def _turns(p: np.ndarray, start: np.ndarray, h: np.ndarray, radius_m: float) -> list[tuple[Arc, np.ndarray]]:
    """The left and right minimum-radius arcs from ``start`` on course ``h`` onto a tangent
    line through ``p[1]``, each with its end point (a side whose circle holds ``p[1]`` has
    no such tangent)."""
    q = p[1]
    out = []
    for s in (1.0, -1.0):
        c = start + radius_m * s * np.array([-h[1], h[0]])
        dist = float(np.linalg.norm(q - c))
        if dist <= radius_m * (1 + 1e-9):
            continue
        beta = math.atan2(q[1] - c[1], q[0] - c[0]) - s * math.acos(radius_m / dist)
        beta0 = math.atan2(start[1] - c[1], start[0] - c[0])
        sweep = (beta - beta0) % (2 * math.pi) if s > 0 else -((beta0 - beta) % (2 * math.pi))
        arc = Arc((float(c[0]), float(c[1])), float(radius_m), beta0, float(sweep))
        out.append((arc, np.array(arc.end_m)))
    return out


def _candidates(points_m: np.ndarray, velocity_mps: tuple[float, float], radius_m: float, roll_s: float
                ) -> list[Lead] | None:
    """Both turns of one polyline, shortest total first (not yet tested against the zones);
    ``None`` when the course already points at the first corner (no turn needed)."""
    p = np.asarray(points_m, dtype=float)
    v = np.asarray(velocity_mps, dtype=float)
    speed = float(np.hypot(*v))
    if len(p) < 2 or not speed > 0:
        return []
    h = v / speed
    roll_m = speed * roll_s
    start = p[0] + roll_m * h
    rel = p[1] - p[0]
    if abs(h[0] * rel[1] - h[1] * rel[0]) < 1e-9 * max(float(np.linalg.norm(rel)), 1e-9) and h @ rel > 0:
        return None
    roll = (Line(tuple(p[0]), tuple(start)),) if roll_m > 0 else ()
    found = []
    for arc, end in _turns(p, start, h, radius_m):
        rest = np.vstack([end, p[1:]])
        found.append((roll_m + arc.length_m + _polyline_length(rest), Lead(roll + (arc,), rest, roll_m, arc.sweep_rad)))
    found.sort(key=lambda x: x[0])
    return [ld for _, ld in found]


def leads_many(polylines_m: list[np.ndarray], velocities_mps: list[tuple[float, float]], radius_m: float,
               roll_s: float, obst: Obstacles) -> list[list[Lead]]:
    """Every flyable start of each polyline (its first point the release position) from its
    release velocity, shortest total first; the zone tests of all of them in one call each.

    A polyline gets an empty list when no turn fits (the corner inside both turn circles, or
    the roll-in, the arc or the new leg through a zone), and a lead without an arc when the
    course already points at the first corner.
    """
    cands = [_candidates(p, v, radius_m, roll_s) for p, v in zip(polylines_m, velocities_mps, strict=True)]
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
    they are)."""
    if not leads:
        return []
    lines = lines_of([np.vstack([s.sample(LEAD_TEST_STEP_M) for s in ld.segments]) for ld in leads])
    bad = obst.true.touched(lines)
    grown = obst.inflated.radii_m[None, :] + np.asarray(drifts_m, dtype=float)[:, None]
    a = np.array([ld.rest_m[0] for ld in leads])
    b = np.array([ld.rest_m[1] for ld in leads])
    bad |= obst.inflated.blocked(a, b, grown)
    return (~bad).tolist()
