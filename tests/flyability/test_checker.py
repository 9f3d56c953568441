"""Tests of the flyability checker itself: a broken autopilot and a zone-cutting plan fail it.

Both fly thesis scenario 4 with the decoupled planner against the repository's golden file,
so they also show what a user sees when the suite fails.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from cosim.flight.autopilot import load_gains
from cosim.planners import make_plan
from cosim.planners.path import Path as PlanPath
from cosim.testing.flyability import SUITE_OPTIONS, Case, golden_failures, hard_failures, run_case

pytestmark = pytest.mark.flyability

GOLDEN_DIR = Path(__file__).parent / "golden"


@pytest.fixture
def s4_case(scenarios_dir: Path) -> Case:
    return Case(scenarios_dir / "s4.yaml", "decoupled", GOLDEN_DIR)


def test_design_gains_match_the_golden_file(s4_case: Case, request: pytest.FixtureRequest) -> None:
    # The control for the two tests below: the unmodified plan and autopilot pass.
    if request.config.getoption("--update-golden"):
        pytest.skip("the golden files are being rewritten in this run")
    r = run_case(s4_case)
    assert hard_failures(r) == []
    assert golden_failures(r) == []


def test_broken_course_gain_fails_with_a_table_of_what_moved(s4_case: Case) -> None:
    gains = load_gains(s4_case.scenario().aircraft_dir)
    # A course gain at 0.3 times its design: the aircraft turns late and wide.
    broken = dataclasses.replace(gains, course_kp=0.3 * gains.course_kp)
    r = run_case(s4_case, options=dataclasses.replace(SUITE_OPTIONS, gains=broken))
    assert hard_failures(r) == []  # the plan is unchanged and the aircraft stays in its envelope
    text = "\n".join(golden_failures(r))
    assert "s4-decoupled against" in text and "moved beyond tolerance" in text
    header = next(line for line in text.splitlines() if "quantity" in line)
    for column in ("golden", "now", "diff", "tolerance", "result"):
        assert column in header
    failed = {line.split()[0] for line in text.splitlines() if line.rstrip().endswith("FAIL")}
    for quantity in ("uav1.xtrack_max_m", "uav1.xtrack_mean_m", "uav2.xtrack_max_m"):
        assert quantity in failed, text
    # Each UAV's miss at its target (which target is the plan's to choose).
    for uav in ("uav1", "uav2"):
        assert any(q.startswith(f"{uav}.targets.") and q.endswith(".miss_m") for q in failed), text
    # The planned quantities did not move, so they are not in the table.
    assert "cost_m" not in failed and "uav1.planned_m" not in failed
    row = next(line for line in text.splitlines() if line.split()[:1] == ["uav1.xtrack_max_m"])
    golden, now = float(row.split()[1]), float(row.split()[2])
    assert now > golden + 2.0  # the table shows the real values: the error grew by metres
    assert "--update-golden" in text


def _through_the_zone(plan, scenario):  # noqa: ANN001, ANN202
    """The plan with uav1 routed straight across nfz1 (a planner change that cuts a zone).

    The path drops below the zone, then flies north across its centre to the target: a
    straight leg long enough (two radii) that the aircraft is on it when it enters the zone.
    """
    up = plan.uavs["uav1"]
    zone = scenario.nfz[0]
    cx, cy = zone.center_m
    target = scenario.target(up.targets[-1]).position_m
    pts = [scenario.uav("uav1").position_m, (cx, cy - 2.0 * zone.radius_m), (cx, cy), target]
    path = PlanPath.polyline(pts)
    cut = dataclasses.replace(up, path=path, waypoints_m=np.asarray(pts, dtype=float), target_s_m=(path.length_m,))
    return dataclasses.replace(plan, uavs={**plan.uavs, "uav1": cut})


def test_plan_through_a_zone_fails_before_and_after_flight(s4_case: Case) -> None:
    scenario = s4_case.scenario()
    plan = _through_the_zone(make_plan(scenario, "decoupled"), scenario)
    r = run_case(s4_case, plan=plan)
    # Before flight: the decoupled invariant names the UAV, the check, where and how deep.
    hard = "\n".join(hard_failures(r))
    zone_rows = [line for line in hard.splitlines() if "no-fly zone" in line and "uav1" in line]
    assert zone_rows, hard
    assert "inside nfz1" in zone_rows[0] and "m deep" in zone_rows[0]
    depth = float(zone_rows[0].split("up to ")[1].split(" m deep")[0])
    assert depth == pytest.approx(scenario.nfz[0].radius_m, abs=0.05)  # through the centre
    assert not any("uav2" in line for line in hard.splitlines()[2:])  # uav2's plan is untouched
    # After flight: the golden comparison fails on the incursion and on the new pre-flight issue.
    text = "\n".join(golden_failures(r))
    failed = {line.split()[0] for line in text.splitlines() if line.rstrip().endswith("FAIL")}
    assert {"uav1.nfz_incursions", "preflight.uav1.no_fly_zone"} <= failed, text
    row = next(line for line in text.splitlines() if line.split()[:1] == ["uav1.nfz_incursions"])
    assert row.split()[1:3] == ["0", "1"]
    depth_row = next(line for line in text.splitlines() if line.split()[:1] == ["uav1.nfz_depth_max_m"])
    assert float(depth_row.split()[2]) > 1.0  # flown deep into the zone, not grazed
    assert "pre-flight issues of the checks whose count grew" in text and "inside nfz1" in text
