"""Options, initial heading, details, no-plan reasons, the plot and the benchmark."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from cosim.errors import NoPlanError, ScenarioError
from cosim.planners.decoupled import plan_decoupled
from cosim.planners.decoupled.heading import initial_direction
from cosim.planners.plan import Plan

HEAD = """
battlefield: [0, 0, 50, 50]
altitude_m: 50
aircraft: mav85
uavs:
  - {id: uav1, position: [20.5, 15], velocity: [13.41, 0]}
targets:
  - {id: targ1, position: [30, 27]}
"""


def test_unknown_option_is_rejected(parse):
    with pytest.raises(ScenarioError) as err:
        parse(HEAD + "planner: {decoupled: {min_turn_radius: 6.5}}\n")
    assert err.value.field == "planner.decoupled.min_turn_radius"
    assert "did you mean 'min_turn_radius_m'" in str(err.value)


def test_new_options_load(parse):
    sc = parse(HEAD + "planner: {decoupled: {turn_in: true, tighten: false, border_margin_m: 30,"
                      " connect_vertices: 4}}\n")
    o = sc.planner.decoupled
    assert (o.turn_in, o.tighten, o.border_margin_m, o.connect_vertices) == (True, False, 30.0, 4)
    with pytest.raises(ScenarioError, match="planner.decoupled.turn_in"):
        parse(HEAD + "planner: {decoupled: {turn_in: 3}}\n")


def test_initial_course_is_reported(thesis):
    up = plan_decoupled(thesis["s4"]).uavs["uav1"]
    assert any("52 deg turn to the left" in n for n in up.notes)


def test_turn_in_starts_along_the_initial_velocity(thesis):
    sc = thesis["s4"]
    opts = dataclasses.replace(sc.planner.decoupled, turn_in=True)
    sc2 = dataclasses.replace(sc, planner=dataclasses.replace(sc.planner, decoupled=opts))
    plan = plan_decoupled(sc2)
    for u in sc2.uavs:
        up = plan.uavs[u.id]
        roll, turn = up.path.segments[:2]
        assert type(roll).__name__ == "Line" and type(turn).__name__ == "Arc"
        assert turn.radius_m == pytest.approx(6.5)
        d = initial_direction(up.path)
        v = np.asarray(u.velocity_mps) / u.speed_mps
        assert np.allclose(d, v, atol=1e-9)
        assert any("roll-in" in n for n in up.notes)
        pts = up.path.sample(0.05, 0.05)
        assert (np.linalg.norm(pts - [19, 19], axis=1) >= 3 - 1e-6).all()
    # The turn-in is part of the planned length from start to last target.
    assert plan.cost_m > plan_decoupled(sc).cost_m + 1.0
    assert plan.cost_m == pytest.approx(sum(up.path.length_m for up in plan.uavs.values()))


def test_turn_in_before_a_taut_leg_turns_towards_it(parse):
    """The taut first leg grazes the zone ahead, so the leg from the end of a short left turn
    would clip it: the turn goes towards the line-of-sight corner instead of looping round the
    other way (350 deg, as it did before the fallback). (The zone is 24 m ahead: the 5 m
    roll-in leaves room for the turn.)"""
    sc = parse("""
battlefield: [0, 0, 80, 60]
altitude_m: 50
aircraft: mav85
uavs:
  - {id: uav1, position: [13.7, 30], velocity: [13.41, 0]}
targets:
  - {id: t1, position: [60, 30]}
nfz:
  - {id: wall, center: [38, 30], radius_m: 3}
planner: {decoupled: {turn_in: true}}
""")
    up = plan_decoupled(sc).uavs["uav1"]
    lead = up.path.segments[1]
    assert type(lead).__name__ == "Arc" and abs(math.degrees(lead.sweep_rad)) < 30
    pts = up.path.sample(0.05, 0.05)
    assert (np.linalg.norm(pts - [38, 30], axis=1) >= 3 - 1e-6).all()
    # Round the zone, not round a loop: within a few metres of the straight distance.
    assert up.length_m < 46.3 + 5.0


def test_details_are_plain_and_complete(thesis):
    plan = plan_decoupled(thesis["s1"])
    d = plan.details
    json.dumps(d)  # plain data only
    rm = d["roadmap"]
    # The zone, the threat and the border nodes: 16 as in vrn_diag_gen.m, of which the corner
    # at the maximum appears twice.
    assert len(rm["sites"]) == 2 + 15
    assert len(rm["edges"]) == len(rm["edge_cost"]) == len(rm["edge_blocked"])
    assert len(d["candidates"]) == 4
    for c in d["candidates"]:
        assert c["raw"][0] == list(thesis["s1"].uav(c["from"]).position_m)
        assert len(c["shortened"]) <= len(c["raw"]) * 10
        assert c["filleted"] is not None and c["cost"] == pytest.approx(c["length_m"])
    assert d["assignment"] == {u: list(up.targets) for u, up in plan.uavs.items()}


def _ring(center, n=10, dist=6.0, r=2.5):
    return "".join(
        f"  - {{id: ring{k}, center: [{center[0] + dist * math.cos(2 * math.pi * k / n):.3f}, "
        f"{center[1] + dist * math.sin(2 * math.pi * k / n):.3f}], radius_m: {r}}}\n" for k in range(n))


def _ringed(uav2: tuple[int, int], targ2: tuple[int, int]) -> str:
    """Two UAVs, two targets and a ring of zones round (35, 35)."""
    return f"""
battlefield: [0, 0, 60, 60]
altitude_m: 50
aircraft: mav85
uavs:
  - {{id: uav1, position: [5, 5], velocity: [13, 0]}}
  - {{id: uav2, position: [{uav2[0]}, {uav2[1]}], velocity: [13, 0]}}
targets:
  - {{id: targ1, position: [50, 5]}}
  - {{id: targ2, position: [{targ2[0]}, {targ2[1]}]}}
nfz:
""" + _ring((35, 35))


def test_enclosed_target_is_named(parse):
    with pytest.raises(NoPlanError, match="targ2"):
        plan_decoupled(parse(_ringed(uav2=(5, 50), targ2=(35, 35))))


def test_boxed_in_uav_is_named(parse):
    with pytest.raises(NoPlanError, match="uav2 is boxed in"):
        plan_decoupled(parse(_ringed(uav2=(35, 35), targ2=(5, 50))))


def test_start_in_zone_is_no_plan(thesis):
    sc = thesis["s4"]
    moved = dataclasses.replace(sc, uavs=(dataclasses.replace(sc.uavs[0], position_m=(19.5, 19.0)),
                                          sc.uavs[1]))
    with pytest.raises(NoPlanError, match="UAV uav1 .* inside no-fly zone nfz1"):
        plan_decoupled(moved)


def test_plot_written(thesis, tmp_path):
    pytest.importorskip("matplotlib")
    from cosim.viz.plan_plot import plot_plan

    sc = thesis["s1"]
    plan = plan_decoupled(sc)
    out = plot_plan(sc, plan, tmp_path / "s1.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert out.stat().st_size > 20_000
    # A plan with time-step points (as the combined planner gives) is drawn from them.
    steps = {u: np.asarray(up.waypoints_m)[::3].tolist() for u, up in plan.uavs.items()}
    other = Plan(scenario=sc.name, planner="combined", status="optimal", solve_s=0.0,
                 uavs=plan.uavs, details={"steps": steps})
    out2 = plot_plan(sc, other, tmp_path / "steps.png")
    assert out2.stat().st_size > 20_000


def test_benchmark_quick_runs():
    from cosim.bench.decoupled import large_scenario, run

    sc = large_scenario(n_uav=4, n_target=4, n_zone=5, n_threat=2, size_m=600.0)
    plan = plan_decoupled(sc)
    assert sorted(t for up in plan.uavs.values() for t in up.targets) == sorted(t.id for t in sc.targets)
    assert callable(run)


def test_a_fresh_process_reports_its_own_peak_memory_not_its_parents():
    """The swarm rows' child process measures its own peak (ru_maxrss would carry the
    parent's over exec): a child holding 40 MB reports at least that and less than the
    300 MB its parent holds."""
    import subprocess
    import sys

    held = bytearray(300 * 1024 * 1024)
    held[::4096] = b"\x01" * len(held[::4096])  # resident, not just reserved
    code = ("from cosim.bench.decoupled import peak_resident_mb\n"
            "x = bytearray(40 * 1024 * 1024)\n"
            "x[::4096] = b'\\x01' * len(x[::4096])\n"
            "print(peak_resident_mb())\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    child_mb = float(out.stdout.strip())
    assert 40.0 <= child_mb < 300.0
    del held


def test_pop_up_zone_is_unknown_until_it_appears(parse):
    sc = parse(HEAD + "planner: {decoupled: {turn_in: false}}\n"
               "nfz:\n  - {id: pop, center: [25.5, 21.5], radius_m: 2, appears_s: 5}\n")
    straight = np.hypot(9.5, 12.0)
    assert plan_decoupled(sc).cost_m == pytest.approx(straight)
    later = plan_decoupled(sc, known_at_s=10.0)
    assert later.cost_m > straight
    pts = later.uavs["uav1"].path.sample(0.05, 0.05)
    assert (np.linalg.norm(pts - [25.5, 21.5], axis=1) >= 2 - 1e-6).all()


def test_degenerate_snapshots(thesis):
    sc = thesis["s4"]
    assert plan_decoupled(dataclasses.replace(sc, uavs=())).details["hidden_targets"] == ["targ1", "targ2"]
    on_target = dataclasses.replace(sc.uavs[0], position_m=(30.0, 27.0))
    plan = plan_decoupled(dataclasses.replace(sc, uavs=(on_target, sc.uavs[1])))
    assert plan.uavs["uav1"].targets == ("targ1",) and plan.uavs["uav1"].length_m == pytest.approx(0.0)
    open_field = dataclasses.replace(sc, nfz=(), threats=())
    assert plan_decoupled(open_field).cost_m == pytest.approx(2 * np.hypot(9.5, 12.0))


def test_long_plans_report_progress(thesis, monkeypatch, capsys):
    """Past PROGRESS_AFTER_S a plan reports after each chunk of refined paths, whole sources'
    paths (the clock is taken out of the test: the threshold set to zero)."""
    from cosim.planners.decoupled import planner

    monkeypatch.setattr(planner, "PROGRESS_AFTER_S", 0.0)
    monkeypatch.setattr(planner, "REFINE_CHUNK", 3)
    lines: list[str] = []
    plan = plan_decoupled(thesis["s1"], progress=lines.append)
    assert [ln.split(" paths")[0] for ln in lines] == ["decoupled planner: 2 of 4", "decoupled planner: 4 of 4"]
    # Chunks change nothing in the plan; by default the lines go to standard error.
    assert plan.cost_m == pytest.approx(plan_decoupled(thesis["s1"], progress=lambda m: None).cost_m)
    plan_decoupled(thesis["s1"])
    assert "4 of 4 paths refined" in capsys.readouterr().err


@pytest.mark.parametrize("allocation", ["one-per-uav", "multi"])
@pytest.mark.parametrize("refine_chunk", [250, 5])
def test_above_the_record_limit_only_the_chosen_legs_are_kept(monkeypatch, allocation, refine_chunk):
    """Above RECORDED_CANDIDATES pairs only the costs are kept and the chosen legs are refined
    again (with or without chunks before): the same plan, with the chosen legs alone in the
    details."""
    from cosim.bench.decoupled import large_scenario
    from cosim.planners.decoupled import planner

    sc = large_scenario(n_uav=4, n_target=6, n_zone=6, n_threat=3, size_m=600.0)
    opts = dataclasses.replace(sc.planner.decoupled, allocation=allocation, max_tasks_per_uav=2)
    sc = dataclasses.replace(sc, planner=dataclasses.replace(sc.planner, decoupled=opts))
    full = plan_decoupled(sc)
    monkeypatch.setattr(planner, "REFINE_CHUNK", refine_chunk)
    monkeypatch.setattr(planner, "RECORDED_CANDIDATES", 0)
    few = plan_decoupled(sc)
    for uid, up in full.uavs.items():
        assert few.uavs[uid].targets == up.targets
        assert np.array_equal(few.uavs[uid].path.waypoints(), up.path.waypoints())
    assert few.details["cost_matrix"] == full.details["cost_matrix"]
    n_pairs = full.details["candidate_pairs"]
    assert few.details["candidate_pairs"] == n_pairs == len(full.details["candidates"])
    legs = sum(len(up.targets) for up in full.uavs.values())
    assert len(few.details["candidates"]) == legs < n_pairs
    chosen = {(c["from"], c["to"]): c for c in full.details["candidates"]}
    for c in few.details["candidates"]:
        assert c == chosen[(c["from"], c["to"])]
