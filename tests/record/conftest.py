"""A small synthetic run for the recorder tests: scenario, plan, samples."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from cosim.planners.path import Arc, Line
from cosim.planners.path import Path as PlanPath
from cosim.planners.plan import Plan, UavPlan
from cosim.record import Recorder, UavSample
from cosim.scenario import Scenario, parse_scenario

SCENARIO_YAML = """\
name: rec
description: recorder test field
battlefield: [0, 0, 50, 50]
origin: {lat_deg: 39.65, lon_deg: -79.95, ground_m: 300}
altitude_m: 50
aircraft: mav85
uavs:
  - {id: uav1, position: [20.5, 15], velocity: [13.41, 0]}
  - {id: uav2, position: [5, 5], velocity: [0, 13.41]}
targets:
  - {id: targ1, position: [30, 27], value: 100}
  - {id: targ2, position: [10, 40]}
  - {id: targ3, position: [45, 45]}
nfz:
  - {id: nfz1, center: [19, 30], radius_m: 3}
  - {id: ridge, polygon: [[40, 5], [45, 5], [45, 20]]}
threats:
  - {id: thr1, position: [40, 35], range_m: 4, pok: 0.3}
  - {id: thr2, position: [5, 25], range_m: 3, pok: 0.1}
"""

#: Simulated seconds and pose rate of the synthetic run.
RUN_S = 12.0
RATE_HZ = 20.0


def make_scenario(folder: Path) -> Scenario:
    """The test scenario, with a placeholder aircraft folder under ``folder``.

    The recorder never opens the aircraft model; the loader only wants the folder to exist,
    so the placeholder lives in the test's temporary folder, never in the repository.
    """
    xml = folder / "aircraft" / "mav85" / "mav85.xml"
    if not xml.exists():
        xml.parent.mkdir(parents=True, exist_ok=True)
        xml.write_text('<?xml version="1.0"?><fdm_config name="mav85"/>\n', encoding="utf-8")
    return parse_scenario(SCENARIO_YAML, source="rec.yaml", base_dir=folder)


def make_plan(details: dict | None = None) -> Plan:
    """A hand-made decoupled-style plan: uav1 line + fillet arc + line, uav2 a polyline."""
    p1 = PlanPath((Line((20.5, 15.0), (25.0, 15.0)),
                   Arc((25.0, 21.5), 6.5, -math.pi / 2, math.pi / 2),
                   Line((31.5, 21.5), (30.0, 27.0))))
    p2 = PlanPath.polyline([(5.0, 5.0), (8.0, 25.0), (10.0, 40.0)])
    uavs = {
        "uav1": UavPlan("uav1", ("targ1",), p1, p1.waypoints(), target_s_m=(p1.length_m,),
                        return_path=PlanPath.polyline([(30.0, 27.0), (0.0, 0.0)])),
        "uav2": UavPlan("uav2", ("targ2",), p2, p2.waypoints()),
    }
    if details is None:  # the shapes the planners write (decoupled and combined keys)
        details = {
            "roadmap": {"vertices": [[0.0, 0.0], [10.0, 10.0], [20.0, 5.0], [30.0, 30.0]],
                        "edges": [[0, 1], [1, 2], [1, 3], [2, -1]],  # -1: an infinite ridge
                        "edge_blocked": [False, False, True, False],
                        "inflated_zones": [[[15.5, 30.0], [19.0, 26.5], [22.5, 30.0], [19.0, 33.5]]]},
            "candidates": [
                {"from": "uav1", "to": "targ1", "raw": [[20.5, 15.0], [26.0, 22.0], [30.0, 27.0]],
                 "shortened": [[20.5, 15.0], [30.0, 27.0]], "filleted": p1.waypoints().tolist(),
                 "cost": 15.3, "notes": []},
                {"from": "uav1", "to": "targ2", "raw": [[20.5, 15.0], [10.0, 40.0]],
                 "shortened": [[20.5, 15.0], [10.0, 40.0]], "filleted": None, "cost": None,
                 "notes": ["no fillet"]},
            ],
            "steps": {"uav1": [[20.5, 15.0], [25.0, 20.0], [30.0, 27.0]]},
            "zones_used": [{"zone": "nfz1", "vertices_m": [[17.0, 28.0], [21.0, 28.0], [21.0, 32.0], [17.0, 32.0]]},
                           {"zone": "ridge", "vertices_m": [[40.0, 5.0], [45.0, 5.0], [45.0, 20.0]]}],
        }
    return Plan("rec", "decoupled", "optimal", 0.0123, uavs, details=details)


def sample(t_s: float, k: int) -> UavSample:
    """A smooth synthetic state of UAV number ``k`` at ``t_s``."""
    heading = (0.3 * t_s + k) % (2 * math.pi)
    return UavSample(x_m=10.0 + k + 2.0 * t_s, y_m=5.0 + 1.5 * t_s, altitude_m=50.0 + 0.1 * t_s,
                     roll_rad=0.2 * math.sin(t_s), pitch_rad=0.05, heading_rad=heading,
                     airspeed_mps=13.4, course_deg=math.degrees(heading), course_cmd_deg=90.0,
                     xtrack_m=0.5 * math.sin(t_s), throttle=0.6, bank_deg=math.degrees(0.2 * math.sin(t_s)))


def summary() -> dict:
    """A summary shaped like the contract's ``cosim fly --json`` object."""
    return {
        "plan": make_plan().to_json(),
        "flight": {"sim_s": RUN_S, "wall_s": 0.2, "rate_hz": 120, "uavs": {
            "uav1": {"status": "done", "flown_m": 18.4, "xtrack_max_m": 1.9, "xtrack_mean_m": 0.6,
                     "nfz_incursions": 0, "nfz_time_s": 0.0, "nfz_depth_max_m": 0.0,
                     "threat_time_s": 0.0, "p_kill": 0.0,
                     "targets": {"targ1": {"miss_m": 0.7, "time_s": 1.9}}},
            "uav2": {"status": "lost", "reason": "shot down by thr2", "flown_m": 9.1,
                     "xtrack_max_m": float("nan"), "xtrack_mean_m": 0.2, "nfz_incursions": 1,
                     "nfz_time_s": 0.3, "nfz_depth_max_m": 0.4, "threat_time_s": 1.2, "p_kill": 0.1,
                     "targets": {}}}},
        "mcap": "logs/rec.mcap",
    }


def record_run(rec: Recorder, scenario: Scenario, *, run_s: float = RUN_S,
               stop_at_s: float | None = None) -> int:
    """Drive ``rec`` like the sim loop: scene, plan, poses, events. Returns the pose steps.

    With ``stop_at_s`` it raises RuntimeError at that time (an exception mid-run).
    """
    rec.scene(0.0, scenario)
    rec.plan(0.0, make_plan())
    rec.event(0.0, "plan: 2 UAVs", kind="plan")
    n = int(run_s * rec.pose_rate_hz)
    for i in range(n):
        t = i / rec.pose_rate_hz
        if stop_at_s is not None and t >= stop_at_s:
            raise RuntimeError(f"boom at {t}")
        for k, u in enumerate(scenario.uavs):
            rec.uav(t, u.id, sample(t, k))
        if i == n // 2:
            rec.scene(t, scenario, target_states={"targ1": "classified", "targ2": "bogus-state"},
                      threat_states={"thr1": "fired"})
            rec.plan(t, make_plan())
            rec.event(t, "target classified", kind="target", subject="targ1", level="warning")
    return n


@pytest.fixture
def scenario(tmp_path: Path) -> Scenario:
    return make_scenario(tmp_path)
