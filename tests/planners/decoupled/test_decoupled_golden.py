"""Golden plans of the decoupled planner, compared within explicit tolerances.

The files were written before the planner's stages were reduced to one implementation each
(issue #18), so a refactor is proven against them rather than against itself. A plan matches
its golden when

- every UAV flies the same targets in the same order (the allocation is discrete: a change
  here is a different plan, not a rounding);
- the mission cost and every UAV's path length agree within 0.5 % (relative) + 1 mm: the
  stages may round differently (a vectorised sum against a sequential one, a tangent found by
  another formula) but a different route around a zone changes a length by far more;
- the waypoint polylines lie within 0.05 m of each other (symmetric Hausdorff distance of the
  polylines, densified to 1/20 of a segment): well below the 0.8-30 m turn radii and the
  metre-scale cross-track the guidance flies, yet a path taking another tangent of a zone or
  another fillet radius is off by decimetres at least.

Regenerate (only with a reason, in its own commit):
``PYTHONPATH=$PWD python -m pytest tests/planners/decoupled/test_decoupled_golden.py --update-golden``.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest
import shapely

from cosim.planners.decoupled import plan_decoupled
from cosim.scenario import load_scenario
from cosim.scenario.model import Scenario

from ._reference import random_scenario
from .conftest import SCENARIOS

GOLDEN = Path(__file__).parent / "golden"
COST_REL = 0.005
COST_ABS_M = 1e-3
HAUSDORFF_M = 0.05


def _with(sc: Scenario, **decoupled: object) -> Scenario:
    opts = dataclasses.replace(sc.planner.decoupled, **decoupled)
    return dataclasses.replace(sc, planner=dataclasses.replace(sc.planner, decoupled=opts))


def _case(name: str) -> Scenario:
    """The thesis scenarios with the thesis's start (``turn_in: false``), as written (the
    state-aware start, ``-turnin``), multi-task variants, and seeded random fields."""
    if name in ("s1", "s2", "s3", "s4", "s5", "m1"):
        return _with(load_scenario(SCENARIOS / f"{name}.yaml"), turn_in=False)
    base, _, variant = name.partition("-")
    if base.startswith("r"):
        seed, n = int(base[1:]), int(variant)
        return random_scenario(seed, n_uav=n, n_zone=min(n // 3, 8))
    sc = load_scenario(SCENARIOS / f"{base}.yaml")
    if variant == "turnin":
        return sc
    if variant == "multi":
        return _with(sc, allocation="multi", objective="min-max", max_tasks_per_uav=2, turn_in=False)
    raise ValueError(name)


CASES = ["s1", "s2", "s3", "s4", "s5", "m1", "s2-turnin", "s4-turnin", "m1-turnin", "s5-multi",
         "m1-multi", "r1-6", "r7-12", "r11-20", "r5-30"]


def _summary(sc: Scenario) -> dict:
    plan = plan_decoupled(sc)
    return {"scenario": sc.name, "cost_m": plan.cost_m,
            "uavs": {uid: {"targets": list(up.targets), "length_m": up.path.length_m,
                           "waypoints": up.waypoints_m.tolist()}
                     for uid, up in plan.uavs.items()}}


def _hausdorff_m(a: list, b: list) -> float:
    if len(a) == 1 or len(b) == 1:
        return float(shapely.hausdorff_distance(shapely.multipoints(a), shapely.multipoints(b)))
    return float(shapely.hausdorff_distance(shapely.linestrings(a), shapely.linestrings(b), densify=0.05))


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= COST_REL * abs(b) + COST_ABS_M


@pytest.mark.parametrize("name", CASES)
def test_plan_matches_golden(name, request):
    got = _summary(_case(name))
    path = GOLDEN / f"{name}.json"
    if request.config.getoption("--update-golden"):
        path.write_text(json.dumps(got, indent=1) + "\n")
    want = json.loads(path.read_text())
    assert sorted(got["uavs"]) == sorted(want["uavs"])
    assert _close(got["cost_m"], want["cost_m"]), (got["cost_m"], want["cost_m"])
    for uid, w in want["uavs"].items():
        g = got["uavs"][uid]
        assert g["targets"] == w["targets"], uid
        assert _close(g["length_m"], w["length_m"]), (uid, g["length_m"], w["length_m"])
        d = _hausdorff_m(g["waypoints"], w["waypoints"])
        assert d <= HAUSDORFF_M, (uid, d)


def test_tolerances_reject_a_different_route():
    """The comparison is not vacuous: the s4 plan with turn-in is outside the s4 golden."""
    want = json.loads((GOLDEN / "s4.json").read_text())
    got = _summary(_case("s4-turnin"))
    worst = max(_hausdorff_m(got["uavs"][u]["waypoints"], w["waypoints"]) for u, w in want["uavs"].items())
    assert worst > HAUSDORFF_M
