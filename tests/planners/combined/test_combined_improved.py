"""The ``improved`` formulation on seeded random scenarios and its options."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import pytest
from combined_cases import L_ZONE, random_scenario, segment_incursion_m
from shapely.geometry import Point, Polygon

from cosim.planners.combined import build, plan_combined, prepare
from cosim.planners.combined.zones import circumscribed, convex_decomposition
from cosim.planners.path import Path
from cosim.planners.plan import Plan, UavPlan
from cosim.scenario.load import load_scenario
from cosim.scenario.model import CircleZone, Threat


def _options(sc, **kw):
    return dataclasses.replace(sc, planner=dataclasses.replace(
        sc.planner, combined=dataclasses.replace(sc.planner.combined, **kw)))


@pytest.mark.parametrize("seed", range(6))
def test_no_segment_cuts_a_true_zone_and_every_target_is_visited(seed):
    sc = random_scenario(seed, n_uavs=2 + seed % 2)
    assert any(len(z.vertices_m) == 6 for z in sc.nfz if hasattr(z, "vertices_m"))  # the L zone
    plan = plan_combined(sc)
    assert plan.status == "optimal"
    assert plan.gap is not None and 0.0 <= plan.gap <= 1e-4
    visited = sorted(t for u in plan.uavs.values() for t in u.targets)
    assert visited == sorted(t.id for t in sc.targets)
    for uid, steps in plan.details["steps"].items():
        assert len(steps) == sc.planner.combined.time_steps + 1
        for a, b in itertools.pairwise(steps):
            for z in sc.nfz:
                assert segment_incursion_m(a, b, z) == 0.0, (uid, a, b, z.id)
    for up in plan.uavs.values():
        for tid, s_m in zip(up.targets, up.target_s_m, strict=True):
            assert Point(up.path.point_at(s_m)).distance(Point(sc.target(tid).position_m)) < 1e-4


def test_thesis_zones_leave_room_inside_the_circle_the_improved_ones_do_not():
    """The thesis's inscribed rectangles let a step point sit inside the true circle (the
    notes measured 0.40 m); the improved formulation's polygon contains the circle, and on
    s4 its plan stays out of the circle everywhere, segments included."""
    from cosim.planners.combined.zones import thesis_rectangles

    zone = CircleZone("nfz1", (19.0, 19.0), 3.0)
    gap_point = (19.0 + 2.9 * math.cos(math.radians(15)), 19.0 + 2.9 * math.sin(math.radians(15)))
    assert zone.signed_distance_m(gap_point) < 0.0
    assert not any(r.contains(gap_point) for r in thesis_rectangles(zone))
    sc = load_scenario("scenarios/s4.yaml")
    improved_pb = prepare(_options(sc, formulation="improved"))
    assert any(pc.contains(gap_point) for pc in improved_pb.pieces)
    improved = plan_combined(_options(sc, formulation="improved", warm_start=False))
    assert improved.status == "optimal"
    for st in improved.details["steps"].values():
        for a, b in itertools.pairwise(st):
            assert segment_incursion_m(a, b, sc.nfz[0]) == 0.0


def test_minimum_speed_holds_at_every_step():
    sc = random_scenario(1, n_uavs=2, vmin_mps=9.0)
    plan = plan_combined(sc)
    for up in plan.uavs.values():
        speeds = np.hypot(*np.asarray(up.velocities_mps)[1:].T)
        # Beyond one face of the inner polygon whose faces are at vmin: |v| >= vmin exactly.
        assert np.all(speeds >= 9.0 - 1e-5), speeds
    free = plan_combined(random_scenario(1, n_uavs=2))
    assert plan.objective >= free.objective - 1e-9


def test_visits_three_times_at_distinct_steps():
    sc = random_scenario(2, n_uavs=3, n_zones=1, visits=3, time_steps=5)
    sc = dataclasses.replace(sc, targets=sc.targets[:1])
    plan = plan_combined(sc)
    visits = [(t, u.uav_id) for u in plan.uavs.values() for t in u.targets]
    assert len(visits) == 3
    b = plan.details["visits"]
    assert len({step for step, _, _ in b}) == 3


def test_one_target_per_uav():
    sc = random_scenario(4, n_uavs=3, one_target_per_uav=True)
    plan = plan_combined(sc)
    assert all(len(set(u.targets)) <= 1 for u in plan.uavs.values())
    assert sorted(t for u in plan.uavs.values() for t in u.targets) == sorted(t.id for t in sc.targets)


def test_threat_cost_keeps_steps_out_of_range():
    sc = random_scenario(5, n_uavs=2, n_zones=1)
    free = plan_combined(sc)
    # A threat centred on the free plan's first step of a tasked UAV (not on a target)...
    uid = next(u for u, p in free.uavs.items() if p.targets)
    centre = tuple(free.details["steps"][uid][1])
    assert all(math.dist(centre, t.position_m) > 4.0 for t in sc.targets)
    threat = Threat("sam", centre, 2.0, 0.9)

    def steps_inside(plan):
        return sum(math.dist(p, centre) < threat.range_m - 1e-6 for s in plan.details["steps"].values() for p in s[1:])

    assert steps_inside(free) >= 1
    # ... priced above a whole time step: the plan keeps every step out of its range.
    costly = plan_combined(dataclasses.replace(_options(sc, threat_cost=5.0), threats=(threat,)))
    assert steps_inside(costly) == 0
    # Free of charge, the threat changes nothing.
    cheap = plan_combined(dataclasses.replace(_options(sc, threat_cost=0.0), threats=(threat,)))
    assert cheap.objective == pytest.approx(free.objective, abs=1e-6)


def test_tie_break_picks_a_shortest_time_optimal_path():
    sc = _options(load_scenario("scenarios/s4.yaml"), formulation="improved", warm_start=False)
    short = plan_combined(sc)
    loose = plan_combined(_options(sc, tie_break=0.0))
    # The same times: the length stage keeps the primary objective at its optimum ...
    assert short.objective == pytest.approx(loose.objective, abs=1e-9)
    assert "length" in short.details["stages"] and "length" not in loose.details["stages"]

    def length(p):  # the 16-gon length the stage minimises, over all steps
        from cosim.planners.combined.lexico import LENGTH_SIDES
        from cosim.planners.combined.rowlib import polygon_coefficients
        u = polygon_coefficients(LENGTH_SIDES)
        return sum(np.max(np.diff(np.asarray(s), axis=0) @ u.T, axis=1).sum() for s in p.details["steps"].values())

    # ... and the decided plan is never longer in the length it minimises.
    assert length(short) <= length(loose) + 1e-6
    assert short.details["length_m"] == pytest.approx(length(short), abs=1e-5)


def test_identical_uavs_get_symmetry_rows_and_different_ones_do_not():
    sc = random_scenario(3, n_uavs=2, n_zones=1)
    twin = dataclasses.replace(sc.uavs[0], id="twin")
    sym = dataclasses.replace(sc, uavs=(sc.uavs[0], twin))
    milp = build(prepare(sym))
    assert milp.info["symmetric_groups"] == [[sc.uavs[0].id, "twin"]]
    assert "symmetry" in milp.families
    assert "symmetry" not in build(prepare(sc)).families
    plan = plan_combined(sym)
    last = {u: 0 for u in (sc.uavs[0].id, "twin")}
    for step, uid, _ in plan.details["visits"]:
        last[uid] = max(last[uid], step)
    assert plan.status == "optimal"
    assert last[sc.uavs[0].id] >= last["twin"]  # the symmetry row orders identical UAVs


def test_time_limit_reports_the_best_plan_and_its_gap():
    # Four UAVs, four zones, twelve steps: far from proved in 8 s (the ten-step, three-zone
    # case of the previous version of this test proved optimal in 9-27 s once the completion
    # time was solved first, so it no longer tested the limit). Started, as by default, from
    # the decoupled plan: its visits complete within the start's time share even on a loaded
    # machine (a hand-made straight-line start, through the zones, did not at load 6 on two
    # cores, and then HiGHS found no plan at all).
    sc = random_scenario(4, n_uavs=4, n_zones=4, time_steps=12, dt_s=0.6, time_limit_s=8.0)
    o = dataclasses.replace(sc.planner.combined, warm_start=True)
    plan = plan_combined(dataclasses.replace(sc, planner=dataclasses.replace(sc.planner, combined=o)))
    assert plan.details["warm_start"]["source"] == "decoupled"
    assert plan.details["warm_start"]["status"] == "given"
    assert plan.status == "time_limit"
    assert plan.gap is not None and plan.gap > 0.0
    assert plan.details["bound"] < plan.objective
    # The limit covers the completion and every stage (HiGHS may overrun it a little; the
    # factor leaves room for a loaded machine).
    assert plan.solve_s < 2.0 * 8.0
    assert plan.details["stages"]["length"]["status"] == "skipped: time_limit_s reached"
    assert plan.to_json()["gap"] == pytest.approx(plan.gap, abs=1e-4)


def test_warm_start_from_a_decoupled_plan(monkeypatch):
    sc = _options(load_scenario("scenarios/s4.yaml"), formulation="improved", time_steps=6, dt_s=0.5)
    cold = plan_combined(_options(sc, warm_start=False))
    # A hand-made "decoupled" plan: straight lines, uav1 -> targ1, uav2 -> targ2.
    uavs = {}
    for u, t in (("uav1", "targ1"), ("uav2", "targ2")):
        path = Path.polyline([sc.uav(u).position_m, sc.target(t).position_m])
        uavs[u] = UavPlan(u, (t,), path, path.waypoints(), target_s_m=(path.length_m,))
    start = Plan(sc.name, "decoupled", "optimal", 0.0, uavs)
    warm = plan_combined(sc, warm_start=start)
    assert warm.details["warm_start"]["status"] == "given"
    assert warm.objective == pytest.approx(cold.objective, rel=1e-5)


def test_warm_start_from_the_decoupled_planner_when_it_exists():
    pytest.importorskip("cosim.planners.decoupled")
    sc = _options(load_scenario("scenarios/s4.yaml"), formulation="improved", time_steps=12, dt_s=0.25)
    plan = plan_combined(sc)
    ws = plan.details["warm_start"]
    assert ws["source"] == "decoupled" and ws["status"] == "given", ws
    assert ws["completion_s"] > 0.0 and plan.solve_s >= ws["completion_s"]
    cold = plan_combined(_options(sc, warm_start=False))
    assert plan.status == cold.status == "optimal"
    assert plan.objective == pytest.approx(cold.objective, rel=1e-5)


def test_circles_are_circumscribed_and_polygons_split_convex():
    pc = circumscribed("c", (3.0, 4.0), 2.0, 8)
    circle = Point(3.0, 4.0).buffer(2.0, quad_segs=64)
    assert Polygon(pc.vertices_m).buffer(1e-9).contains(circle)
    pieces = convex_decomposition(Polygon(L_ZONE))
    assert len(pieces) >= 2
    assert all(abs(p.convex_hull.area - p.area) < 1e-9 for p in pieces)
    union = pieces[0]
    for p in pieces[1:]:
        union = union.union(p)
    assert union.symmetric_difference(Polygon(L_ZONE)).area < 1e-9


def test_circle_zone_in_the_improved_plan_details():
    sc = random_scenario(0, n_uavs=2, n_zones=2)
    plan = plan_combined(sc)
    used = plan.details["zones_used"]
    hill = next(z for z in sc.nfz if isinstance(z, CircleZone))
    poly = [u for u in used if u["zone"] == hill.id]
    assert len(poly) == 1
    assert Polygon(poly[0]["vertices_m"]).contains(Point(hill.center_m).buffer(hill.radius_m))
    assert len([u for u in used if u["zone"] == "ridge"]) >= 2
    assert plan.details["formulation"] == "improved"


def test_target_values_order_the_visits():
    """Mirror-image targets: the more valuable one is served first, whichever it is."""
    from cosim.scenario.model import Battlefield, CombinedOptions, PlannerOptions, Scenario, Target, Uav

    def first_visit(values):
        sc = Scenario(name="values", battlefield=Battlefield(0, 0, 60, 60), altitude_m=50, aircraft="mav85",
                      uavs=(Uav("uav1", (10.0, 30.0), (13.41, 0.0)),),
                      targets=(Target("north", (25.0, 36.0), values[0]), Target("south", (25.0, 24.0), values[1])),
                      planner=PlannerOptions(combined=CombinedOptions(formulation="improved", time_steps=5,
                                                                      warm_start=False)))
        return plan_combined(sc).uavs["uav1"].targets[0]

    assert first_visit((300.0, 100.0)) == "north"
    assert first_visit((100.0, 300.0)) == "south"


def test_three_visits_with_one_target_per_uav():
    sc = random_scenario(2, n_uavs=2, n_zones=1, visits=3, time_steps=6, one_target_per_uav=True)
    sc = dataclasses.replace(sc, targets=sc.targets[:2])
    plan = plan_combined(sc)
    per_target: dict[str, list[int]] = {}
    for step, _uid, tid in plan.details["visits"]:
        per_target.setdefault(tid, []).append(step)
    assert sorted(per_target) == sorted(t.id for t in sc.targets)
    assert all(len(v) == 3 and len(set(v)) == 3 for v in per_target.values())
    assert all(len(set(u.targets)) <= 1 for u in plan.uavs.values())


def test_completed_start_is_feasible_for_the_whole_model():
    """The per-UAV completion gives every integer column; HiGHS accepts it at once."""
    from cosim.planners.combined import solve as highs
    from cosim.planners.combined.completion import complete_start

    sc = random_scenario(3, n_uavs=3, n_zones=3, vmin_mps=6.0,
                         threats=(Threat("sam", (20.0, 15.0), 3.0, 0.5),), threat_cost=0.5)
    twin = dataclasses.replace(sc.uavs[0], id="twin")
    sc = dataclasses.replace(sc, uavs=(*sc.uavs, twin))
    pb = prepare(sc)
    milp = build(pb)
    b = np.zeros(milp.blocks["b"].shape)
    # The first target to "twin" and none to its identical uav1, so the completion must swap
    # their plans to satisfy the symmetry row (tp[uav1] >= tp[twin]).
    assert milp.info["symmetric_groups"] == [[sc.uavs[0].id, "twin"]]
    for i in range(pb.nw):
        p = (3, 1, 2)[i]
        t = int(np.flatnonzero(milp.col_hi[milp.blocks["b"]][i, p] > 0.5)[-1])
        b[i, p, t] = 1.0
    got = complete_start(milp, pb, b, 20.0)
    assert got is not None
    idx, val, _ = got
    assert np.all(milp.integrality[idx] == 1)
    assert set(idx) == set(np.flatnonzero(milp.integrality == 1))
    # With every integer fixed to the start, what is left is an LP: it must be feasible.
    lo, hi = milp.col_lo.copy(), milp.col_hi.copy()
    lo[idx] = hi[idx] = val
    sol = highs.run(highs.load(dataclasses.replace(milp, col_lo=lo, col_hi=hi), time_limit_s=20.0))
    assert sol.status == "optimal"
    # ... and as a MIP start HiGHS takes it.
    h = highs.load(milp, time_limit_s=20.0)
    assert highs.set_start(h, idx, val)


def test_node_limit_is_accepted_and_reproducible():
    """A node limit stops every run at the same point: the same plan twice."""
    from dataclasses import replace as _replace

    from cosim.planners import make_plan
    from cosim.scenario import load_scenario
    from cosim.scenario.aircraft_path import REPO_ROOT

    sc = load_scenario(REPO_ROOT / "scenarios" / "s4.yaml")
    sc = _replace(sc, planner=_replace(sc.planner, combined=_replace(
        sc.planner.combined, formulation="improved", time_steps=8, dt_s=0.5, max_nodes=1)))
    a, b = make_plan(sc, "combined"), make_plan(sc, "combined")
    assert a.status in ("optimal", "feasible")
    assert [u.waypoints_m.tolist() for u in a.uavs.values()] == [u.waypoints_m.tolist() for u in b.uavs.values()]
