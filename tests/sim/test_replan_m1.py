"""m1 flown with its replans (issue #16's state-aware start "for replans alike"): the zagi
mission of about 30 replans, many of them while a UAV is banked in a turn or rolling.

Before the fix its UAVs peaked 6.23 / 5.24 / 4.70 / 5.30 m off their paths with 32 guidance
issues (overshoots of reversals out of a turn, "skipped" arcs a millimetre long); now every
UAV stays within a metre of every path it is given.
"""

from __future__ import annotations

import functools
import math
from pathlib import Path

import numpy as np
import pytest

from cosim.record.null import NullRecorder
from cosim.scenario import load_scenario
from cosim.sim.loop import CoSimulation
from cosim.sim.options import FlyOptions
from cosim.sim.result import FlightResult

pytestmark = pytest.mark.slow

#: Issue #16's bound, metres: every UAV's whole-flight cross-track.
WHOLE_FLIGHT_M = 1.0


@functools.lru_cache(maxsize=None)
def _flown(scenarios_dir: Path) -> tuple[CoSimulation, FlightResult]:
    sim = CoSimulation(load_scenario(scenarios_dir / "m1.yaml"), "decoupled", options=FlyOptions(),
                       recorder=NullRecorder())
    return sim, sim.run()


def test_every_uav_stays_within_a_metre_of_every_path_it_is_given(scenarios_dir):
    sim, result = _flown(scenarios_dir)
    assert len(sim.replans) >= 20
    for uid, u in result.uavs.items():
        assert u.metrics.xtrack_max_m <= WHOLE_FLIGHT_M, f"{uid}: {u.metrics.xtrack_max_m:.2f} m"
        assert not [i for i in u.guidance_issues if i.startswith("overshoot")], (uid, u.guidance_issues)


def test_each_replanned_path_starts_where_and_when_the_aircraft_first_follows_it(scenarios_dir):
    """Planned from the state after the replan's tick (the tick's own state is a step old
    when the new path is first followed): the path starts at the next track sample's time,
    at its position. Every other path (home at a path's end) starts at its tick's sample."""
    sim, result = _flown(scenarios_dir)
    replanned = {id(up.path): t for t, plan in sim.plans[1:] for up in plan.uavs.values()}
    seen = 0
    for uid, a in sim.agents.items():
        track = result.uavs[uid].track
        for t0, path in a.paths[1:]:
            k = int(np.searchsorted(track.t_s, t0))
            assert k < len(track) and track.t_s[k] == t0, (uid, t0)
            assert math.dist(path.start_m, track.xy_m[k]) < 1e-6, (uid, t0)
            if id(path) in replanned:
                assert track.t_s[k - 1] == replanned[id(path)], (uid, t0)
                seen += 1
    assert seen >= 20
