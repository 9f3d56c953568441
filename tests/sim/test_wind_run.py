"""Wind from the scenario or the options, and turbulence that a seed reproduces."""

from __future__ import annotations

from dataclasses import replace

import pytest

from cosim.record.null import NullRecorder
from cosim.scenario import load_scenario
from cosim.scenario.wind import Wind
from cosim.sim.loop import CoSimulation
from cosim.sim.options import FlyOptions

pytestmark = pytest.mark.slow


def flight(sc, **kw):
    return CoSimulation(sc, "decoupled", options=FlyOptions(nfz_policy="fly-through", **kw),
                        recorder=NullRecorder()).run()


@pytest.fixture(scope="module")
def s4(request):
    return load_scenario(request.config.rootpath / "scenarios" / "s4.yaml")


def test_scenario_wind_changes_the_flight_and_options_override_it(s4):
    calm = flight(s4)
    windy_sc = replace(s4, wind=Wind(east_mps=0.0, north_mps=-3.0))
    windy = flight(windy_sc)
    assert windy.uavs["uav1"].track.data.shape != calm.uavs["uav1"].track.data.shape or \
        (windy.uavs["uav1"].track.data != calm.uavs["uav1"].track.data).any()
    # Groundspeed into a 3 m/s headwind component is lower: the flight north takes longer.
    assert windy.uavs["uav2"].metrics.flight_s > calm.uavs["uav2"].metrics.flight_s
    overridden = flight(windy_sc, wind=Wind())
    assert (overridden.uavs["uav1"].track.data == calm.uavs["uav1"].track.data).all()


def test_turbulence_is_reproducible_by_seed(s4):
    sc = replace(s4, wind=Wind(turbulence="light"))
    a, b, c = flight(sc, seed=1), flight(sc, seed=1), flight(sc, seed=2)
    assert (a.uavs["uav1"].track.data == b.uavs["uav1"].track.data).all()
    assert (a.uavs["uav1"].track.data.shape != c.uavs["uav1"].track.data.shape
            or (a.uavs["uav1"].track.data != c.uavs["uav1"].track.data).any())
    calm = flight(s4, seed=1)
    assert (a.uavs["uav1"].track.data.shape != calm.uavs["uav1"].track.data.shape
            or (a.uavs["uav1"].track.data != calm.uavs["uav1"].track.data).any())


def test_each_aircraft_gets_its_own_gusts(s4):
    sim = CoSimulation(replace(s4, wind=Wind(turbulence="moderate")), "decoupled",
                       options=FlyOptions(seed=5), recorder=NullRecorder())
    seeds = {sim._wind(i).seed for i in range(3)}
    assert len(seeds) == 3 and None not in seeds
    assert CoSimulation(s4, "decoupled", options=FlyOptions(seed=5), recorder=NullRecorder())._wind(0) is None


@pytest.mark.parametrize("after", ["loiter", "return"])
def test_scenario_says_what_follows_the_last_target(s4, after):
    from cosim.scenario import MissionOptions

    sc = replace(s4, mission=MissionOptions(after=after))
    r = CoSimulation(sc, "decoupled", options=FlyOptions(nfz_policy="fly-through"), recorder=NullRecorder()).run()
    stop = CoSimulation(s4, "decoupled", options=FlyOptions(nfz_policy="fly-through"), recorder=NullRecorder()).run()
    for uid, u in r.uavs.items():
        assert u.status == "done"
        assert u.metrics.flown_m > stop.uavs[uid].metrics.flown_m + 10.0
    kinds = [e.kind for e in r.events]
    assert ("home" in kinds) == (after == "return")
    # Options override the scenario.
    o = CoSimulation(sc, "decoupled", options=FlyOptions(nfz_policy="fly-through", after="stop"),
                     recorder=NullRecorder()).run()
    assert o.uavs["uav1"].metrics.flown_m == pytest.approx(stop.uavs["uav1"].metrics.flown_m)


def test_the_path_home_starts_where_and_when_it_is_first_flown(s4):
    """At the end of its mission path a UAV's path home is planned from its state after the
    tick's step (as a replan's paths are): the path starts at the next track sample, at its
    position, and at the bank it has there."""
    import math

    import numpy as np

    sim = CoSimulation(s4, "decoupled", options=FlyOptions(nfz_policy="fly-through", after="return"),
                       recorder=NullRecorder())
    result = sim.run()
    for uid, a in sim.agents.items():
        t_home, home = a.paths[1]
        track = result.uavs[uid].track
        k = int(np.searchsorted(track.t_s, t_home))
        assert track.t_s[k] == t_home and k > 0, uid
        done = next(e.time_s for e in result.events if e.kind == "path-complete" and e.subject == uid)
        assert track.t_s[k - 1] == done < t_home, uid  # one tick after the path's end was passed
        assert math.dist(home.start_m, track.xy_m[k]) < 1e-6, uid
