"""Path following flown in JSBSim: the mav85 under its autopilot, guidance at 40 Hz.

Cross-track errors are measured independently of the follower (distance from the flown
position to the filleted path as a shapely line); "after capture" starts at the first point
within 0.2 m of the path flying within 10 deg of its course. Target misses are the closest
approach of the flown track (the positions at every guidance step joined by straight
lines) to the target. The follower runs with its defaults and the envelope's minimum turn
radius, as the co-simulation loop builds it.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from kinematic import xtrack_after_capture  # this folder is on sys.path (no __init__.py)
from shapely.geometry import LineString, Point

from cosim.flight.autopilot import load_gains
from cosim.flight.envelope import load_envelope
from cosim.flight.guidance import (
    BANK_LIMIT_RAD,
    BANK_RATE_RPS,
    COURSE_KI_RATIO_PER_S,
    LEAD_S,
    PathFollower,
    autopilot_gains,
)
from cosim.flight.path_manager import manage, managed_path
from cosim.flight.vehicle import Vehicle
from cosim.planners import make_plan
from cosim.planners.path import Path
from cosim.scenario.aircraft_path import REPO_ROOT
from cosim.scenario.load import load_scenario
from cosim.scenario.model import Origin
from cosim.scenario.wind import Wind

pytestmark = pytest.mark.slow

AIRCRAFT_DIR = REPO_ROOT / "aircraft" / "mav85"
ORIGIN = Origin(lat_deg=39.65, lon_deg=-79.95, ground_m=300.0)
ALTITUDE_M = 50.0
GUIDANCE_HZ = 40.0
V_MPS = 13.41
#: The thesis's fillet radius, which the decoupled planner uses.
R_M = 6.5

SQUARE = Path.polyline([(0, 0), (40, 0), (40, 40), (0, 40), (0, 0), (40, 0)])
EIGHT = Path.polyline([(0, 0), (40, 0), (0, 40), (40, 40), (0, 0), (40, 0)])


def _filleted(path: Path, radius_m: float = R_M) -> Path:
    """``path`` with its corners filleted at ``radius_m``, as the decoupled planner does."""
    segments, issues = manage(path, radius_m)
    assert issues == []
    return managed_path(segments)


def _fly(path: Path, start_m: tuple[float, float], course_rad: float, *,
         t_max_s: float = 60.0, origin: Origin = ORIGIN, aircraft_dir=AIRCRAFT_DIR,
         speeds_mps=None, wind: Wind | None = None, **follower_kw):
    """Fly ``path`` from ``start_m`` as the co-simulation does (default gains, the
    envelope's minimum turn radius); returns the follower and the track
    (t, x, y, altitude, course)."""
    v = Vehicle(aircraft_dir, origin=origin, position_m=start_m, altitude_m=ALTITUDE_M,
                course_rad=course_rad, airspeed_mps=V_MPS, wind=wind)
    try:
        f = PathFollower(path, airspeed_mps=V_MPS,
                         min_turn_radius_m=v.envelope.min_turn_radius_m, speeds_mps=speeds_mps,
                         **follower_kw)
        n = round(1.0 / (v.dt_s * GUIDANCE_HZ))
        track = []
        while True:
            st = v.state()
            track.append((st.t_s, st.x_m, st.y_m, st.altitude_m, st.course_rad))
            cmd = f.update(st.t_s, st.x_m, st.y_m, st.course_rad, st.groundspeed_mps)
            if cmd.done or st.t_s > t_max_s:
                break
            v.step(cmd.course_cmd_rad, cmd.airspeed_cmd_mps, ALTITUDE_M, n=n)
    finally:
        v.close()
    return f, track


def test_default_gains_match_the_mav85_autopilot():
    """The defaults are the mav85 autopilot's course loop: redesigning it must update them."""
    g = load_gains(AIRCRAFT_DIR)
    env = load_envelope(AIRCRAFT_DIR)
    matched = autopilot_gains(g.course_kp, g.course_ki, env.bank_limit_rad, env.cruise_mps)
    assert matched["lead_s"] == pytest.approx(LEAD_S, rel=0.03)
    assert matched["course_ki_ratio_per_s"] == pytest.approx(COURSE_KI_RATIO_PER_S, rel=0.03)
    assert BANK_LIMIT_RAD == pytest.approx(env.bank_limit_rad, abs=math.radians(0.5))
    # The roll-out anticipation assumes the autopilot's bank-rate limit.
    assert BANK_RATE_RPS == pytest.approx(g.bank_rate_rps, rel=0.01)
    assert autopilot_gains(g.course_kp, g.course_ki, env.bank_limit_rad, env.cruise_mps,
                           g.bank_rate_rps)["bank_rate_rps"] == g.bank_rate_rps


@pytest.mark.parametrize("path", [_filleted(SQUARE), _filleted(EIGHT), _filleted(SQUARE, 9.5)],
                         ids=["square", "figure-eight", "square-9.5m"])
@pytest.mark.parametrize("start", [(-20.0, -4.0), (-15.0, -8.0)], ids=["4m-off", "8m-off"])
def test_filleted_paths_flown_within_1_m(path, start):
    f, track = _fly(path, start, math.pi / 2)
    assert f.done and f.issues == ()
    assert track[-1][0] < 30.0  # done at the end, not by the 60 s limit
    xt, _ = xtrack_after_capture([(x, y, chi) for _, x, y, _, chi in track], f.managed_path)
    assert xt < 1.0, f"max cross-track after capture {xt:.2f} m"
    # The whole path was flown: every point of it beyond the first 15 m is near the track.
    flown = LineString([(x, y) for _, x, y, *_ in track])
    s, worst = 15.0, 0.0
    while s <= f.managed_path.length_m:
        worst = max(worst, flown.distance(Point(f.managed_path.point_at(s))))
        s += 0.5
    assert worst < 1.0
    # And the autopilot held its altitude through 70 deg banks.
    assert max(abs(h - ALTITUDE_M) for _, _, _, h, _ in track) < 2.0


@pytest.mark.parametrize("wind", [(3.0, 0.0), (0.0, 3.0), (-3.0, 0.0), (0.0, -3.0), (2.1, -2.1)])
def test_square_in_wind_with_fillets_for_the_groundspeed(wind):
    """3 m/s of wind: downwind the groundspeed is 16.4 m/s and a 6.5 m circle needs more
    than the 74 deg bank limit (2.4 m off measured), so the square is filleted at 9.5 m."""
    f, track = _fly(_filleted(SQUARE, 9.5), (-20.0, -4.0), math.pi / 2,
                    wind=Wind(east_mps=wind[0], north_mps=wind[1]))
    assert f.done and f.issues == ()
    xt, _ = xtrack_after_capture([(x, y, chi) for _, x, y, _, chi in track], f.managed_path)
    assert xt < 1.0, f"max cross-track after capture {xt:.2f} m in wind {wind}"


@pytest.mark.parametrize("direction", [1, -1])
def test_loiter_after_the_square(direction):
    """The co-simulation loiters on 1.2 times the minimum radius after the last target."""
    v = Vehicle(AIRCRAFT_DIR, origin=ORIGIN, position_m=(-20.0, -4.0), altitude_m=ALTITUDE_M,
                course_rad=math.pi / 2, airspeed_mps=V_MPS)
    try:
        r_min = v.envelope.min_turn_radius_m
        f = PathFollower(_filleted(SQUARE), airspeed_mps=V_MPS, min_turn_radius_m=r_min)
        orbit = f.loiter(direction=direction, radius_m=1.2 * r_min)
        n = round(1.0 / (v.dt_s * GUIDANCE_HZ))
        t_done, radii = None, []
        while True:
            st = v.state()
            cmd = f.update(st.t_s, st.x_m, st.y_m, st.course_rad, st.groundspeed_mps)
            if cmd.done and t_done is None:
                t_done = st.t_s
            if t_done is not None:
                radii.append((st.t_s - t_done, math.dist((st.x_m, st.y_m), orbit.center_m)))
                if st.t_s > t_done + 20.0:
                    break
            assert st.t_s < 60.0
            v.step(cmd.course_cmd_rad, cmd.airspeed_cmd_mps, ALTITUDE_M, n=n)
    finally:
        v.close()
    assert f.issues == ()
    # Measured (bank-rate limit holding from release, field lead 0.3): 0.63 m (left) and
    # 0.34 m (right) rolling in, 0.26-0.36 m once settled; without the field lead the left
    # roll-in was 1.12 m.
    assert max(abs(r - orbit.radius_m) for _, r in radii) < 1.0


@pytest.mark.parametrize("side", [1, -1], ids=["left-of-line", "right-of-line"])
@pytest.mark.parametrize("off_deg", [20.0, 33.0, 48.0, 60.0])
def test_capture_from_a_release_off_the_line_is_damped(off_deg, side):
    """Released at the start of a line but ``off_deg`` off its course (the thesis's first
    legs ignore the initial heading: 13-52 deg on s1-s5), the aircraft first deviates to
    that side, unavoidably (1.8-6.6 m: the bank-rate limit holds from release, so rolling in
    to 74 deg takes 0.37 s); rolling out early enough for the autopilot's 200 deg/s bank-rate
    limit, and leading part of the field's own turn rate, it then crosses over to the other
    side by less than 0.4 of that. Measured: 0.08-0.24 of it (0.63 m after 3.27 m at 33 deg
    left). Without the roll-out anticipation it crosses back 1.11-2.59 m at 33 and 48 deg
    (0.60-1.96 m more); before the field lead, the anticipation alone made 48 deg right of
    the line worse (1.31 m against 1.07 m), because rolling out early left the aircraft on
    a steep field it then followed too late."""
    line = Path.polyline([(0.0, 0.0), (60.0, 0.0)])  # due east
    course = math.pi / 2 - side * math.radians(off_deg)  # side 1: heading left (north) of it

    def excursions(**follower_kw) -> tuple[float, float]:
        f, track = _fly(line, (0.0, 0.0), course, t_max_s=10.0, **follower_kw)
        assert f.done and f.issues == ()
        offsets = [side * y for _, _, y, *_ in track]
        return max(offsets), -min(offsets)

    first_m, over_m = excursions()
    assert over_m < 0.4 * first_m, f"{over_m:.2f} m back over after {first_m:.2f} m"
    if off_deg in (33.0, 48.0):
        # The anticipation is what damps it: the plain follower overshoots more.
        _, plain_over_m = excursions(bank_rate_rps=0.0)
        assert plain_over_m > over_m + 0.2


def test_s4_decoupled_plan_passes_both_targets_within_2_m(scenarios_dir):
    sc = load_scenario(scenarios_dir / "s4.yaml")
    plan = make_plan(sc, "decoupled")
    assert sorted(t for u in plan.uavs.values() for t in u.targets) == ["targ1", "targ2"]
    for u in sc.uavs:
        up = plan.uavs[u.id]
        f, track = _fly(up.path, u.position_m, u.course_rad, t_max_s=20.0, origin=sc.origin,
                        aircraft_dir=sc.aircraft_dir)
        assert f.done and not [i for i in f.issues if i.kind == "stall"]
        flown = LineString([(x, y) for _, x, y, *_ in track])
        for tid in up.targets:
            miss = flown.distance(Point(sc.target(tid).position_m))
            assert miss < 2.0, f"{u.id} missed {tid} by {miss:.2f} m"
        # Never into the true no-fly zone.
        for z in sc.nfz:
            assert min(z.signed_distance_m((x, y)) for _, x, y, *_ in track) > 0.0


@pytest.mark.parametrize("name", ["s1", "s2", "s3", "s4", "s5"])
def test_combined_plans_polylines_and_speeds_are_flown_to_the_end(scenarios_dir, name):
    """The combined planner's time-step points (corners the aircraft cannot turn) and the
    speeds between them: the follower reaches the end without stalling and passes every
    target within one minimum turn radius (measured on s1-s5: 0.06-2.4 m, the worst on s4,
    whose first steps turn harder than 6.5 m circles allow)."""
    sc = load_scenario(scenarios_dir / f"{name}.yaml")
    plan = make_plan(sc, "combined")
    r_min = load_envelope(sc.aircraft_dir).min_turn_radius_m
    for u in sc.uavs:
        up = plan.uavs.get(u.id)
        if up is None or not up.targets:
            continue
        speeds = [seg.length_m / dt for seg, dt in zip(up.path.segments, np.diff(up.times_s))]
        assert len(speeds) == len(up.path.segments)
        f, track = _fly(up.path, u.position_m, u.course_rad, t_max_s=30.0, origin=sc.origin,
                        aircraft_dir=sc.aircraft_dir, speeds_mps=speeds)
        assert f.done and "stall" not in [i.kind for i in f.issues]
        assert track[-1][0] < 3 * plan.uavs[u.id].path.length_m / min(speeds)
        flown = LineString([u.position_m] + [(x, y) for _, x, y, *_ in track])
        for tid in up.targets:
            assert flown.distance(Point(sc.target(tid).position_m)) < r_min
