"""Path-following guidance flown on the kinematic coordinated-turn mav85 (fast, no JSBSim).

Cross-track errors are measured independently of the follower: the distance from the flown
position to the managed (filleted) path as a shapely line, not the follower's own
``xtrack_m``. "After capture" starts at the first point within 0.2 m of the path flying
within 10 deg of its course.

The kinematic aircraft has a proportional course loop; it flies with ``kinematic.GAINS``
(the defaults are tuned for the mav85's PI autopilot in JSBSim).
"""

from __future__ import annotations

import math
import time

import pytest
from kinematic import GAINS, KinematicUav, fly, xtrack_after_capture  # this folder is on sys.path (no __init__.py)
from shapely.geometry import LineString, Point

from cosim.flight.guidance import (
    GuidanceCommand,
    Orbit,
    OrbitFollower,
    PathFollower,
    _lead_rad,
    _orbit_correction,
    _rollout_course_rad,
    wrap_pi,
)
from cosim.flight.path_manager import GuidanceIssue, manage
from cosim.planners.path import Arc, Line, Path

V_MPS = 13.41
R_M = 6.5

SQUARE = Path.polyline([(0, 0), (40, 0), (40, 40), (0, 40), (0, 0), (40, 0)])
#: A bow tie: two lobes turning opposite ways, 135 deg corners, 40 m and 56.6 m legs.
EIGHT = Path.polyline([(0, 0), (40, 0), (0, 40), (40, 40), (0, 0), (40, 0)])


def _follower(path: Path, **kw) -> PathFollower:
    kw.setdefault("airspeed_mps", V_MPS)
    kw.setdefault("min_turn_radius_m", R_M)
    return PathFollower(path, **{**GAINS, **kw})


def _xtrack_after_capture(track, path: Path) -> tuple[float, int]:
    """Max distance from the flown track to ``path`` after capture, and the capture index."""
    return xtrack_after_capture([(p.x_m, p.y_m, p.course_rad) for p in track], path)


def _uncovered_m(track, path: Path, from_s_m: float) -> float:
    """Farthest a point of ``path`` (beyond ``from_s_m``) lies from the flown track."""
    flown = LineString([(p.x_m, p.y_m) for p in track])
    worst = 0.0
    s = from_s_m
    while s <= path.length_m:
        worst = max(worst, flown.distance(Point(path.point_at(s))))
        s += 0.5
    return worst


# --- the path manager ---------------------------------------------------------------------

def test_square_corners_get_fillets_at_the_min_turn_radius():
    segs, issues = manage(SQUARE, R_M)
    arcs = [s.geometry for s in segs if s.is_arc]
    assert issues == []
    assert len(arcs) == 4
    for a in arcs:
        assert a.radius_m == pytest.approx(R_M)
        assert a.sweep_rad == pytest.approx(math.pi / 2)  # all left turns
    # Tangent-continuous and gap-free: each segment starts where the previous ends.
    for a, b in zip(segs, segs[1:]):
        assert math.dist(a.geometry.end_m, b.geometry.start_m) < 1e-9
        assert wrap_pi(a.course_at(a.length_m) - b.course_at(0.0)) == pytest.approx(0.0, abs=1e-9)
    # The first fillet starts 6.5 m before the corner at (40, 0), as tan(45 deg) says.
    assert arcs[0].start_m == pytest.approx((40 - R_M, 0.0))


def test_already_filleted_path_is_followed_as_given():
    filleted, _ = manage(SQUARE, R_M)
    again, issues = manage(Path(tuple(s.geometry for s in filleted)), R_M)
    assert issues == []
    assert [s.geometry for s in again] == [s.geometry for s in filleted]


def test_progress_is_reported_along_the_input_path():
    """Fillets shorten the path; ``s_m`` maps back onto the planner's own arc length."""
    f = _follower(SQUARE)
    cmd = f.update(0.0, 40.0 - R_M + R_M * math.sin(math.pi / 4),
                   R_M - R_M * math.cos(math.pi / 4), math.radians(45), V_MPS)
    # Halfway round the first fillet is the corner of the input path: s = 40 m.
    assert cmd.s_m == pytest.approx(40.0, abs=1e-6)
    assert cmd.segment in (0, 1)


# --- conventions --------------------------------------------------------------------------

def test_courses_are_clockwise_from_north_and_xtrack_positive_right():
    north = Path.polyline([(0, 0), (0, 100)])
    east = Path.polyline([(0, 0), (100, 0)])
    c = _follower(north).update(0.0, 0.0, 10.0, 0.0, V_MPS)
    assert c.course_cmd_rad == pytest.approx(0.0, abs=1e-12) and c.xtrack_m == pytest.approx(0.0)
    c = _follower(east).update(0.0, 10.0, 0.0, math.pi / 2, V_MPS)
    assert c.course_cmd_rad == pytest.approx(math.pi / 2)
    # 1 m east of a northbound line is right of it: steer left (west of north).
    c = _follower(north).update(0.0, 1.0, 10.0, 0.0, V_MPS)
    assert c.xtrack_m == pytest.approx(1.0) and c.course_cmd_rad < 0.0
    # The command is returned within pi of the measured course (here 350 deg).
    c = _follower(north).update(0.0, -1.0, 10.0, math.radians(350), V_MPS)
    assert abs(c.course_cmd_rad - math.radians(350)) < math.pi
    assert c.course_cmd_rad % (2 * math.pi) > 0.0


def test_arc_courses_follow_the_turn_direction():
    # A right (clockwise) quarter circle about the origin from north to east: at its start
    # (0, 10) the course is east (90 deg) and the centre is to the right.
    right = Path((Arc((0.0, 0.0), 10.0, math.pi / 2, -math.pi / 2),))
    c = _follower(right, lead_s=0.0).update(0.0, 0.0, 10.0, math.pi / 2, V_MPS)
    assert c.course_cmd_rad == pytest.approx(math.pi / 2) and c.xtrack_m == pytest.approx(0.0)
    c = _follower(right, lead_s=0.0).update(0.0, 0.0, 11.0, math.pi / 2, V_MPS)
    assert c.xtrack_m == pytest.approx(-1.0)  # outside a right turn is left of the path
    assert c.course_cmd_rad > math.pi / 2     # so steer right, towards the circle


@pytest.mark.parametrize("bank_deg, path_bank_deg", [(74.0, 0.0), (-74.0, 0.0), (30.0, 0.0),
                                                    (70.0, 70.0), (10.0, 70.0), (-40.0, 25.0)])
def test_rollout_course_is_the_course_turned_while_rolling_at_the_rate_limit(bank_deg,
                                                                            path_bank_deg):
    """The roll-out anticipation's course, against a step-by-step roll at 200 deg/s from the
    bank to the path's bank, less the path's own turn meanwhile (15.5 deg out of 74 deg)."""
    p, vg = math.radians(200.0), V_MPS
    b, r = math.radians(bank_deg), math.radians(path_bank_deg)
    n = 20000
    dt = abs(b - r) / p / n
    turned = sum(9.80665 / vg * (math.tan(b + (r - b) * (k + 0.5) / n) - math.tan(r)) * dt
                 for k in range(n))
    got = _rollout_course_rad(b, r, vg, p)
    assert got == pytest.approx(turned, rel=1e-4, abs=1e-9)
    if bank_deg == 74.0:
        assert math.degrees(got) == pytest.approx(15.5, abs=0.1)


def test_no_rollout_anticipation_without_a_rate_limit():
    """``bank_rate_rps = 0`` is the plain follower (nothing taken off the command)."""
    line = Path.polyline([(0, 0), (0, 50)])
    plain, anticipating = _follower(line, bank_rate_rps=0.0), _follower(line)
    # Turning hard right at 2.5 rad/s (a 74 deg bank): only the anticipating one rolls out.
    for f in (plain, anticipating):
        f.update(0.0, 1.0, 5.0, 0.3, V_MPS)
    c_plain = plain.update(0.025, 1.0, 5.3, 0.3 + 2.5 * 0.025, V_MPS).course_cmd_rad
    c_ant = anticipating.update(0.025, 1.0, 5.3, 0.3 + 2.5 * 0.025, V_MPS).course_cmd_rad
    assert c_ant < c_plain - math.radians(10.0)
    with pytest.raises(ValueError):
        _follower(line, bank_rate_rps=-1.0)


def test_field_lead_is_the_rate_of_the_fields_pull_along_the_motion():
    """The field lead leads the pull term's rate of change as the aircraft moves: checked
    against a finite difference of the pull along the velocity, on a line and an orbit."""
    lead_s, vg = 0.62, V_MPS
    # Plain kwargs: no integral copy, no roll-out term, no homing; only the lead differs.
    kw = {"course_ki_ratio_per_s": 0.0, "bank_rate_rps": 0.0, "home_s": 0.0,
          "lead_s": lead_s, "preview_s": 0.0, "preview_window_s": 0.01}
    line = Path.polyline([(0, 0), (0, 200)])  # due north, straight: no curvature to lead
    arc = Path((Arc((0.0, 0.0), 10.0, 0.0, 1.5 * math.pi),))  # left, from (10, 0) northwards
    # (path, position, course): right of the line closing at 30 deg; outside the orbit
    # closing on it.
    cases = [(line, (2.0, 50.0), -math.radians(30.0)), (arc, (8.0, 12.0), math.radians(-80.0))]
    for path, (x, y), chi in cases:
        f0 = PathFollower(path, airspeed_mps=V_MPS, min_turn_radius_m=R_M, field_lead=0.0, **kw)
        f1 = PathFollower(path, airspeed_mps=V_MPS, min_turn_radius_m=R_M, field_lead=1.0, **kw)
        c0 = f0.update(0.0, x, y, chi, vg)
        c1 = f1.update(0.0, x, y, chi, vg)
        # The pull term at two points a short step apart along the ground velocity.
        dt = 1e-4
        x2, y2 = x + vg * math.sin(chi) * dt, y + vg * math.cos(chi) * dt
        if path is line:
            pull = [f0._line_correction(x), f0._line_correction(x2)]
        else:
            k = f0.k_orbit
            pull = [_orbit_correction(math.hypot(px, py) - 10.0, 10.0, k, f0.chi_inf_rad)
                    for px, py in ((x, y), (x2, y2))]
        rate = (pull[1] - pull[0]) / dt
        assert abs(rate) > 0.3  # closing fast: there is a rate to lead
        # The lead is of the total rate (the orbit's own, left, plus the pull's), which is
        # within the minimum-radius cap here; the lead is nonlinear in it.
        path_rate = 0.0 if path is line else -vg / 10.0
        assert abs(path_rate + rate) < vg / R_M
        expected = (_lead_rad(path_rate + rate, vg, V_MPS, lead_s)
                    - _lead_rad(path_rate, vg, V_MPS, lead_s))
        assert wrap_pi(c1.course_cmd_rad - c0.course_cmd_rad) == pytest.approx(expected,
                                                                               rel=1e-3)
    with pytest.raises(ValueError):
        PathFollower(line, airspeed_mps=V_MPS, min_turn_radius_m=R_M, field_lead=-0.1)


@pytest.mark.parametrize("off_deg", [20.0, 33.0, 48.0, 60.0])
def test_field_lead_damps_a_capture_with_the_stiff_default_field(off_deg):
    """The JSBSim defaults' stiff line field (2.9 rad/s closing) on the kinematic aircraft's
    1.6 1/s proportional loop (no integrator to compensate, no rate limit to anticipate):
    released on a line ``off_deg`` off its course, the plain field crosses back over by
    0.28-0.33 of the first excursion (measured), leading 0.3 of its turn rate by 0.12-0.13."""
    line = Path.polyline([(0.0, 0.0), (60.0, 0.0)])  # due east

    def ratio(field_lead: float) -> float:
        f = PathFollower(line, airspeed_mps=V_MPS, min_turn_radius_m=R_M,
                         course_ki_ratio_per_s=0.0, bank_rate_rps=0.0, field_lead=field_lead)
        track, cmd = fly(f, KinematicUav(0.0, 0.0, math.pi / 2 - math.radians(off_deg)),
                         t_max_s=10.0)
        assert cmd.done
        offsets = [p.y_m for p in track]
        return -min(offsets) / max(offsets)

    assert ratio(0.0) > 0.25
    assert ratio(0.3) < 0.2


def test_unknown_keywords_are_rejected():
    with pytest.raises(TypeError):
        PathFollower(SQUARE, airspeed_mps=V_MPS, min_turn_radius_m=R_M, k_pth=1.0)
    with pytest.raises(TypeError):
        PathFollower(SQUARE, V_MPS, R_M)  # keyword-only


def test_bad_arguments_are_rejected():
    with pytest.raises(ValueError):
        _follower(Path(()))
    with pytest.raises(ValueError):
        _follower(SQUARE, speeds_mps=[13.0, 13.0])
    with pytest.raises(ValueError):
        _follower(SQUARE, min_turn_radius_m=0.0)
    with pytest.raises(ValueError):
        OrbitFollower(Orbit((0.0, 0.0), 5.0, 1), airspeed_mps=V_MPS, min_turn_radius_m=R_M)
    with pytest.raises(ValueError):
        Orbit((0.0, 0.0), 8.0, 0)


# --- flying the test paths ----------------------------------------------------------------

@pytest.mark.parametrize("path", [SQUARE, EIGHT], ids=["square", "figure-eight"])
def test_filleted_paths_are_flown_within_1_m(path):
    uav = KinematicUav(-10.0, -4.0, math.pi / 2)  # 4 m right of the first leg, 10 m before it
    f = _follower(path)
    track, cmd = fly(f, uav, t_max_s=60.0)
    assert cmd.done and f.done
    assert f.issues == ()
    xt, cap = _xtrack_after_capture(track, f.managed_path)
    assert xt < 1.0, f"max cross-track after capture {xt:.2f} m"
    assert track[cap].s_m < 40.0 - R_M  # captured on the first leg, before its fillet
    # The whole path was flown (done is not premature): every point is near the track.
    assert _uncovered_m(track, f.managed_path, from_s_m=15.0) < 1.0
    assert cmd.s_m == pytest.approx(path.length_m, abs=0.5)


def test_a_long_arc_is_flown_all_the_way_round():
    """1.5 turns: the end's half-plane is crossed twice before the arc is done."""
    c = (20.0, R_M * 1.2)
    arc = Arc(c, R_M * 1.2, -math.pi / 2, 3 * math.pi)
    path = Path((Line((0.0, 0.0), (20.0, 0.0)), arc, Line(arc.end_m, (-20.0, arc.end_m[1]))))
    uav = KinematicUav(0.0, 0.0, math.pi / 2)
    f = _follower(path)
    track, cmd = fly(f, uav, t_max_s=60.0)
    assert cmd.done and f.issues == ()
    xt, _ = _xtrack_after_capture(track, path)
    assert xt < 1.0
    # Angular progress about the centre while on the arc: the full 540 deg.
    on_arc = [p for p in track if 20.0 <= p.s_m <= 20.0 + arc.length_m]
    turned = sum(abs(wrap_pi(math.atan2(b.y_m - c[1], b.x_m - c[0])
                             - math.atan2(a.y_m - c[1], a.x_m - c[0])))
                 for a, b in zip(on_arc, on_arc[1:]))
    assert turned > math.radians(530)


def test_pre_filleted_path_flies_like_the_polyline():
    f_poly = _follower(SQUARE)
    f_arcs = _follower(f_poly.managed_path)
    t1, _ = fly(f_poly, KinematicUav(-10.0, -4.0, math.pi / 2), t_max_s=60.0)
    t2, _ = fly(f_arcs, KinematicUav(-10.0, -4.0, math.pi / 2), t_max_s=60.0)
    assert len(t1) == len(t2)
    assert max(math.hypot(a.x_m - b.x_m, a.y_m - b.y_m) for a, b in zip(t1, t2)) < 1e-9


@pytest.mark.parametrize("wind", [(3.0, 0.0), (0.0, 3.0), (-3.0, 0.0), (0.0, -3.0), (2.1, -2.1)])
def test_square_in_wind_with_fillets_for_the_groundspeed(wind):
    """Wind-aware: ground course and groundspeed. Fillets must suit the downwind groundspeed:
    16.4 m/s needs 7.9 m circles at the 74 deg bank limit, so the square is filleted at 9.5 m
    (the same 20 % margin as 6.5 m in still air).
    """
    uav = KinematicUav(-10.0, -4.0, math.pi / 2, wind_mps=wind)
    f = _follower(SQUARE, min_turn_radius_m=9.5)
    track, cmd = fly(f, uav, t_max_s=60.0)
    assert cmd.done and f.issues == ()
    xt, _ = _xtrack_after_capture(track, f.managed_path)
    assert xt < 1.0, f"max cross-track after capture {xt:.2f} m in wind {wind}"


# --- what cannot be followed ---------------------------------------------------------------

def _kinds(issues) -> list[str]:
    return [i.kind for i in issues]


def test_polyline_with_corners_too_sharp_terminates_and_reports():
    """The combined planner's kind of path: points 10 m apart, 90 deg corners."""
    stair = Path.polyline([(0, 0), (10, 0), (10, 10), (20, 10), (20, 20), (30, 20), (30, 30)])
    f = _follower(stair)
    track, cmd = fly(f, KinematicUav(0.0, 0.0, math.pi / 2), t_max_s=60.0)
    assert cmd.done
    assert track[-1].t_s < 2 * stair.length_m / V_MPS
    corners = [i for i in f.issues if i.kind == "corner"]
    assert [i.segment for i in corners] == [1, 2, 3, 4, 5]
    assert corners[0].detail == ("corner at (10.0, 0.0) needs a 5.00 m turn radius; "
                                 "aircraft min 6.50 m")
    assert corners[0].position_m == (10.0, 0.0)
    assert all(isinstance(i, GuidanceIssue) for i in f.issues)
    # Every issue record is frozen.
    with pytest.raises(AttributeError):
        corners[0].kind = "x"  # type: ignore[misc]
    # It swings wide of the 5 m fillets, but only by what the 6.5 m turns force (2.4 m
    # measured from the input polyline's corners).
    line = stair.linestring()
    assert max(line.distance(Point(p.x_m, p.y_m)) for p in track) < 3.0


def test_hairpins_and_reversals_are_passed_and_reported():
    zig = Path.polyline([(0, 0), (10, 0), (2, 3), (12, 5), (3, 9), (14, 10)])
    f = _follower(zig)
    track, cmd = fly(f, KinematicUav(0.0, 0.0, math.pi / 2), t_max_s=60.0)
    assert cmd.done and track[-1].t_s < 10.0
    assert _kinds(f.issues).count("corner") == 4
    assert "needs a 0.77 m turn radius" in f.issues[0].detail

    rev = Path.polyline([(0, 0), (20, 0), (10, 0), (10, 15)])
    f = _follower(rev)
    track, cmd = fly(f, KinematicUav(0.0, 0.0, math.pi / 2), t_max_s=60.0)
    assert cmd.done and track[-1].t_s < 10.0
    assert _kinds(f.issues)[0] == "reversal"


def test_first_corner_inside_the_turn_circle():
    """Heading east from (0, 0), a corner 3 m ahead turning back west-north-west is inside the
    aircraft's turn circle: it cannot be reached; the follower moves on."""
    path = Path.polyline([(0, 0), (3, 0), (-20, 8), (-60, 8)])
    f = _follower(path)
    track, cmd = fly(f, KinematicUav(0.0, 0.0, math.pi / 2), t_max_s=60.0)
    assert cmd.done and track[-1].t_s < 10.0
    assert _kinds(f.issues)[0] == "corner"
    assert "overshoot" in _kinds(f.issues)
    # Yet it ends up on the last leg.
    last = LineString([(-20, 8), (-60, 8)])
    assert last.distance(Point(track[-1].x_m, track[-1].y_m)) < 1.0


def test_end_point_homing_when_the_last_line_is_not_captured():
    """s4's first legs: 15 m to the target, 52 deg off the initial course. Following the line
    alone passes 3.1 m beside the target; steering at the end in the last 1.2 s hits it."""
    start, target = (20.5, 15.0), (30.0, 27.0)
    misses = {}
    for home_s in (0.0, 1.2):
        f = _follower(Path.polyline([start, target]), home_s=home_s)
        track, cmd = fly(f, KinematicUav(*start, math.pi / 2), t_max_s=10.0)
        assert cmd.done
        flown = LineString([start] + [(p.x_m, p.y_m) for p in track])
        misses[home_s] = flown.distance(Point(target))
    assert misses[0.0] > 2.0
    assert misses[1.2] < 1.0


def test_autopilot_course_integrator_is_compensated():
    """A PI course loop integrates the lead's course error through every turn and banks the
    aircraft off the next leg (2.4 m here, on gentle 9.5 m fillets the bank limit does not
    stop). With the loop's ki/kp given, the follower takes its copy of the integral off the
    commanded error and the flight is as good as with a proportional loop (0.2 m)."""
    z_per_s = 0.267  # the mav85 autopilot's course_ki / course_kp
    xt = {}
    for ki_on, comp in [(False, 0.0), (True, 0.0), (True, z_per_s)]:
        f = _follower(SQUARE, min_turn_radius_m=9.5, course_ki_ratio_per_s=comp,
                      bank_limit_rad=math.radians(75.0))
        uav = KinematicUav(-10.0, -4.0, math.pi / 2,
                           k_course_i_per_s2=z_per_s * 1.6 if ki_on else 0.0)
        track, cmd = fly(f, uav, t_max_s=60.0)
        assert cmd.done
        xt[(ki_on, comp)] = _xtrack_after_capture(track, f.managed_path)[0]
    assert xt[(True, 0.0)] > 1.5
    assert xt[(True, z_per_s)] < 0.5
    assert xt[(True, z_per_s)] == pytest.approx(xt[(False, 0.0)], abs=0.1)
    with pytest.raises(ValueError):
        _follower(SQUARE, course_ki_ratio_per_s=0.2, lead_s=0.0)


def test_stall_in_a_headwind_stronger_than_the_airspeed():
    path = Path.polyline([(0, 0), (100, 0)])
    f = _follower(path)
    uav = KinematicUav(0.0, 0.0, math.pi / 2, wind_mps=(-15.0, 0.0))
    track, cmd = fly(f, uav, t_max_s=120.0)
    assert cmd.done
    assert _kinds(f.issues) == ["stall"]
    assert f.stall_s == pytest.approx(4 * math.pi * R_M / V_MPS)
    assert track[-1].t_s == pytest.approx(f.stall_s, abs=0.05)
    f = _follower(path, stall_s=1.5)
    track, cmd = fly(f, KinematicUav(0.0, 0.0, math.pi / 2, wind_mps=(-15.0, 0.0)),
                     t_max_s=120.0)
    assert cmd.done and track[-1].t_s == pytest.approx(1.5, abs=0.05)


def test_no_stall_while_progressing_slowly():
    """A 12 m/s headwind leaves 1.4 m/s of groundspeed: slow, but progress."""
    path = Path.polyline([(0, 0), (30, 0)])
    f = _follower(path)
    track, cmd = fly(f, KinematicUav(0.0, 0.0, math.pi / 2, wind_mps=(-12.0, 0.0)),
                     t_max_s=60.0)
    assert cmd.done and f.issues == ()
    assert track[-1].t_s == pytest.approx(30.0 / (V_MPS - 12.0), rel=0.05)


def test_single_point_path_is_done_at_once():
    f = _follower(Path.polyline([(5.0, 5.0)]))
    assert f.update(0.0, 0.0, 0.0, 0.0, V_MPS).done


def test_done_is_sticky():
    f = _follower(Path.polyline([(0, 0), (10, 0)]))
    track, cmd = fly(f, KinematicUav(0.0, 0.0, math.pi / 2), t_max_s=10.0)
    assert cmd.done
    again = f.update(track[-1].t_s + 1.0, 30.0, 5.0, math.pi / 2, V_MPS)
    assert again.done and again.segment == 0


# --- speeds, replanning, loiter -----------------------------------------------------------

def test_per_segment_airspeed_schedule():
    path = Path.polyline([(0, 0), (30, 0), (60, 0), (90, 0)])  # collinear: no fillets
    speeds = [11.0, 12.5, 13.41]
    f = _follower(path, speeds_mps=speeds)
    track, cmd = fly(f, KinematicUav(0.0, 0.0, math.pi / 2), t_max_s=30.0)
    assert cmd.done
    seen = {p.segment: p.airspeed_cmd_mps for p in track}
    assert seen == {0: 11.0, 1: 12.5, 2: 13.41}
    for p in track:
        assert p.airspeed_cmd_mps == speeds[p.segment]


def test_replace_path_mid_flight():
    f = _follower(Path.polyline([(0, 0), (5, 0), (5, 1)]))  # a corner issue, kept after replan
    uav = KinematicUav(0.0, -2.0, math.pi / 2)
    first, _ = fly(f, uav, t_max_s=0.2)
    assert not f.done
    new = Path.polyline([(uav.x_m, uav.y_m), (uav.x_m + 30, uav.y_m), (uav.x_m + 30, uav.y_m + 30)])
    f.replace_path(new)
    assert not f.done
    track, cmd = fly(f, uav, t_max_s=30.0)
    assert cmd.done
    assert _kinds(f.issues)[0] == "corner"  # from the first path
    assert f.path is new
    xt = max(f.managed_path.linestring(0.05).distance(Point(p.x_m, p.y_m)) for p in track)
    assert xt < 1.0


def test_loiter_after_the_path():
    f = _follower(SQUARE)
    uav = KinematicUav(-10.0, -4.0, math.pi / 2)
    fly(f, uav, t_max_s=60.0)
    orbit = f.loiter_orbit(direction=1)
    assert orbit.radius_m == R_M
    end = f.managed_path.end_m
    assert math.dist(orbit.center_m, end) == pytest.approx(R_M)
    assert orbit.center_m == pytest.approx((40.0, R_M))  # left of the eastbound last leg
    o = OrbitFollower(orbit, airspeed_mps=V_MPS, min_turn_radius_m=R_M,
                      k_orbit=GAINS["k_orbit"],
                      course_ki_ratio_per_s=GAINS["course_ki_ratio_per_s"])
    t0 = uav.t_s
    radii = []
    while uav.t_s < t0 + 20.0:
        cmd = o.update(uav.t_s, uav.x_m, uav.y_m, uav.course_rad, uav.groundspeed_mps)
        assert isinstance(cmd, GuidanceCommand) and not cmd.done
        for _ in range(4):
            uav.step(cmd.course_cmd_rad, 0.005)
        radii.append(math.dist((uav.x_m, uav.y_m), orbit.center_m))
    # Rolling into a minimum-radius circle from the end of the path (0.45 m measured), then
    # settled within 5 s (0.04 m measured).
    assert max(abs(r - R_M) for r in radii) < 1.0
    assert max(abs(r - R_M) for r in radii[5 * 200:]) < 0.2
    # Counter-clockwise and going round: 20 s at 13.41 m/s is about 6.6 turns.
    assert cmd.s_m == pytest.approx(20.0 * V_MPS, rel=0.05)


@pytest.mark.parametrize("direction", [1, -1])
def test_loiter_mode_rolls_into_the_circle_like_a_fillet(direction):
    """Set before the end, the loiter circle is previewed like any fillet."""
    f = _follower(SQUARE)
    orbit = f.loiter(direction=direction, radius_m=1.2 * R_M)
    uav = KinematicUav(-10.0, -4.0, math.pi / 2)
    t_done, radii, cmd = None, [], None
    while uav.t_s < 60.0:
        cmd = f.update(uav.t_s, uav.x_m, uav.y_m, uav.course_rad, uav.groundspeed_mps)
        if cmd.done and t_done is None:
            t_done = uav.t_s
        if t_done is not None:
            radii.append((uav.t_s - t_done, math.dist((uav.x_m, uav.y_m), orbit.center_m)))
            if uav.t_s > t_done + 15.0:
                break
        for _ in range(4):
            uav.step(cmd.course_cmd_rad, 0.005)
    assert t_done is not None and cmd.done and f.issues == ()
    assert t_done == pytest.approx(SQUARE.length_m / V_MPS, rel=0.1)  # done at the path's end
    assert max(abs(r - orbit.radius_m) for _, r in radii) < 0.5
    assert max(abs(r - orbit.radius_m) for t, r in radii if t > 5.0) < 0.1
    assert cmd.s_m > SQUARE.length_m + 150.0  # s keeps growing round the circle
    # The filleted path reported excludes the circle.
    assert f.managed_path.length_m < SQUARE.length_m


def test_loiter_after_holding_at_the_end():
    f = _follower(Path.polyline([(0, 0), (20, 0)]))
    uav = KinematicUav(0.0, 0.0, math.pi / 2)
    track, cmd = fly(f, uav, t_max_s=10.0)
    assert cmd.done
    orbit = f.loiter(direction=-1)
    radii = []
    while uav.t_s < 20.0:
        cmd = f.update(uav.t_s, uav.x_m, uav.y_m, uav.course_rad, uav.groundspeed_mps)
        for _ in range(4):
            uav.step(cmd.course_cmd_rad, 0.005)
        radii.append(math.dist((uav.x_m, uav.y_m), orbit.center_m))
    assert cmd.done
    assert max(abs(r - R_M) for r in radii[-200:]) < 0.2
    with pytest.raises(ValueError):
        f.loiter(radius_m=R_M / 2)


@pytest.mark.parametrize("start", [(30.0, -5.0, 0.0), (2.0, 1.0, 1.0), (-20.0, 20.0, 2.0)])
def test_orbit_capture_from_anywhere(start):
    orbit = Orbit((0.0, 0.0), 1.2 * R_M, -1)
    o = OrbitFollower(orbit, airspeed_mps=V_MPS, min_turn_radius_m=R_M,
                      k_orbit=GAINS["k_orbit"],
                      course_ki_ratio_per_s=GAINS["course_ki_ratio_per_s"])
    uav = KinematicUav(*start)
    errors = []
    while uav.t_s < 20.0:
        cmd = o.update(uav.t_s, uav.x_m, uav.y_m, uav.course_rad, uav.groundspeed_mps)
        for _ in range(4):
            uav.step(cmd.course_cmd_rad, 0.005)
        errors.append((uav.t_s, math.hypot(uav.x_m, uav.y_m) - orbit.radius_m))
    assert max(abs(e) for t, e in errors if t > 10.0) < 0.2
    assert cmd.s_m > 0.0  # progress counts in the orbit's own direction (clockwise here)


def test_update_cost_is_small():
    """Pure float arithmetic: 20 aircraft at 50 Hz must cost next to nothing."""
    f = _follower(EIGHT)
    uav = KinematicUav(-10.0, -4.0, math.pi / 2)
    n, spent = 0, 0.0
    while not f.done and uav.t_s < 60.0:
        t0 = time.perf_counter()
        cmd = f.update(uav.t_s, uav.x_m, uav.y_m, uav.course_rad, uav.groundspeed_mps)
        spent += time.perf_counter() - t0
        n += 1
        uav.step(cmd.course_cmd_rad, 0.02)
    assert spent / n < 50e-6, f"{spent / n * 1e6:.1f} us per update"
