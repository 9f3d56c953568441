"""The mission as a block: frozen snapshots in, event records out, no flight needed."""

from __future__ import annotations

import math

import pytest
import yaml

from cosim.record.null import NullRecorder
from cosim.scenario import parse_scenario
from cosim.sim.loop import CoSimulation
from cosim.sim.mission import DynamicMission, StaticMission, make_mission
from cosim.sim.options import FlyOptions
from cosim.sim.world import MissionEnd, PopUp, Retask, Shot, ThreatSpent, UavView, Visit, WorldSnapshot

SURE = {"p_misidentify": 0.0, "p_survive_attack": 0.0}


def scenario(*, dynamic=True, targets=({"id": "t1", "position": [40, 30]},), threats=(), nfz=(), uavs=None,
             mission=None):
    doc = {
        "name": "block", "battlefield": [0, 0, 80, 60], "altitude_m": 50, "aircraft": "mav85", "base": [8, 8],
        "uavs": uavs or [{"id": "uav1", "position": [5, 30], "velocity": [13.41, 0]}],
        "targets": list(targets), "threats": list(threats), "nfz": list(nfz),
        "mission": {"dynamic": dynamic, "time_limit_s": 60, **SURE, **(mission or {})},
    }
    return parse_scenario(yaml.safe_dump(doc), source="block.yaml")


def view(x, y, uid="uav1", status="flying", phase="mission", finished=False):
    return UavView(uid, status, phase, x, y, 13.41, 0.0, math.pi / 2, finished_path=finished)


def snap(t, *views):
    return WorldSnapshot(t, tuple(views))


def test_the_static_mission_has_no_events():
    m = make_mission(scenario(dynamic=False, targets=[{"id": "t1", "position": [40, 30]},
                                                      {"id": "late", "position": [60, 40], "appears_s": 1}]))
    assert isinstance(m, StaticMission) and not isinstance(m, DynamicMission)
    for t in (0.0, 1.0, 5.0):
        assert m.observe(snap(t, view(40, 30), view(5, 5, "uav2", status="lost"))) == ()
    assert m.after("loiter") == "loiter" and m.time_limit_s is None
    assert [t.id for t in m.known_world().targets] == ["t1"]
    # So the loop may skip building its snapshot; the dynamic mission reads every one.
    assert not m.watches and make_mission(scenario()).watches
    # It can give the planners a world from a snapshot too: the flying UAVs where they are.
    world = m.planning_world(snap(3.0, view(12, 31), view(5, 5, "uav2", status="lost")))
    assert [(u.id, u.position_m) for u in world.uavs] == [("uav1", (12, 31))]


def test_a_popup_appears_at_its_time_and_asks_for_a_replan():
    m = make_mission(scenario(targets=[{"id": "t1", "position": [40, 30]},
                                       {"id": "late", "position": [60, 40], "appears_s": 2}]))
    assert m.observe(snap(1.975, view(10, 30))) == ()
    (e,) = m.observe(snap(2.0, view(10.3, 30)))
    assert isinstance(e, PopUp) and (e.what, e.object_id, e.kind, e.t_s) == ("target", "late", "popup-target", 2.0)
    assert e.trigger == "pop-up target late"
    assert m.observe(snap(2.025, view(10.6, 30))) == ()
    assert {t.id for t in m.known_world().targets} == {"t1", "late"}


def test_three_passes_classify_attack_and_destroy_then_the_mission_ends_at_home():
    m = make_mission(scenario())
    states = []
    for t, x in ((1.0, 39.5), (1.1, 30.0), (2.0, 40.0), (2.1, 30.0), (3.0, 40.5)):
        for e in m.observe(snap(t, view(x, 30))):
            assert isinstance(e, Visit) and e.uav_id == "uav1" and e.trigger.startswith("t1 ")
            states.append(e.kind)
    assert states == ["classified", "attacked", "destroyed"]
    assert not m.has_work()
    # Not over while the UAV flies home; over once it orbits the base.
    assert m.observe(snap(4.0, view(20, 20, phase="home"))) == ()
    (end,) = m.observe(snap(9.0, view(8, 8, phase="home-loiter")))
    assert isinstance(end, MissionEnd) and end.done == ("uav1",) and end.kind == "mission-end"
    assert m.summary()["end_s"] == 9.0
    assert m.observe(snap(9.025, view(8, 8, phase="home-loiter"))) == ()


def test_a_shot_down_uav_visits_nothing_and_the_mission_ends_without_uavs():
    # The threat's range covers the target: the UAV entering both is shot first.
    m = make_mission(scenario(threats=[{"id": "sam", "position": [40, 30], "range_m": 5, "pok": 1.0}]))
    events = m.observe(snap(1.0, view(39.5, 30)))
    assert [type(e) for e in events] == [Shot, ThreatSpent, MissionEnd]
    shot, spent, end = events
    assert shot.hit and shot.uav_id == "uav1" and shot.kind == "shot-down" and "shot down by sam" in shot.reason
    assert spent.threat_id == "sam" and end.reason == "no UAV left" and end.done == ()
    assert m.summary()["targets"] == {"t1": "unclassified"}


def test_a_loss_the_loop_found_is_retasked_once():
    two = [{"id": "uav1", "position": [5, 30], "velocity": [13.41, 0]},
           {"id": "uav2", "position": [5, 10], "velocity": [13.41, 0]}]
    m = make_mission(scenario(uavs=two))
    crashed = view(20, 30, status="lost")
    (e,) = m.observe(snap(1.0, crashed, view(20, 10, "uav2")))
    assert isinstance(e, Retask) and e.trigger == "uav1 lost" and e.kind == ""
    assert m.observe(snap(1.025, crashed, view(20.3, 10, "uav2"))) == ()


def test_a_finished_path_is_retasked_only_while_work_is_left():
    m = make_mission(scenario())
    (e,) = m.observe(snap(1.0, view(20, 30, phase="home", finished=True)))
    assert isinstance(e, Retask) and e.trigger == "uav1 finished its path"
    # The only target has not appeared yet: nothing to re-task the UAV with.
    idle = make_mission(scenario(targets=[{"id": "late", "position": [40, 30], "appears_s": 5}]))
    assert idle.observe(snap(1.0, view(20, 30, phase="home", finished=True))) == ()


def test_the_planning_world_has_the_snapshot_uavs_and_turns_in():
    m = make_mission(scenario())
    world = m.planning_world(snap(2.0, view(12, 31), view(0, 0, "uav2", status="diverged")))
    (u,) = world.uavs
    assert (u.id, u.position_m, u.velocity_mps) == ("uav1", (12, 31), (13.41, 0.0))
    assert world.planner.decoupled.turn_in
    still = m.planning_world(snap(2.0, UavView("uav1", "flying", "mission", 1, 1, 0.0, 0.0, math.pi / 2)))
    assert still.uavs[0].velocity_mps == pytest.approx((1.0, 0.0))


@pytest.mark.slow
def test_events_of_one_tick_replan_once_from_one_snapshot():
    """A zone pops up over uav1 at t = 1 s: the loop finds the crash while stepping the UAVs
    and the mission the pop-up after them; one replan takes both triggers (a crash used to
    replan at once, mid-tick, then the pop-up again), and the log never goes back in time."""
    two = [{"id": "uav1", "position": [5, 30], "velocity": [13.41, 0]},
           {"id": "uav2", "position": [5, 10], "velocity": [13.41, 0]}]
    sc = scenario(uavs=two, targets=[{"id": "t1", "position": [60, 30]}, {"id": "t2", "position": [60, 10]}],
                  nfz=[{"id": "wall", "center": [18.4, 30], "radius_m": 3, "appears_s": 1}],
                  mission={"time_limit_s": 2})
    r = CoSimulation(sc, "decoupled", options=FlyOptions(), recorder=NullRecorder()).run()
    assert r.uavs["uav1"].status == "lost" and "wall" in r.uavs["uav1"].reason
    at_one = [p for p in r.replans if p.time_s == pytest.approx(1.0, abs=0.03)]
    assert [p.trigger for p in at_one] == ["uav1 lost; pop-up no-fly zone wall"]
    assert len({p.time_s for p in r.replans}) == len(r.replans)
    times = [e.time_s for e in r.events]
    assert times == sorted(times)


class InterruptingRecorder:
    """Keeps every event time; Ctrl-C (as SIGTERM is handled) lands while the first replan
    is being recorded."""

    pose_rate_hz = 20.0

    def __init__(self):
        self.event_times = []

    def scene(self, t_s, scenario, **kw):
        pass

    def plan(self, t_s, plan):
        if t_s > 0:
            raise KeyboardInterrupt

    def pose_due(self, tick, tick_hz):
        return tick % 2 == 0

    def uav(self, t_s, uav_id, s):
        pass

    def poses(self, t_s, samples):
        pass

    def event(self, t_s, text, **kw):
        self.event_times.append(t_s)


@pytest.mark.slow
def test_a_run_cut_short_during_a_replan_has_its_time_at_the_last_event():
    """The run's time (which stamps the log's end event) is the tick's, never before an event
    already logged: the old loop replanned mid-tick while its time was still the last tick's."""
    two = [{"id": "uav1", "position": [5, 30], "velocity": [13.41, 0]},
           {"id": "uav2", "position": [5, 10], "velocity": [13.41, 0]}]
    sc = scenario(uavs=two, targets=[{"id": "t1", "position": [60, 30]}, {"id": "t2", "position": [60, 10]}],
                  nfz=[{"id": "wall", "center": [18.4, 30], "radius_m": 3, "appears_s": 1}],
                  mission={"time_limit_s": 2})
    rec = InterruptingRecorder()
    sim = CoSimulation(sc, "decoupled", options=FlyOptions(), recorder=rec)
    with pytest.raises(KeyboardInterrupt):
        sim.run()
    assert rec.event_times == sorted(rec.event_times) and rec.event_times[-1] > 0.9
    assert sim.t_s >= rec.event_times[-1]


def test_the_planning_world_has_the_uavs_bank():
    m = make_mission(scenario())
    banked = UavView("uav1", "flying", "mission", 12, 31, 13.41, 0.0, math.pi / 2, bank_rad=0.4)
    assert m.planning_world(snap(2.0, banked)).uavs[0].bank_rad == 0.4
    assert m.planning_world(snap(2.0, view(12, 31))).uavs[0].bank_rad == 0.0


def test_the_planning_world_has_the_uavs_roll_rate():
    m = make_mission(scenario())
    rolling = UavView("uav1", "flying", "mission", 12, 31, 13.41, 0.0, math.pi / 2, bank_rad=0.4,
                      roll_rate_rps=-1.5)
    assert m.planning_world(snap(2.0, rolling)).uavs[0].roll_rate_rps == -1.5
    assert m.planning_world(snap(2.0, view(12, 31))).uavs[0].roll_rate_rps == 0.0
