"""Path following flown on the kinematic coordinated-turn mav85 (fast, no JSBSim), with both
lateral laws.

Cross-track errors are measured independently of the follower: the distance from the flown
position to the managed (filleted) path as a shapely line, not the follower's own
``xtrack_m``. "After capture" starts at the first point within 0.2 m of the path flying
within 10 deg of its course.

The kinematic aircraft has a proportional course loop and no roll-rate limit: the followers
get its loop (``LOOP``), the vector field the gains that suit it (``kinematic.GAINS``), and L1
gains designed for it with :mod:`cosim.flight.guidance_design`'s linear model.
"""

from __future__ import annotations

import math

import pytest
from kinematic import GAINS, KinematicUav, fly, xtrack_after_capture  # this folder is on sys.path (no __init__.py)
from scipy.optimize import brentq
from shapely.geometry import LineString, Point

from cosim.flight.course_loop import G_MPS2, CourseLoop, IntegralCompensator, rollout_course_rad
from cosim.flight.guidance import GUIDANCE_LAWS, PathFollower, make_law
from cosim.flight.guidance_design import DAMPING, phase_margin_deg
from cosim.flight.guidance_gains import L1Gains
from cosim.flight.l1 import L1Law
from cosim.flight.path_geometry import wrap_pi
from cosim.flight.path_manager import GuidanceIssue, manage
from cosim.flight.vector_field import VectorFieldLaw
from cosim.planners.path import Arc, Line, Path

V_MPS = 13.41
R_M = 6.5
#: The kinematic aircraft's course loop: phi_c = (V k / g) e, k = 1.6 1/s; 75 deg; no rate limit.
LOOP = CourseLoop(course_kp=V_MPS * 1.6 / G_MPS2, course_ki=0.0,
                  bank_limit_rad=math.radians(75.0), bank_rate_rps=0.0)
#: Its L1 gains, designed as for an aircraft: 50 deg of phase margin with its 0.05 s bank lag
#: and the 50 Hz guidance's delay; the curvature preview centred on that lag. It turns at
#: exactly g tan(bank) / V: its held turn's gain is 1.
L1_GAINS = L1Gains(period_s=brentq(lambda p: phase_margin_deg(p, DAMPING, V_MPS, 0.05, 0.02)
                                   - 50.0, 0.2, 30.0),
                   damping=DAMPING, preview_ahead_s=0.06, preview_exit_s=0.06,
                   preview_window_s=0.1, preview_hold_gain=1.0)

SQUARE = Path.polyline([(0, 0), (40, 0), (40, 40), (0, 40), (0, 0), (40, 0)])
#: A bow tie: two lobes turning opposite ways, 135 deg corners, 40 m and 56.6 m legs.
EIGHT = Path.polyline([(0, 0), (40, 0), (0, 40), (40, 40), (0, 0), (40, 0)])


def _law(name: str, radius_m: float = R_M, loop: CourseLoop = LOOP):
    if name == "l1":
        return L1Law(L1_GAINS, loop)
    vf = {k: v for k, v in GAINS.items() if k != "course_ki_ratio_per_s"}
    return VectorFieldLaw(loop, radius_m, **vf)


def _follower(path: Path, law: str = "l1", *, radius_m: float = R_M,
              loop: CourseLoop = LOOP, **kw) -> PathFollower:
    kw.setdefault("airspeed_mps", V_MPS)
    return PathFollower(path, law=_law(law, radius_m, loop), turn_radius_m=radius_m, loop=loop,
                        **kw)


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

def test_square_corners_get_fillets_at_the_turn_radius():
    segs, issues = manage(SQUARE, R_M)
    arcs = [s.geometry for s in segs if s.is_arc]
    assert issues == []
    assert len(arcs) == 4
    for a in arcs:
        assert a.radius_m == pytest.approx(R_M)
        assert a.sweep_rad == pytest.approx(math.pi / 2)  # all left turns
    # Tangent-continuous and gap-free: each segment starts where the previous ends.
    for a, b in zip(segs, segs[1:], strict=False):
        assert math.dist(a.geometry.end_m, b.geometry.start_m) < 1e-9
        assert wrap_pi(a.course_at(a.length_m) - b.course_at(0.0)) == pytest.approx(0.0, abs=1e-9)
    # The first fillet starts 6.5 m before the corner at (40, 0), as tan(45 deg) says.
    assert arcs[0].start_m == pytest.approx((40 - R_M, 0.0))


def test_already_filleted_path_is_followed_as_given():
    filleted, _ = manage(SQUARE, R_M)
    again, issues = manage(Path(tuple(s.geometry for s in filleted)), R_M)
    assert issues == []
    assert [s.geometry for s in again] == [s.geometry for s in filleted]


def test_corners_are_filleted_at_the_plans_radius_not_the_aircrafts():
    """One turn radius: the follower fillets at the radius it is given (the plan's), and a
    tighter arc in the plan is reported against that radius."""
    f = _follower(SQUARE, radius_m=R_M)
    arcs = [s for s in f.managed_path.segments if isinstance(s, Arc)]
    assert {round(a.radius_m, 9) for a in arcs} == {R_M}
    tight = Path((Line((0.0, 0.0), (10.0, 0.0)), Arc((10.0, 5.05), 5.05, -math.pi / 2, math.pi / 2)))
    issues = _follower(tight).issues
    assert [i.kind for i in issues] == ["arc_radius"]
    assert "5.05 m radius; aircraft min 6.50 m" in issues[0].detail


def test_progress_is_reported_along_the_input_path():
    """Fillets shorten the path; ``s_m`` maps back onto the planner's own arc length."""
    f = _follower(SQUARE)
    cmd = f.update(0.0, 40.0 - R_M + R_M * math.sin(math.pi / 4),
                   R_M - R_M * math.cos(math.pi / 4), math.radians(45), V_MPS)
    # Halfway round the first fillet is the corner of the input path: s = 40 m.
    assert cmd.s_m == pytest.approx(40.0, abs=1e-6)
    assert cmd.segment in (0, 1)


# --- conventions --------------------------------------------------------------------------

@pytest.mark.parametrize("law", GUIDANCE_LAWS)
def test_courses_are_clockwise_from_north_and_xtrack_positive_right(law):
    north = Path.polyline([(0, 0), (0, 100)])
    east = Path.polyline([(0, 0), (100, 0)])
    c = _follower(north, law).update(0.0, 0.0, 10.0, 0.0, V_MPS)
    assert c.course_cmd_rad == pytest.approx(0.0, abs=1e-12) and c.xtrack_m == pytest.approx(0.0)
    c = _follower(east, law).update(0.0, 10.0, 0.0, math.pi / 2, V_MPS)
    assert c.course_cmd_rad == pytest.approx(math.pi / 2)
    # 1 m east of a northbound line is right of it: steer left (west of north).
    c = _follower(north, law).update(0.0, 1.0, 10.0, 0.0, V_MPS)
    assert c.xtrack_m == pytest.approx(1.0) and c.course_cmd_rad < 0.0
    # The command is returned within pi of the measured course (here 350 deg).
    c = _follower(north, law).update(0.0, -1.0, 10.0, math.radians(350), V_MPS)
    assert abs(c.course_cmd_rad - math.radians(350)) < math.pi
    assert c.course_cmd_rad % (2 * math.pi) > 0.0


@pytest.mark.parametrize("law", GUIDANCE_LAWS)
def test_arc_courses_follow_the_turn_direction(law):
    # A right (clockwise) quarter circle about the origin from north to east: at its start
    # (0, 10) the course is east (90 deg) and the centre is to the right.
    right = Path((Arc((0.0, 0.0), 10.0, math.pi / 2, -math.pi / 2),))
    c = _follower(right, law).update(0.0, 0.0, 10.0, math.pi / 2, V_MPS)
    assert c.xtrack_m == pytest.approx(0.0)
    assert c.course_cmd_rad > math.pi / 2  # the turn's bank, fed forward: steer right
    c2 = _follower(right, law).update(0.0, 0.0, 11.0, math.pi / 2, V_MPS)
    assert c2.xtrack_m == pytest.approx(-1.0)  # outside a right turn is left of the path
    assert c2.course_cmd_rad > c.course_cmd_rad  # so steer further right, towards the circle


def test_l1_bank_is_the_lateral_acceleration_of_the_l1_point():
    """On a line, the L1 law banks atan(K V^2 / L1 sin(eta) / g): checked against the
    course command through the proportional course loop (no rate limit, no integral)."""
    law = L1Law(L1_GAINS, LOOP)
    f = PathFollower(Path.polyline([(0, 0), (0, 100)]), law=law, airspeed_mps=V_MPS,
                     turn_radius_m=R_M, loop=LOOP)
    e = 2.0
    cmd = f.update(0.0, e, 10.0, 0.0, V_MPS)
    l1 = law.l1_m(V_MPS)
    assert l1 == pytest.approx(L1_GAINS.period_s * DAMPING * V_MPS / math.pi)
    eta = -math.atan2(e, math.sqrt(l1 ** 2 - e ** 2))
    bank = math.atan(4 * DAMPING ** 2 * V_MPS ** 2 / l1 * math.sin(eta) / G_MPS2)
    assert cmd.course_cmd_rad * LOOP.course_kp == pytest.approx(bank, rel=1e-9)


@pytest.mark.parametrize("bank_deg, path_bank_deg", [(74.0, 0.0), (-74.0, 0.0), (30.0, 0.0),
                                                    (70.0, 70.0), (10.0, 70.0), (-40.0, 25.0)])
def test_rollout_course_is_the_course_turned_while_rolling_at_the_rate_limit(bank_deg,
                                                                               path_bank_deg):
    """Integrate the excess course rate over a roll at the rate limit: it matches."""
    p = math.radians(200.0)
    b0, b1 = math.radians(bank_deg), math.radians(path_bank_deg)
    n = 20000
    dt = abs(b1 - b0) / p / n
    excess = sum((G_MPS2 / V_MPS) * (math.tan(b0 + (b1 - b0) * (k + 0.5) / n) - math.tan(b1)) * dt
                 for k in range(n))
    assert rollout_course_rad(b0, b1, V_MPS, p) == pytest.approx(excess, rel=1e-6, abs=1e-9)
    assert rollout_course_rad(b0, b1, V_MPS, 0.0) == 0.0


def test_unknown_keywords_and_laws_are_rejected():
    with pytest.raises(TypeError):
        _follower(SQUARE, k_pth=1.0)
    with pytest.raises(TypeError):
        PathFollower(SQUARE, _law("l1"), V_MPS, R_M, LOOP)  # keyword-only
    with pytest.raises(ValueError):
        make_law("pursuit", LOOP, R_M, L1_GAINS)
    with pytest.raises(ValueError):
        make_law("l1", LOOP, R_M)  # L1 needs the aircraft's gains


def test_bad_arguments_are_rejected():
    with pytest.raises(ValueError):
        _follower(Path(()))
    with pytest.raises(ValueError):
        _follower(SQUARE, speeds_mps=[13.0, 13.0])
    with pytest.raises(ValueError):
        _follower(SQUARE, radius_m=0.0)
    with pytest.raises(ValueError):
        _follower(SQUARE).loiter(0)
    with pytest.raises(ValueError):
        _follower(SQUARE).loiter(1, radius_m=R_M / 2)
    with pytest.raises(ValueError):
        L1Gains(period_s=0.0, damping=0.7, preview_ahead_s=0.0, preview_exit_s=0.0,
                preview_window_s=0.1, preview_hold_gain=1.0)
    with pytest.raises(ValueError):
        L1Gains(period_s=2.0, damping=0.7, preview_ahead_s=0.0, preview_exit_s=0.0,
                preview_window_s=0.1, preview_hold_gain=0.0)


# --- flying the test paths ----------------------------------------------------------------

@pytest.mark.parametrize("law", GUIDANCE_LAWS)
@pytest.mark.parametrize("path", [SQUARE, EIGHT], ids=["square", "figure-eight"])
def test_filleted_paths_are_flown_within_1_m(path, law):
    uav = KinematicUav(-10.0, -4.0, math.pi / 2)  # 4 m right of the first leg, 10 m before it
    f = _follower(path, law)
    track, cmd = fly(f, uav, t_max_s=60.0)
    assert cmd.done and f.done
    assert f.issues == ()
    xt, cap = _xtrack_after_capture(track, f.managed_path)
    assert xt < 1.0, f"max cross-track after capture {xt:.2f} m"
    assert track[cap].s_m < 40.0 - R_M  # captured on the first leg, before its fillet
    # The whole path was flown (done is not premature): every point is near the track.
    assert _uncovered_m(track, f.managed_path, from_s_m=15.0) < 1.0
    assert cmd.s_m == pytest.approx(path.length_m, abs=0.5)


@pytest.mark.parametrize("law", GUIDANCE_LAWS)
def test_a_long_arc_is_flown_all_the_way_round(law):
    """1.5 turns: the end's half-plane is crossed twice before the arc is done."""
    c = (20.0, R_M * 1.2)
    arc = Arc(c, R_M * 1.2, -math.pi / 2, 3 * math.pi)
    path = Path((Line((0.0, 0.0), (20.0, 0.0)), arc, Line(arc.end_m, (-20.0, arc.end_m[1]))))
    f = _follower(path, law)
    track, cmd = fly(f, KinematicUav(0.0, 0.0, math.pi / 2), t_max_s=60.0)
    assert cmd.done and f.issues == ()
    xt, _ = _xtrack_after_capture(track, path)
    assert xt < 1.0
    on_arc = [p for p in track if 20.0 <= p.s_m <= 20.0 + arc.length_m]
    turned = sum(abs(wrap_pi(math.atan2(b.y_m - c[1], b.x_m - c[0])
                             - math.atan2(a.y_m - c[1], a.x_m - c[0])))
                 for a, b in zip(on_arc, on_arc[1:], strict=False))
    assert turned > math.radians(530)


@pytest.mark.parametrize("law", GUIDANCE_LAWS)
@pytest.mark.parametrize("wind", [(3.0, 0.0), (0.0, 3.0), (-3.0, 0.0), (0.0, -3.0), (2.1, -2.1)])
def test_square_in_wind_with_fillets_for_the_groundspeed(wind, law):
    """Wind-aware: ground course and groundspeed; fillets at 9.5 m suit the downwind
    groundspeed (16.4 m/s)."""
    uav = KinematicUav(-10.0, -4.0, math.pi / 2, wind_mps=wind)
    f = _follower(SQUARE, law, radius_m=9.5)
    track, cmd = fly(f, uav, t_max_s=60.0)
    assert cmd.done and f.issues == ()
    xt, _ = _xtrack_after_capture(track, f.managed_path)
    assert xt < 1.0, f"max cross-track after capture {xt:.2f} m in wind {wind}"


# --- what cannot be followed ---------------------------------------------------------------

def _kinds(issues) -> list[str]:
    return [i.kind for i in issues]


@pytest.mark.parametrize("law", GUIDANCE_LAWS)
def test_polyline_with_corners_too_sharp_terminates_and_reports(law):
    """The combined planner's kind of path: points 10 m apart, 90 deg corners."""
    stair = Path.polyline([(0, 0), (10, 0), (10, 10), (20, 10), (20, 20), (30, 20), (30, 30)])
    f = _follower(stair, law)
    track, cmd = fly(f, KinematicUav(0.0, 0.0, math.pi / 2), t_max_s=60.0)
    assert cmd.done
    assert track[-1].t_s < 2 * stair.length_m / V_MPS
    corners = [i for i in f.issues if i.kind == "corner"]
    assert [i.segment for i in corners] == [1, 2, 3, 4, 5]
    assert corners[0].detail == ("corner at (10.0, 0.0) needs a 5.00 m turn radius; "
                                 "aircraft min 6.50 m")
    assert corners[0].position_m == (10.0, 0.0)
    assert all(isinstance(i, GuidanceIssue) for i in f.issues)
    line = stair.linestring()
    assert max(line.distance(Point(p.x_m, p.y_m)) for p in track) < 3.0


@pytest.mark.parametrize("law", GUIDANCE_LAWS)
def test_hairpins_and_reversals_are_passed_and_reported(law):
    zig = Path.polyline([(0, 0), (10, 0), (2, 3), (12, 5), (3, 9), (14, 10)])
    f = _follower(zig, law)
    track, cmd = fly(f, KinematicUav(0.0, 0.0, math.pi / 2), t_max_s=60.0)
    assert cmd.done and track[-1].t_s < 10.0
    assert _kinds(f.issues).count("corner") == 4
    rev = Path.polyline([(0, 0), (20, 0), (10, 0), (10, 15)])
    f = _follower(rev, law)
    track, cmd = fly(f, KinematicUav(0.0, 0.0, math.pi / 2), t_max_s=60.0)
    assert cmd.done and track[-1].t_s < 10.0
    assert _kinds(f.issues)[0] == "reversal"


@pytest.mark.parametrize("law", GUIDANCE_LAWS)
def test_the_last_line_is_tracked_to_its_end_without_homing(law):
    """No terminal pursuit: 1 m before the end of the last line and 2 m beside it, the
    command is the line's own (the same as on a line going on for 50 m), not a bearing to
    the end point; and the follower is done only once the end is passed."""
    short = _follower(Path.polyline([(0, 0), (20, 0)]), law)
    long = _follower(Path.polyline([(0, 0), (70, 0)]), law)
    for t in (0.0, 0.025):
        a = short.update(t, 19.0, 2.0, math.pi / 2, V_MPS)
        b = long.update(t, 19.0, 2.0, math.pi / 2, V_MPS)
        assert a.course_cmd_rad == pytest.approx(b.course_cmd_rad, abs=1e-12)
        assert not a.done
    bearing_to_end = math.atan2(20.0 - 19.0, 0.0 - 2.0)
    assert abs(wrap_pi(a.course_cmd_rad - bearing_to_end)) > math.radians(30)
    assert short.update(0.05, 20.01, 2.0, math.pi / 2, V_MPS).done


def test_autopilot_course_integrator_is_compensated():
    """A PI course loop integrates every fed-forward bank and banks the aircraft off the next
    leg; with the loop's ki given, the follower takes its copy of the integral off the
    commanded error and flies as with a proportional loop."""
    z_per_s = 0.267  # the mav85 autopilot's course_ki / course_kp
    pi_loop = CourseLoop(LOOP.course_kp, z_per_s * LOOP.course_kp, LOOP.bank_limit_rad, 0.0)
    xt = {}
    for name, uav_ki, loop in [("p", 0.0, LOOP), ("pi-uncompensated", z_per_s * 1.6, LOOP),
                               ("pi", z_per_s * 1.6, pi_loop)]:
        f = _follower(SQUARE, "vector-field", radius_m=9.5, loop=loop)
        uav = KinematicUav(-10.0, -4.0, math.pi / 2, k_course_i_per_s2=uav_ki)
        track, cmd = fly(f, uav, t_max_s=60.0)
        assert cmd.done
        xt[name] = _xtrack_after_capture(track, f.managed_path)[0]
    assert xt["pi-uncompensated"] > 1.5
    assert xt["pi"] == pytest.approx(xt["p"], abs=0.1)


def test_integral_compensator_mirrors_the_autopilot_integral():
    loop = CourseLoop(2.0, 1.0, math.radians(74.0), 0.0)
    comp = IntegralCompensator(loop)
    assert comp.command(0.0, 0.0, 0.1) == pytest.approx(0.1)
    # The autopilot integrated 0.1 rad for 1 s: ki/kp * 0.1 comes off the next command.
    assert comp.command(1.0, 0.0, 0.1) == pytest.approx(0.1 - 0.5 * 0.1)


@pytest.mark.parametrize("law", GUIDANCE_LAWS)
def test_stall_in_a_headwind_stronger_than_the_airspeed(law):
    path = Path.polyline([(0, 0), (100, 0)])
    f = _follower(path, law)
    uav = KinematicUav(0.0, 0.0, math.pi / 2, wind_mps=(-15.0, 0.0))
    track, cmd = fly(f, uav, t_max_s=120.0)
    assert cmd.done
    assert _kinds(f.issues) == ["stall"]
    assert f.stall_s == pytest.approx(4 * math.pi * R_M / V_MPS)
    assert track[-1].t_s == pytest.approx(f.stall_s, abs=0.05)


def test_no_stall_while_progressing_slowly():
    """A 12 m/s headwind leaves 1.4 m/s of groundspeed: slow, but progress."""
    f = _follower(Path.polyline([(0, 0), (30, 0)]))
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


def test_per_segment_airspeed_schedule():
    path = Path.polyline([(0, 0), (30, 0), (60, 0), (90, 0)])  # collinear: no fillets
    speeds = [11.0, 12.5, 13.41]
    f = _follower(path, speeds_mps=speeds)
    track, cmd = fly(f, KinematicUav(0.0, 0.0, math.pi / 2), t_max_s=30.0)
    assert cmd.done
    assert {p.segment: p.airspeed_cmd_mps for p in track} == {0: 11.0, 1: 12.5, 2: 13.41}


def test_replace_path_mid_flight():
    f = _follower(Path.polyline([(0, 0), (5, 0), (5, 1)]))  # a corner issue, kept after replan
    uav = KinematicUav(0.0, -2.0, math.pi / 2)
    fly(f, uav, t_max_s=0.2)
    assert not f.done
    new = Path.polyline([(uav.x_m, uav.y_m), (uav.x_m + 30, uav.y_m), (uav.x_m + 30, uav.y_m + 30)])
    f.replace_path(new)
    assert not f.done
    _, cmd = fly(f, uav, t_max_s=30.0)
    assert cmd.done
    assert _kinds(f.issues)[0] == "corner"  # from the first path


@pytest.mark.parametrize("law", GUIDANCE_LAWS)
@pytest.mark.parametrize("direction", [1, -1])
def test_loiter_after_the_path(direction, law):
    """Done at the end of the path, then round the circle it rolls straight into."""
    f = _follower(Path.polyline([(0, 0), (30, 0)]), law)
    centre = f.loiter(direction, 1.2 * R_M)
    assert centre == pytest.approx((30.0, direction * 1.2 * R_M))
    uav = KinematicUav(0.0, 0.0, math.pi / 2)
    radii, t_done = [], None
    while uav.t_s < 20.0:
        cmd = f.update(uav.t_s, uav.x_m, uav.y_m, uav.course_rad, uav.groundspeed_mps)
        if cmd.done and t_done is None:
            t_done = uav.t_s
        if t_done is not None and uav.t_s > t_done + 3.0:
            radii.append(math.dist((uav.x_m, uav.y_m), centre))
        for _ in range(4):
            uav.step(cmd.course_cmd_rad, 0.005, cmd.airspeed_cmd_mps)
    assert t_done is not None and f.issues == ()
    assert max(abs(r - 1.2 * R_M) for r in radii) < 0.5
