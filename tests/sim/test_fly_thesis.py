"""The thesis scenarios' decoupled plans flown in JSBSim (GitHub issue 6's done-criterion).

Each of s1-s5 is planned with the thesis's decoupled options (no turn-in, zones inflated by
1.15) and flown by the mav85 through the project's guidance and autopilot, flying on
through any zone (``nfz_policy="fly-through"``) so that an incursion is measured, not fatal.

s1's uav2 cannot stay out of the true zone with the autopilot's limits, whatever the plan
or guidance: it is released 4.3 m from the zone's edge with its centre 15 deg right of its
course, and rolling into a hard left turn at the 200 deg/s bank-rate limit to the 74 deg
bank limit takes 0.37 s, while the edge is reached in 0.32 s. The release check
(:mod:`cosim.sim.release`) finds that even the ideal hardest left turn ends 0.15 m inside,
and says so before the flight. (The mav85 flown in JSBSim at its hardest left ends 0.6 m
inside at 200 deg/s, 0.1 m at 400 deg/s, and clears by 7 cm only at 560 deg/s, about what its
assumed ailerons give at full deflection: no plan could keep it out robustly.) That incursion
is the physical finding (issue 15, decided): the test asserts that every incursion on s1-s5
is one the release check flagged, and that no other UAV enters a true zone.
"""

from __future__ import annotations

import functools
from pathlib import Path

import pytest

from cosim.scenario import load_scenario
from cosim.sim.options import FlyOptions
from cosim.sim.result import FlightResult
from cosim.sim.run import fly

pytestmark = pytest.mark.slow

SCENARIOS = ("s1", "s2", "s3", "s4", "s5")
#: Issue 6: every target passed within this, metres.
MISS_TOL_M = 3.0


@functools.lru_cache(maxsize=None)
def _flight(scenarios_dir: Path, name: str) -> FlightResult:
    """The decoupled plan of ``name`` flown once per test session (both tests use it)."""
    scenario = load_scenario(scenarios_dir / f"{name}.yaml")
    return fly(scenario, "decoupled", options=FlyOptions(nfz_policy="fly-through"),
               mcap_path=None)


@pytest.mark.parametrize("name", SCENARIOS)
def test_thesis_plan_is_flown_to_the_end_past_every_target(scenarios_dir, name):
    r = _flight(scenarios_dir, name)
    assert r.status == "complete"
    for uid, u in r.uavs.items():
        assert u.status == "done", f"{uid}: {u.status} {u.reason}"
        assert u.metrics.targets, f"{uid} had no target"
        for tid, passed in u.metrics.targets.items():
            assert passed.miss_m <= MISS_TOL_M, f"{uid} passed {tid} {passed.miss_m:.2f} m off"


#: UAVs the release check must flag (released where no turn at the autopilot's limits keeps
#: them out of a zone).
UNAVOIDABLE = {"s1": {"uav2"}}


@pytest.mark.parametrize("name", SCENARIOS)
def test_every_incursion_is_one_the_release_check_called_unavoidable(scenarios_dir, name):
    r = _flight(scenarios_dir, name)
    flagged = {uid for uid, u in r.uavs.items() if u.release is not None and u.release.unavoidable}
    assert flagged == UNAVOIDABLE.get(name, set())
    for uid, u in r.uavs.items():
        m = u.metrics
        if uid in flagged:
            # The check's ideal turn is a lower bound of what the aircraft flies.
            assert m.nfz_incursions >= 1 and m.nfz_depth_max_m >= u.release.depth_m > 0
        else:
            assert m.nfz_incursions == 0, f"{uid} entered {m.nfz_zones} {m.nfz_depth_max_m:.2f} m deep"
