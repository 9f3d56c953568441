"""The dynamic mission, flown in JSBSim: each event type forced, and what follows it."""

from __future__ import annotations

import pytest
import yaml

from cosim.record.null import NullRecorder
from cosim.scenario import load_scenario, parse_scenario
from cosim.sim.loop import CoSimulation
from cosim.sim.options import FlyOptions

pytestmark = pytest.mark.slow


def scenario(*, targets, uavs=None, threats=(), nfz=(), mission=None, planner=None, field=(0, 0, 80, 60)):
    doc = {
        "name": "mission-test",
        "battlefield": list(field),
        "altitude_m": 50,
        "aircraft": "mav85",
        "base": [8, 8],
        "uavs": uavs or [{"id": "uav1", "position": [5, 30], "velocity": [13.41, 0]}],
        "targets": list(targets),
        "nfz": list(nfz),
        "threats": list(threats),
        "mission": {"dynamic": True, "time_limit_s": 60, **(mission or {})},
        "planner": planner or {"decoupled": {"turn_in": True}},
    }
    return parse_scenario(yaml.safe_dump(doc), source="mission-test.yaml")


def fly(sc, planner="decoupled", seed=0):
    sim = CoSimulation(sc, planner, options=FlyOptions(seed=seed), recorder=NullRecorder())
    return sim.run()


def kinds(result, subject=None):
    return [e.kind for e in result.events if subject is None or e.subject == subject]


SURE = {"p_misidentify": 0.0, "p_survive_attack": 0.0}


def test_three_visits_destroy_a_target_then_home():
    r = fly(scenario(targets=[{"id": "t1", "position": [40, 30]}], mission=SURE))
    seq = [k for k in kinds(r, "t1") if k in ("classified", "attacked", "destroyed")]
    assert seq == ["classified", "attacked", "destroyed"]
    assert r.mission["targets"] == {"t1": "destroyed"}
    assert r.mission["end"].startswith("every target destroyed")
    # Every state change replanned, and the UAV went home.
    triggers = [p.trigger for p in r.replans]
    assert any("t1 classified" in t for t in triggers) and any("t1 attacked" in t for t in triggers)
    assert "home" in kinds(r, "uav1")
    assert r.uavs["uav1"].status == "done"
    times = [e.time_s for e in r.events if e.subject == "t1"]
    assert times == sorted(times) and times[0] > 0


def test_misidentified_target_is_dismissed():
    r = fly(scenario(targets=[{"id": "t1", "position": [40, 30]}],
                     mission={"p_misidentify": 1.0, "p_survive_attack": 0.0}))
    assert kinds(r, "t1") == ["misidentified"]
    assert r.mission["targets_dismissed"] == ["t1"]
    assert r.replans and "t1 misidentified" in r.replans[0].trigger
    assert r.mission["end"].startswith("every target destroyed or dismissed")


def test_failed_kill_is_attacked_again():
    r = fly(scenario(targets=[{"id": "t1", "position": [40, 30]}],
                     mission={"p_misidentify": 0.0, "p_survive_attack": 1.0, "time_limit_s": 30}))
    ks = kinds(r, "t1")
    assert ks[:4] == ["classified", "attacked", "assessed", "attacked"]
    assert r.mission["targets"]["t1"] in ("classified", "attacked")
    assert r.mission["end"].startswith("mission time limit")
    assert all(u.status == "timeout" for u in r.uavs.values())


def test_pok_one_shoots_down_and_the_other_uav_takes_over():
    uavs = [{"id": "uav1", "position": [5, 30], "velocity": [13.41, 0]},
            {"id": "uav2", "position": [5, 10], "velocity": [13.41, 0]}]
    # The threat guards t1: no path reaches t1 without entering its range.
    threats = [{"id": "sam", "position": [47, 31], "range_m": 4, "pok": 1.0}]
    sc = scenario(uavs=uavs, threats=threats, mission=SURE,
                  targets=[{"id": "t1", "position": [45, 30]}, {"id": "t2", "position": [45, 12]}],
                  planner={"decoupled": {"turn_in": True, "threat_penalty": 0.001}})
    r = fly(sc)
    assert r.uavs["uav1"].status == "lost" and "shot down by sam" in r.uavs["uav1"].reason
    assert "shot-down" in kinds(r, "uav1")
    assert any("uav1 shot down" in p.trigger for p in r.replans)
    assert r.mission["threats"]["sam"] == "inactive"
    assert r.mission["targets"] == {"t1": "destroyed", "t2": "destroyed"}
    assert r.uavs["uav2"].status == "done"


def test_threat_that_fires_always_engages_every_entry():
    uavs = [{"id": "uav1", "position": [5, 30], "velocity": [13.41, 0]},
            {"id": "uav2", "position": [5, 26], "velocity": [13.41, 0]}]
    # One target guarded by the threat: both UAVs are sent (a duplicate of the target).
    threats = [{"id": "aaa", "position": [46, 30], "range_m": 4, "pok": 0.0}]
    sc = scenario(uavs=uavs, threats=threats, targets=[{"id": "t1", "position": [45, 30]}],
                  mission={**SURE, "threats_fire": "always", "time_limit_s": 8},
                  planner={"decoupled": {"turn_in": True, "threat_penalty": 0.001}})
    r = fly(sc)
    fired = [e for e in r.events if e.kind == "threat-fired"]
    assert {e.outcome.split()[2] for e in fired} == {"uav1", "uav2"}
    assert r.mission["threats"]["aaa"] == "active"


def test_popup_target_replans_and_is_visited():
    sc = scenario(targets=[{"id": "t1", "position": [40, 30]}, {"id": "late", "position": [60, 45], "appears_s": 2}],
                  mission={**SURE, "time_limit_s": 90})
    r = fly(sc)
    pop = [e for e in r.events if e.kind == "popup-target"]
    assert [e.subject for e in pop] == ["late"] and pop[0].time_s == pytest.approx(2.0, abs=0.05)
    assert any(p.trigger.startswith("pop-up target late") and p.time_s == pytest.approx(2.0, abs=0.05)
               for p in r.replans)
    assert "classified" in kinds(r, "late")
    assert r.mission["targets"]["late"] == "destroyed"


def test_popup_zone_in_the_way_crashes_the_uav():
    # A zone that appears right ahead of the aircraft: it cannot turn away in time.
    sc = scenario(targets=[{"id": "t1", "position": [60, 30]}],
                  nfz=[{"id": "wall", "center": [24, 30], "radius_m": 3, "appears_s": 1.0}],
                  mission={**SURE, "time_limit_s": 20})
    r = fly(sc)
    assert r.uavs["uav1"].status == "lost" and "no-fly zone wall" in r.uavs["uav1"].reason
    assert kinds(r, "wall") == ["popup-zone"]
    assert r.mission["end"] == "no UAV left"
    # The release check, run from the aircraft's state when the zone appears, says so at once.
    esc = [e for e in r.events if e.kind == "escape"]
    assert [e.subject for e in esc] == ["uav1"] and esc[0].time_s == pytest.approx(1.0, abs=0.05)
    assert esc[0].outcome.startswith("when wall appeared, no turn keeps it out of wall: even the hardest")


def test_popup_zone_with_room_to_turn_gives_no_escape_warning():
    # The same zone appearing 20 m further ahead leaves room: no warning, and the replan avoids it.
    sc = scenario(targets=[{"id": "t1", "position": [60, 30]}],
                  nfz=[{"id": "wall", "center": [44, 30], "radius_m": 3, "appears_s": 1.0}],
                  mission={**SURE, "time_limit_s": 20})
    r = fly(sc)
    assert not [e for e in r.events if e.kind == "escape"]
    assert r.uavs["uav1"].metrics.nfz_incursions == 0
    # On the way home (t1 destroyed at 10.35 s, heading 279 deg, banked right, the wall 14.5 m
    # ahead) the path home goes on with the right turn under way, round the loop and past the
    # wall; reversing the bank at once would carry the UAV into the wall.
    assert r.mission["end"] == "every target destroyed or dismissed; every UAV home"
    assert "home" in kinds(r, "uav1") and r.uavs["uav1"].status == "done"


def test_same_seed_same_mission_other_seed_differs():
    sc = scenario(targets=[{"id": "t1", "position": [40, 30]}, {"id": "t2", "position": [60, 15]}],
                  uavs=[{"id": "uav1", "position": [5, 30], "velocity": [13.41, 0]},
                        {"id": "uav2", "position": [5, 12], "velocity": [13.41, 0]}],
                  mission={"p_misidentify": 0.5, "p_survive_attack": 0.5, "time_limit_s": 25})
    a, b = fly(sc, seed=3), fly(sc, seed=3)
    assert [e.to_json() for e in a.events] == [e.to_json() for e in b.events]
    for uid in a.uavs:
        assert (a.uavs[uid].track.data == b.uavs[uid].track.data).all()
    others = [fly(sc, seed=s) for s in (4, 5, 6)]
    assert any([e.to_json() for e in o.events] != [e.to_json() for e in a.events] for o in others)


def test_combined_planner_replans_from_current_states():
    uavs = [{"id": "uav1", "position": [5, 30], "velocity": [13.41, 0]},
            {"id": "uav2", "position": [5, 12], "velocity": [13.41, 0]}]
    sc = scenario(uavs=uavs, targets=[{"id": "t1", "position": [40, 30]}, {"id": "t2", "position": [45, 12]}],
                  mission={**SURE, "time_limit_s": 40},
                  planner={"combined": {"formulation": "improved", "time_steps": 8, "dt_s": 0.5,
                                        "time_limit_s": 5, "one_target_per_uav": True}})
    r = fly(sc, planner="combined")
    assert r.plan.planner == "combined"
    assert r.replans and all(p.planner in ("combined", "home") for p in r.replans)
    assert any("classified" in p.trigger for p in r.replans)
    states = r.mission["targets"]
    assert set(states) == {"t1", "t2"}
    assert any(s != "unclassified" for s in states.values())


@pytest.mark.parametrize("turn_in", [True, False])
def test_replans_start_from_the_aircraft_course(turn_in):
    """A UAV that must revisit the target it has just classified. Replans that ignore its
    heading give it a path of a metre or less, whose end it passes at once, again and again;
    replans that start with a turn from its course loop it back in one go."""
    sc = scenario(targets=[{"id": "t1", "position": [60, 30]}],
                  nfz=[{"id": "wall", "center": [38, 30], "radius_m": 3, "appears_s": 1.0}],
                  mission={**SURE, "time_limit_s": 20, "replan_turn_in": turn_in},
                  planner={"decoupled": {"turn_in": False}})
    sim = CoSimulation(sc, "decoupled", options=FlyOptions(seed=0), recorder=NullRecorder())
    r = sim.run()
    completes = kinds(r, "uav1").count("path-complete")
    if turn_in:
        assert r.mission["end"] == "every target destroyed or dismissed; every UAV home"
        assert completes <= 2 and len(r.replans) <= 6
        # Every replan's path for uav1 starts from its course: a roll-in and a turn, or (the
        # zone popping up 15 m ahead, too close for the roll-in and the turn) along the first
        # leg, said so; the first plan has none.
        replans = [" ".join(p.uavs["uav1"].notes) for t, p in sim.plans if t > 0]
        assert replans and all("path starts with a" in n or "no turn from the initial course fits" in n
                               for n in replans)
        assert sum("path starts with a" in n for n in replans) >= 2
        assert "path starts with a" not in " ".join(sim.plans[0][1].uavs["uav1"].notes)
    else:
        assert r.mission["end"] == "mission time limit 20 s"
        assert completes >= 10


def test_circling_the_base_after_a_replan_sent_a_uav_home_is_no_path_following(repo_root):
    """m1: replans send the UAVs home mid-mission; once home they circle the base. That orbit
    follows no planned path, so the whole-flight cross-track stops at the base (it measured
    the orbit against the ended path home: uav2 56 m against the 5.2 m its guidance saw)."""
    sim = CoSimulation(load_scenario(repo_root / "scenarios" / "m1.yaml"), "decoupled",
                       options=FlyOptions(), recorder=NullRecorder())
    result = sim.run()
    homes = {e.subject: e.time_s for e in sim.events if e.kind == "home"}
    assert homes, "m1 should bring UAVs home"
    for uid, a in sim.agents.items():
        if uid not in homes:
            continue
        assert a.mission_done_s is not None and a.mission_done_s <= homes[uid] + 1e-9
        track = result.uavs[uid].track
        seen = abs(track.column("xtrack_m")[track.t_s <= a.mission_done_s]).max()
        # The metric's distance to the planned path and the guidance's to the path it flies
        # (the same filleted path) agree to centimetres while a path is followed.
        assert result.uavs[uid].metrics.xtrack_max_m <= seen + 0.05, uid
