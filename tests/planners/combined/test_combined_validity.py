"""What the combined MILP promises about its plans (issue 18 point 6, issue 16 point 2).

Every planned velocity satisfies every row of the speed polygon and every force every row
of the force polygon (polygons computed here, not taken from the builder); every big-M of
the tightened model is valid for the optimum of the model with one large M; the state-aware
improved model keeps each step's change of velocity within the aircraft's tightest turn and
its speeds above the envelope's floor; separation keeps pairs apart.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from combined_cases import random_scenario

from cosim.flight.envelope import load_envelope
from cosim.planners.combined import plan_combined, prepare
from cosim.planners.combined import solve as solve_mod
from cosim.planners.combined.improved import build_improved
from cosim.planners.combined.thesis import build_thesis
from cosim.scenario.load import load_scenario
from cosim.scenario.model import Uav
from cosim.testing.checks import check_separation

MAV85 = load_envelope(Path(__file__).resolve().parents[3] / "aircraft" / "mav85")


def _options(sc, **kw):
    return dataclasses.replace(sc, planner=dataclasses.replace(
        sc.planner, combined=dataclasses.replace(sc.planner.combined, **kw)))


def _polygon_excess(xy: np.ndarray, sides: int, limit: float) -> float:
    """Largest amount by which any row u_m . xy <= limit is exceeded (u_m = (sin, cos) of 2 pi m / M)."""
    ang = 2.0 * math.pi * np.arange(1, sides + 1) / sides
    u = np.column_stack((np.sin(ang), np.cos(ang)))
    return float(np.max(np.asarray(xy).reshape(-1, 2) @ u.T) - limit)


def _plans(repo_root):
    for name in ("s1", "s2", "s3", "s4", "s5"):
        yield load_scenario(repo_root / "scenarios" / f"{name}.yaml")
    for seed in (1, 5):
        yield random_scenario(seed)
    yield _options(random_scenario(3), turn_radius_m=MAV85.min_turn_radius_m, vmin_mps=MAV85.min_speed_mps)


def test_every_planned_velocity_and_force_is_inside_its_polygon(repo_root):
    for sc in _plans(repo_root):
        o = sc.planner.combined
        plan = plan_combined(sc)
        for up in plan.uavs.values():
            # Step 0 is the release state (data, not planned).
            assert _polygon_excess(up.velocities_mps[1:], o.polygon_sides, o.vmax_mps) <= 1e-6, sc.name
            assert _polygon_excess(up.forces_n, o.polygon_sides, o.fmax_n) <= 1e-6, sc.name


def _untightened_optimum_fits_the_tightened_model(tight, loose) -> None:
    assert (tight.columns, tight.rows) == (loose.columns, loose.rows)
    a = solve_mod.run(solve_mod.load(tight, time_limit_s=60.0))
    b = solve_mod.run(solve_mod.load(loose, time_limit_s=60.0))
    assert a.status == b.status == "optimal"
    assert a.objective == pytest.approx(b.objective, abs=1e-6)
    x = b.x.copy()
    integer = loose.integrality == 1
    x[integer] = np.round(x[integer])
    # Valid big-M values and implied bounds keep every feasible point, so the optimum of the
    # model with one large M satisfies every tightened row and bound.
    act = tight.a @ x
    tol = 1e-3
    assert np.all(act >= tight.row_lo - tol) and np.all(act <= tight.row_hi + tol)
    assert np.all(x >= tight.col_lo - tol) and np.all(x <= tight.col_hi + tol)


@pytest.mark.parametrize("name", ["s3", "s4"])
def test_every_big_m_is_valid_for_the_untightened_thesis_optimum(repo_root, name):
    pb = prepare(load_scenario(repo_root / "scenarios" / f"{name}.yaml"))
    _untightened_optimum_fits_the_tightened_model(build_thesis(pb), build_thesis(pb, tighten=False))


@pytest.mark.parametrize("seed", [1, 5])
def test_every_big_m_is_valid_for_the_untightened_improved_optimum(seed):
    sc = _options(random_scenario(seed), vmin_mps=6.0, separation_m=2.0)
    pb = prepare(sc)
    _untightened_optimum_fits_the_tightened_model(build_improved(pb), build_improved(pb, tighten=False))


def test_state_aware_limits_the_change_of_velocity_to_the_tightest_turn(repo_root):
    # Thesis scale with a force limit loose enough (70 m/s^2) that the turn limit (mav85's
    # envelope: 13.41^2 / its min_turn_radius_m, about 31 m/s^2) is the one that binds.
    sc = _options(load_scenario(repo_root / "scenarios" / "s4.yaml"), formulation="improved",
                  time_steps=8, dt_s=0.5, fmax_n=6.0, warm_start=False)
    aware_sc = _options(sc, turn_radius_m=MAV85.min_turn_radius_m, vmin_mps=MAV85.min_speed_mps)
    pb = prepare(aware_sc)
    a_dt = pb.turn_accel_mps2 * 0.5
    assert pb.turn_accel_mps2 == pytest.approx(13.41 ** 2 / MAV85.min_turn_radius_m, rel=1e-9)
    assert pb.turn_accel_mps2 < 6.0 / 0.085

    def largest_dv(plan):
        return max(float(np.max(np.hypot(*np.diff(up.velocities_mps, axis=0).T))) for up in plan.uavs.values())

    free = plan_combined(sc)
    aware = plan_combined(aware_sc)
    assert largest_dv(free) > a_dt                         # the limit binds ...
    assert largest_dv(aware) <= a_dt + 1e-6                # ... and holds, from the release velocity on
    for up in aware.uavs.values():
        assert np.all(np.hypot(*up.velocities_mps[1:].T) >= MAV85.min_speed_mps - 1e-6)


def test_m1_options_are_the_zagi_envelope(repo_root):
    """m1's speed floor and force limit are the Zagi's measured envelope (the planner takes
    limits from options; the envelope lives in the flight layer above it)."""
    zagi = load_envelope(repo_root / "aircraft" / "zagi")
    o = load_scenario(repo_root / "scenarios" / "m1.yaml").planner.combined
    # 12.5 m/s was the envelope's floor when first measured; the new flight stack measures
    # 13.5 (see m1.yaml): within 1 m/s.
    assert abs(o.vmin_mps - zagi.min_speed_mps) <= 1.0
    assert o.vmax_mps == pytest.approx(zagi.cruise_mps)
    # fmax / mass is the lateral acceleration of a turn of 30 m at cruise, a little wider than
    # the envelope's tightest (about 28 m at the 50 degree bank limit): the MILP turns no tighter.
    assert o.vmax_mps ** 2 / (o.fmax_n / o.mass_kg) >= zagi.min_turn_radius_m


def test_separation_keeps_pairs_apart_and_the_check_names_the_pairs(repo_root):
    sc = load_scenario(repo_root / "scenarios" / "s4.yaml")
    # Two UAVs released side by side 1 m apart, to the same pair of targets.
    uavs = (Uav("uav1", (20.5, 15.0), (13.41, 0.0)), Uav("uav2", (20.5, 16.0), (13.41, 0.0)))
    sc = _options(dataclasses.replace(sc, uavs=uavs), formulation="improved", time_steps=6, dt_s=0.5,
                  warm_start=False)
    free = plan_combined(sc)
    issues = check_separation(free, 3.0, speed_mps=13.41)
    assert [(i.uav_id, i.check) for i in issues] == [("uav1", "separation")]
    assert "uav2 planned" in issues[0].detail
    kept = plan_combined(_options(sc, separation_m=3.0))
    steps = np.array([kept.details["steps"][u] for u in ("uav1", "uav2")])
    assert np.min(np.hypot(*(steps[0, 1:] - steps[1, 1:]).T)) >= 3.0 - 1e-6
    assert check_separation(kept, 3.0, speed_mps=13.41) == []


def _rows_not_relaxable(milp) -> list[tuple[str, int]]:
    """Big-M rows (one binary, the rest continuous) that no value of their binary switches
    off over the whole box of their continuous columns' bounds."""
    a = milp.a.tocsr()
    integer = milp.integrality == 1
    bad = []
    for r in range(a.shape[0]):
        cols, vals = a.indices[a.indptr[r]:a.indptr[r + 1]], a.data[a.indptr[r]:a.indptr[r + 1]]
        is_int = integer[cols]
        if is_int.sum() != 1 or is_int.all():
            continue
        lo, hi = milp.col_lo[cols[~is_int]], milp.col_hi[cols[~is_int]]
        if not (np.isfinite(lo).all() and np.isfinite(hi).all()):
            continue
        c = vals[~is_int]
        act_lo, act_hi = np.minimum(c * lo, c * hi).sum(), np.maximum(c * lo, c * hi).sum()
        m = float(vals[is_int][0])
        j = int(cols[is_int][0])
        tol = 1e-7 * max(1.0, abs(m))
        off = [b for b in (0.0, 1.0) if milp.col_lo[j] - 1e-9 <= b <= milp.col_hi[j] + 1e-9
               and act_lo + m * b >= milp.row_lo[r] - tol and act_hi + m * b <= milp.row_hi[r] + tol]
        if not off:
            bad.append((next(n for n, (s, e) in milp.families.items() if s <= r < e), r))
    return bad


def test_every_big_m_switches_its_row_off_over_the_implied_bounds(repo_root):
    """Each big-M row must hold for every point of its variables' box when its binary says
    "off"; an M that is too small cuts off plans (independent of which optimum is found)."""
    threat = dataclasses.replace(random_scenario(2), threats=())
    for sc in (*(_plans(repo_root)), _options(random_scenario(5), vmin_mps=6.0, separation_m=2.0),
               _options(threat, threat_cost=0.5)):
        pb = prepare(sc)
        milp = build_thesis(pb) if sc.planner.combined.formulation == "thesis" else build_improved(pb)
        # The speed floor's M is valid inside the speed polygon (its own rows), not over the
        # velocity box: checked below against the polygon's vertices instead.
        assert [b for b in _rows_not_relaxable(milp) if b[0] != "min_speed"] == [], sc.name
        if "min_speed" in milp.families:
            o = sc.planner.combined
            ang = 2.0 * math.pi * np.arange(1, o.polygon_sides + 1) / o.polygon_sides
            u = np.column_stack((np.sin(ang), np.cos(ang)))
            r = o.vmax_mps / math.cos(math.pi / o.polygon_sides)
            vertices = r * np.column_stack((np.sin(ang + math.pi / o.polygon_sides),
                                            np.cos(ang + math.pi / o.polygon_sides)))
            start = milp.families["min_speed"][0]
            row = milp.a.getrow(start)
            big_v = -float(row.data[milp.integrality[row.indices] == 1][0])
            # u . v >= vmin - M must hold for every v in the polygon, for every face u.
            assert pb.vmin_mps - big_v <= float(np.min(vertices @ u.T)) + 1e-9, sc.name
