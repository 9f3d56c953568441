"""The Map panel's context: ``/map`` GeoJSON of the world, and LocationFix with heading."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from cosim.geo import LocalFrame
from cosim.record import Recorder, iter_messages, read_log, topics
from cosim.record.geojson import map_features

from .conftest import SCENARIO_YAML, record_run, sample


def _frame(sc) -> LocalFrame:
    return LocalFrame(sc.origin.lat_deg, sc.origin.lon_deg, sc.origin.ground_m)


def _local(frame: LocalFrame, lonlat: list[float]) -> tuple[float, float]:
    x, y, _ = frame.to_local(math.radians(lonlat[1]), math.radians(lonlat[0]), frame_ground(frame))
    return x, y


def frame_ground(frame: LocalFrame) -> float:
    return frame.to_geodetic(0.0, 0.0, 0.0)[2]


def test_features_are_the_world_in_lon_lat(scenario) -> None:
    frame = _frame(scenario)
    fc = map_features(scenario, frame, 0.0, target_states={}, threat_states={})
    by = {(f["properties"]["kind"], f["properties"]["name"]): f for f in fc["features"]}
    assert set(by) == {("battlefield", "rec"), ("nfz", "nfz1"), ("nfz", "ridge"), ("threat", "thr1"),
                       ("threat", "thr2"), ("target", "targ1"), ("target", "targ2"), ("target", "targ3")}
    x, y = _local(frame, by[("target", "targ1")]["geometry"]["coordinates"])
    assert (x, y) == pytest.approx((30.0, 27.0), abs=1e-4)  # [lon, lat], back to the local frame
    ring = by[("nfz", "ridge")]["geometry"]["coordinates"][0]
    assert [_local(frame, p) for p in ring[:3]] == [pytest.approx(v, abs=1e-4) for v in [(40, 5), (45, 5), (45, 20)]]
    circle = [_local(frame, p) for p in by[("threat", "thr1")]["geometry"]["coordinates"][0]]
    assert all(math.hypot(px - 40.0, py - 35.0) == pytest.approx(4.0, abs=1e-3) for px, py in circle)
    assert by[("threat", "thr1")]["properties"]["state"] == "active"
    assert all(f["properties"]["style"]["color"].startswith("#") for f in fc["features"])


def test_base_is_on_the_map_when_the_scenario_has_one(scenario) -> None:
    from dataclasses import replace

    fc = map_features(replace(scenario, base_m=(2.0, 3.0)), _frame(scenario), 0.0, target_states={}, threat_states={})
    (base,) = [f for f in fc["features"] if f["properties"]["kind"] == "base"]
    assert _local(_frame(scenario), base["geometry"]["coordinates"]) == pytest.approx((2.0, 3.0), abs=1e-4)


def test_map_is_resent_whole_with_each_scene_and_the_fix_has_heading(tmp_path: Path, scenario) -> None:
    path = tmp_path / "map.mcap"
    with Recorder(path, scenario=scenario, scenario_text=SCENARIO_YAML) as rec:
        record_run(rec, scenario)
    log = read_log(path)
    assert log.topics[topics.MAP].schema == "foxglove.GeoJSON"
    maps = list(iter_messages(path, (topics.MAP,)))
    scenes = list(iter_messages(path, (topics.SCENE,)))
    assert [m.log_time_ns for m in maps] == [m.log_time_ns for m in scenes] and len(maps) == 2
    first, last = (json.loads(m.message.geojson) for m in maps)
    assert len(first["features"]) == len(last["features"])  # whole, not a change
    states = {f["properties"]["name"]: f["properties"].get("state") for f in last["features"]}
    assert states["targ1"] == "classified" and states["thr1"] == "fired"
    fixes = list(iter_messages(path, (topics.fix_topic("uav2"),)))
    for m in fixes[:50]:
        t = topics.sim_seconds(m.log_time_ns)
        assert m.message.heading == pytest.approx(sample(t, 1).heading_rad % math.tau, abs=1e-9)
        assert 0.0 <= m.message.heading < math.tau


def test_a_km_scale_field_lands_where_its_local_frame_says(tmp_path: Path) -> None:
    from cosim.scenario import load_scenario
    from cosim.scenario.aircraft_path import examples_dir

    m1 = load_scenario(examples_dir() / "m1.yaml")
    frame = _frame(m1)
    fc = map_features(m1, frame, 0.0, target_states={}, threat_states={})
    for f in fc["features"]:
        if f["properties"]["kind"] == "target":
            tg = next(t for t in m1.targets if t.id == f["properties"]["name"])
            assert _local(frame, f["geometry"]["coordinates"]) == pytest.approx(tg.position_m, abs=1e-3)
    pending = [f for f in fc["features"] if f["properties"].get("state") == "popup-pending"]
    assert pending, "m1 has a pop-up target, drawn faint before it appears"


def test_outlines_are_converted_once_and_never_shared_mutably(scenario, monkeypatch) -> None:
    """A mission re-sends /map at every state change: the zones' and threats' outlines are
    converted to lon/lat once per origin (the same floats), and every call gets lists of its
    own, so a caller editing one map cannot change the next."""
    import cosim.record.geojson as geojson

    frame = _frame(scenario)
    first = map_features(scenario, frame, 0.0, target_states={}, threat_states={})
    calls = []
    real = LocalFrame.to_geodetic
    monkeypatch.setattr(LocalFrame, "to_geodetic", lambda self, *a: calls.append(a) or real(self, *a))
    again = map_features(scenario, LocalFrame(scenario.origin.lat_deg, scenario.origin.lon_deg,
                                              scenario.origin.ground_m), 0.0, target_states={}, threat_states={})
    assert again == first
    # Only the battlefield's corners and the points (targets, base) are converted again.
    points = len(scenario.targets) + (scenario.base_m is not None)
    assert len(calls) == 5 + points
    ring = next(f for f in again["features"] if f["properties"]["kind"] == "nfz")["geometry"]["coordinates"][0]
    ring[0][0] = 999.0
    third = map_features(scenario, frame, 0.0, target_states={}, threat_states={})
    assert third == first
    assert geojson._outline.cache_info().hits >= len(scenario.nfz) + len(scenario.threats)
