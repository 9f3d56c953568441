"""The state-aware start flown (issues 15 and 16): s2-s5 planned from the release state with
the default options and flown in JSBSim with the default guidance.

Every UAV is released at the mav85's cruise (13.41 m/s) on its given course, and the path
begins with a roll-in of the roll time at that speed, then the turn onto the first leg.
Planned at the scenarios' given speeds (9.06-9.46 m/s on s2 and s3) the turn came early and
the aircraft peaked 0.97-1.20 m off the path; at the speed flown, 0.48-0.77 m.
"""

from __future__ import annotations

import functools
from pathlib import Path

import pytest

from cosim.scenario import load_scenario
from cosim.sim.result import FlightResult
from cosim.sim.run import fly

pytestmark = pytest.mark.slow

#: Issue 16: every UAV's whole-flight cross-track at most this, metres.
WHOLE_FLIGHT_M = 1.0
#: Issue 15: after capture at most this, metres (on s2, s3 and s5).
TRACKING_M = 0.5


@functools.lru_cache(maxsize=None)
def _flight(scenarios_dir: Path, name: str) -> FlightResult:
    return fly(load_scenario(scenarios_dir / f"{name}.yaml"), "decoupled", mcap_path=None)


@pytest.mark.parametrize("name", ["s2", "s3", "s4", "s5"])
def test_every_uav_stays_within_a_metre_of_its_path_start_included(scenarios_dir, name):
    for uid, u in _flight(scenarios_dir, name).uavs.items():
        assert u.status == "done", f"{uid}: {u.status} {u.reason}"
        assert u.metrics.xtrack_max_m <= WHOLE_FLIGHT_M, f"{uid}: {u.metrics.xtrack_max_m:.3f} m"


@pytest.mark.parametrize("name", ["s2", "s3", "s5"])
def test_every_uav_captures_and_tracks_within_half_a_metre(scenarios_dir, name):
    for uid, u in _flight(scenarios_dir, name).uavs.items():
        m = u.metrics
        assert m.capture_s is not None, f"{uid} never captured"
        assert m.xtrack_track_max_m <= TRACKING_M, f"{uid}: {m.xtrack_track_max_m:.3f} m"
