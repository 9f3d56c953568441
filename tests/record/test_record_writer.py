"""The recorder writes what the contract's MCAP table says, and the reader reads it back."""

from __future__ import annotations

import inspect
import json
import math
from collections import defaultdict
from pathlib import Path

import pytest
from mcap.reader import make_reader
from mcap.records import Chunk
from mcap.stream_reader import StreamReader

from cosim.errors import RecordError
from cosim.geo import local_to_geodetic
from cosim.record import NullRecorder, Recorder, iter_messages, read_log, topics
from cosim.record import scene as scn
from cosim.record.frames import body_to_enu_quaternion, rotate
from cosim.record.topics import EPOCH_NS

from .conftest import RUN_S, SCENARIO_YAML, make_plan, record_run, sample, summary

EXPECTED_SCHEMAS = {
    "/tf": "foxglove.FrameTransforms",
    "/scene": "foxglove.SceneUpdate",
    "/plan": "foxglove.SceneUpdate",
    "/uavs": "foxglove.SceneUpdate",
    "/events": "foxglove.Log",
    "/map": "foxglove.GeoJSON",
    "/uav/uav1/fix": "foxglove.LocationFix",
    "/uav/uav2/fix": "foxglove.LocationFix",
    "/uav/uav1/state": "cosim.UavState",
    "/uav/uav2/state": "cosim.UavState",
}


def _ns(ts) -> int:  # noqa: ANN001 - a protobuf Timestamp
    return ts.seconds * 1_000_000_000 + ts.nanos


def _strict_json(data: bytes) -> dict:
    def no_constant(name: str) -> None:
        raise AssertionError(f"non-JSON constant {name} in a message")
    return json.loads(data, parse_constant=no_constant)


@pytest.fixture
def log_path(tmp_path: Path, scenario) -> Path:  # noqa: ANN001
    path = tmp_path / "logs" / "run.mcap"
    with Recorder(path, scenario=scenario, scenario_text=SCENARIO_YAML, pose_rate_hz=20.0) as rec:
        record_run(rec, scenario)
        rec.event(RUN_S, "end of run", kind="end")
        rec.close(summary())
    return path


def test_schemas_counts_and_times(log_path: Path) -> None:
    log = read_log(log_path)
    assert log.status == "complete" and log.finished and not log.recovered
    assert {t: i.schema for t, i in log.topics.items()} == EXPECTED_SCHEMAS
    n = int(RUN_S * 20.0)
    assert log.message_counts["/tf"] == n  # one message per step, holding both UAVs
    assert log.message_counts["/uav/uav1/fix"] == n and log.message_counts["/uav/uav2/state"] == n
    assert log.message_counts["/scene"] == 2 and log.message_counts["/plan"] == 2
    assert log.message_counts["/events"] == 3 and log.message_counts["/uavs"] == 1
    assert log.start_ns == EPOCH_NS  # t = 0 is 2026-01-01T00:00:00Z, not wall-clock time
    assert log.end_s == pytest.approx(RUN_S)


def test_every_message_decodes_and_its_timestamp_is_its_log_time(log_path: Path) -> None:
    last: dict[str, int] = {}
    seen = defaultdict(int)
    with open(log_path, "rb") as f:
        raw = [m.data for _, _, m in make_reader(f).iter_messages(log_time_order=False)]
    json_raw = iter(raw)  # the same messages in the same (file) order, undecoded
    for m in iter_messages(log_path):
        data = next(json_raw)
        assert m.schema == EXPECTED_SCHEMAS[m.topic]
        assert m.log_time_ns >= last.get(m.topic, 0), f"{m.topic} goes back in time"
        last[m.topic] = m.log_time_ns
        assert m.publish_time_ns == m.log_time_ns
        seen[m.topic] += 1
        msg = m.message
        if m.encoding == "json":
            strict = _strict_json(data)
            assert strict == msg
            assert strict["timestamp"]["sec"] * 1_000_000_000 + strict["timestamp"]["nsec"] == m.log_time_ns
            assert set(topics.STATE_FIELDS) <= set(strict)
            assert strict["t_s"] == pytest.approx(topics.sim_seconds(m.log_time_ns))
        elif m.schema == "foxglove.FrameTransforms":
            assert [_ns(tf.timestamp) for tf in msg.transforms] == [m.log_time_ns] * 2
            assert [tf.child_frame_id for tf in msg.transforms] == ["uav1", "uav2"]
        elif m.schema == "foxglove.SceneUpdate":
            assert msg.entities, m.topic
            assert all(_ns(e.timestamp) == m.log_time_ns for e in msg.entities)
            assert all(_ns(d.timestamp) == m.log_time_ns for d in msg.deletions)
        elif m.schema == "foxglove.GeoJSON":  # no timestamp field; strict JSON inside
            assert _strict_json(msg.geojson.encode("utf-8"))["type"] == "FeatureCollection"
        else:  # LocationFix, Log
            assert _ns(msg.timestamp) == m.log_time_ns
    assert set(seen) == set(EXPECTED_SCHEMAS)


def test_scenario_summary_and_metadata_are_stored(log_path: Path) -> None:
    log = read_log(log_path)
    assert log.scenario_text == SCENARIO_YAML
    want = summary()
    want["flight"]["uavs"]["uav2"]["xtrack_max_m"] = None  # NaN is not JSON
    assert log.summary == want
    assert log.scenario_name == "rec"
    run = log.metadata[topics.META_RUN]
    assert run["uavs"] == "uav1,uav2" and run["pose_rate_hz"] == "20.0"
    assert run["time_origin"] == "2026-01-01T00:00:00Z"
    assert log.metadata[topics.META_STATUS]["status"] == "complete"
    assert log.attachments == ("scenario.yaml", "layout.json", "plan-000.json", "plan-001.json", "summary.json")
    with open(log_path, "rb") as f:
        plans = [a for a in make_reader(f).iter_attachments() if a.name.startswith("plan-")]
    assert json.loads(plans[0].data) == make_plan().to_json()


def test_chunks_are_zstd(log_path: Path) -> None:
    with open(log_path, "rb") as f:
        chunks = [r for r in StreamReader(f, emit_chunks=True).records if isinstance(r, Chunk)]
    assert chunks and {c.compression for c in chunks} == {"zstd"}


def test_pose_fix_and_state_values(log_path: Path, scenario) -> None:  # noqa: ANN001
    t_check = 3.0
    ns = topics.time_ns(t_check)
    s = sample(t_check, 1)  # uav2 is the second UAV
    got = {m.topic: m.message for m in iter_messages(log_path)
           if m.log_time_ns == ns and m.topic in ("/tf", "/uav/uav2/fix", "/uav/uav2/state")}
    (tf,) = [tf for tf in got["/tf"].transforms if tf.child_frame_id == "uav2"]
    assert tf.parent_frame_id == "world"
    assert (tf.translation.x, tf.translation.y, tf.translation.z) == pytest.approx((s.x_m, s.y_m, s.altitude_m))
    q = (tf.rotation.x, tf.rotation.y, tf.rotation.z, tf.rotation.w)
    nose = rotate(q, (1.0, 0.0, 0.0))
    # Heading is clockwise from north: the nose's horizontal direction is (sin h, cos h).
    assert math.atan2(nose[0], nose[1]) % (2 * math.pi) == pytest.approx(s.heading_rad % (2 * math.pi))
    o = scenario.origin
    lat, lon, _ = local_to_geodetic(o.lat_deg, o.lon_deg, o.ground_m, s.x_m, s.y_m, s.altitude_m)
    fix = got["/uav/uav2/fix"]
    assert (fix.latitude, fix.longitude) == pytest.approx((lat, lon), abs=1e-12)
    assert fix.altitude == pytest.approx(o.ground_m + s.altitude_m)
    st = got["/uav/uav2/state"]
    d = 0.5 * 10.0 ** -topics.STATE_DECIMALS  # the state is rounded to STATE_DECIMALS
    assert st["xtrack_m"] == pytest.approx(s.xtrack_m, abs=d)
    assert st["airspeed_mps"] == pytest.approx(s.airspeed_mps, abs=d)
    assert st["bank_deg"] == pytest.approx(s.bank_deg, abs=d) and st["altitude_m"] == pytest.approx(s.altitude_m, abs=d)
    assert st["heading_deg"] == pytest.approx(math.degrees(s.heading_rad) % 360.0, abs=d)
    assert st["throttle"] == pytest.approx(s.throttle, abs=d)
    assert st["course_cmd_deg"] == pytest.approx(s.course_cmd_deg, abs=d)


@pytest.mark.parametrize("heading_deg, pitch_deg, roll_deg, axis, want", [
    (0, 0, 0, (1, 0, 0), (0, 1, 0)),      # heading north: nose along +y (north)
    (90, 0, 0, (1, 0, 0), (1, 0, 0)),     # heading east: nose along +x (east)
    (180, 0, 0, (1, 0, 0), (0, -1, 0)),
    (90, 30, 0, (1, 0, 0), (math.cos(math.radians(30)), 0, math.sin(math.radians(30)))),  # nose up
    (90, 0, 30, (0, 1, 0), (0, math.cos(math.radians(30)), math.sin(math.radians(30)))),  # right wing down
])
def test_attitude_quaternion(heading_deg: float, pitch_deg: float, roll_deg: float,
                             axis: tuple, want: tuple) -> None:
    q = body_to_enu_quaternion(math.radians(roll_deg), math.radians(pitch_deg), math.radians(heading_deg))
    assert sum(c * c for c in q) == pytest.approx(1.0)
    assert rotate(q, axis) == pytest.approx(want, abs=1e-12)


def _last(log_path: Path, topic: str):  # noqa: ANN202
    return [m.message for m in iter_messages(log_path, (topic,))][-1]


def test_scene_colours_follow_states(log_path: Path) -> None:
    ents = {e.id: e for e in _last(log_path, "/scene").entities}
    assert {"battlefield", "nfz:nfz1", "nfz:ridge", "threat:thr1", "threat:thr2",
            "target:targ1", "target:targ2", "target:targ3"} == set(ents)

    def rgba(c) -> tuple:  # noqa: ANN001
        return pytest.approx((c.r, c.g, c.b, c.a))

    assert rgba(ents["target:targ1"].spheres[0].color) == scn.TARGET_COLORS["classified"]
    assert rgba(ents["target:targ2"].spheres[0].color) == scn.NEUTRAL  # an unknown state
    assert rgba(ents["target:targ3"].spheres[0].color) == scn.TARGET_COLORS["unclassified"]
    assert rgba(ents["threat:thr1"].cylinders[0].color) == scn.THREAT_COLORS["fired"]
    assert rgba(ents["threat:thr2"].cylinders[0].color) == scn.THREAT_COLORS["active"]
    assert ents["nfz:nfz1"].cylinders and ents["nfz:ridge"].triangles[0].points
    scene = _last(log_path, "/scene")
    assert [d.type for d in scene.deletions] == [1]  # delete all, then the whole set


def test_uav_markers_follow_their_frames(log_path: Path) -> None:
    ents = _last(log_path, "/uavs").entities
    assert [(e.id, e.frame_id, e.frame_locked) for e in ents] == [
        ("uav:uav1", "uav1", True), ("uav:uav2", "uav2", True)]
    assert all(e.arrows for e in ents)


def test_plan_entities(log_path: Path) -> None:
    ents = {e.id: e for e in _last(log_path, "/plan").entities}
    assert {"path:uav1", "path:uav2", "roadmap", "inflated_zones", "candidates", "steps:uav1",
            "zones_used"} == set(ents)
    p1 = ents["path:uav1"]
    assert len(p1.lines) == 2  # the path and its return path
    pts = [(p.x, p.y) for p in p1.lines[0].points]
    assert pts[0] == pytest.approx((20.5, 15.0)) and pts[-1] == pytest.approx((30.0, 27.0))
    assert all(p.z == 50.0 for p in p1.lines[0].points)  # drawn at the flight altitude
    free, blocked = ents["roadmap"].lines  # the edge to vertex -1 is dropped
    assert (len(free.points), len(blocked.points)) == (4, 2)
    assert len(ents["inflated_zones"].lines) == 1
    # One line per candidate: the filleted path, else the shortened one.
    c1, c2 = ents["candidates"].lines
    assert len(c1.points) == len(make_plan().uavs["uav1"].path.waypoints()) and len(c2.points) == 2
    assert len(ents["steps:uav1"].spheres) == 3
    assert [len(r.points) for r in ents["zones_used"].lines] == [4, 3]


def test_plan_details_in_other_shapes(tmp_path: Path, scenario) -> None:  # noqa: ANN001
    import numpy as np
    from shapely.geometry import box

    plan = make_plan()
    details = {
        "roadmap": {"edges": np.array([[(0.0, 0.0), (5.0, 5.0)], [(5.0, 5.0), (9.0, 1.0)]])},
        "candidates": {"uav1": {"targ1": plan.uavs["uav1"].path, "targ2": np.array([(0, 0), (3, 4)])}},
        "steps": [np.array([(1.0, 1.0), (2.0, 2.0)]), np.array([(3.0, 3.0)])],  # in the plan's UAV order
        "zones_used": [(17.0, 28.0, 21.0, 32.0), {"xmin_m": 40, "ymin_m": 5, "xmax_m": 45, "ymax_m": 20},
                       box(0, 0, 1, 1)],
    }
    path = tmp_path / "shapes.mcap"
    with Recorder(path, scenario=scenario, scenario_text="") as rec:
        rec.plan(0.0, make_plan(details))
    ents = {e.id: e for e in _last(path, "/plan").entities}
    assert len(ents["roadmap"].lines[0].points) == 4
    assert len(ents["candidates"].lines) == 2
    assert (len(ents["steps:uav1"].spheres), len(ents["steps:uav2"].spheres)) == (2, 1)
    assert [len(r.points) for r in ents["zones_used"].lines] == [4, 4, 5]


@pytest.mark.parametrize("details", [
    {},
    {"roadmap": "not a roadmap", "candidates": 5, "steps": 3.0, "zones_used": {"a": None}},
    {"roadmap": {"vertices": [(0, 0)], "edges": [(0, 7)]}, "steps": [[1, 2, 3, 4]],
     "zones_used": [float("nan")] * 4, "candidates": [[(0, 0)], None]},
])
def test_plan_details_are_optional_and_read_defensively(tmp_path: Path, scenario, details: dict) -> None:  # noqa: ANN001
    path = tmp_path / "p.mcap"
    with Recorder(path, scenario=scenario, scenario_text="") as rec:
        rec.plan(0.0, make_plan(details))
    ents = {e.id for e in _last(path, "/plan").entities}
    assert ents == {"path:uav1", "path:uav2"}


def test_nonfinite_values_never_reach_json(tmp_path: Path, scenario) -> None:  # noqa: ANN001
    path = tmp_path / "nan.mcap"
    with Recorder(path, scenario=scenario, scenario_text="") as rec:
        rec.uav(0.0, "uav1", sample(0.0, 0)._replace(xtrack_m=float("nan"),
                                                  course_cmd_deg=float("inf")))
        rec.uav(0.05, "uav1", sample(0.05, 0)._replace(x_m=float("nan")))
    log = read_log(path)
    assert log.message_counts["/tf"] == 1 and log.message_counts["/uav/uav1/fix"] == 1
    assert log.message_counts["/uav/uav1/state"] == 2
    assert log.metadata[topics.META_STATUS]["nonfinite_poses"] == "1"
    with open(path, "rb") as f:
        states = [_strict_json(m.data) for _, ch, m in make_reader(f).iter_messages(topics=["/uav/uav1/state"])]
    assert states[0]["xtrack_m"] is None and states[0]["course_cmd_deg"] is None
    assert states[1]["x_m"] is None and states[1]["y_m"] is not None


def test_state_values_are_rounded_alike_with_and_without_nonfinite_ones() -> None:
    """All-finite states take one fixed-decimals format, the others a value-by-value one:
    the numbers read back are the same, each rounded to its decimals."""
    import random
    rng = random.Random(3)
    n = len(topics.STATE_EXTRA_FIELDS + topics.STATE_FIELDS)
    for _ in range(500):
        values = [rng.uniform(-1e4, 1e4) * 10 ** rng.randint(-6, 0) for _ in range(n)]
        fast = json.loads(topics.state_json(1_234_567_890, tuple(values)))
        slow = json.loads(topics.state_json(1_234_567_890, tuple(values[:-1]) + (float("nan"),)))
        assert fast["t_s"] == round(values[0], 9) == slow["t_s"]
        for name, v in zip(topics.STATE_EXTRA_FIELDS[1:] + topics.STATE_FIELDS[:-1], values[1:-1], strict=True):
            assert fast[name] == round(v, topics.STATE_DECIMALS) == slow[name], name
        assert fast["throttle"] == round(values[-1], topics.STATE_DECIMALS) and slow["throttle"] is None
        assert fast["timestamp"] == {"sec": 1, "nsec": 234_567_890}


def test_existing_file_is_never_overwritten(tmp_path: Path, scenario) -> None:  # noqa: ANN001
    path = tmp_path / "old.mcap"
    path.write_bytes(b"precious")
    with pytest.raises(RecordError, match="never overwritten"):
        Recorder(path, scenario=scenario, scenario_text="")
    assert path.read_bytes() == b"precious"


@pytest.mark.parametrize("exc, status", [(RuntimeError, "failed"), (KeyboardInterrupt, "interrupted")])
def test_exception_in_with_leaves_a_finished_file(tmp_path: Path, scenario, exc, status: str) -> None:  # noqa: ANN001
    path = tmp_path / "x.mcap"
    with pytest.raises(exc):
        with Recorder(path, scenario=scenario, scenario_text=SCENARIO_YAML) as rec:
            record_run(rec, scenario, stop_at_s=2.0 if exc is RuntimeError else None,
                       run_s=3.0 if exc is RuntimeError else 2.0)
            if exc is KeyboardInterrupt:
                raise KeyboardInterrupt("signal 15")
    assert path.read_bytes()[-8:] == b"\x89MCAP0\r\n"  # footer written: a finished file
    log = read_log(path)
    assert log.finished and log.status == status and log.summary is None
    assert exc.__name__ in log.reason
    assert log.message_counts["/tf"] == 40  # everything up to the moment it stopped
    assert log.message_counts["/uav/uav2/state"] == 40
    assert log.scenario_text == SCENARIO_YAML


def test_close_is_idempotent_and_final(tmp_path: Path, scenario) -> None:  # noqa: ANN001
    path = tmp_path / "c.mcap"
    rec = Recorder(path, scenario=scenario, scenario_text="")
    rec.uav(0.0, "uav1", sample(0.0, 0))
    rec.close({"a": 1}, status="interrupted", reason="stopped by test")
    rec.close(status="failed")  # no effect: already closed
    rec.__exit__(None, None, None)
    assert rec.closed
    with pytest.raises(RecordError, match="closed"):
        rec.uav(0.1, "uav1", sample(0.1, 0))
    log = read_log(path)
    assert (log.status, log.reason, log.summary) == ("interrupted", "stopped by test", {"a": 1})


def test_bad_close_status_still_finishes(tmp_path: Path, scenario) -> None:  # noqa: ANN001
    path = tmp_path / "b.mcap"
    rec = Recorder(path, scenario=scenario, scenario_text="")
    with pytest.raises(RecordError, match="close status"):
        rec.close(status="done")
    assert read_log(path).status == "failed" and read_log(path).finished


def test_time_must_not_go_backwards(tmp_path: Path, scenario) -> None:  # noqa: ANN001
    path = tmp_path / "t.mcap"
    with pytest.raises(RecordError, match="backwards"):
        with Recorder(path, scenario=scenario, scenario_text="") as rec:
            rec.uav(1.0, "uav1", sample(1.0, 0))
            rec.uav(1.0, "uav2", sample(1.0, 1))  # same time, another UAV: fine
            rec.uav(0.5, "uav1", sample(0.5, 0))
    log = read_log(path)
    assert log.status == "failed" and log.message_counts["/tf"] == 1  # the t = 1 s step, both UAVs
    with Recorder(tmp_path / "n.mcap", scenario=scenario, scenario_text="") as rec:
        for bad in (float("nan"), -1.0):
            with pytest.raises(RecordError, match="finite"):
                rec.event(bad, "x")
        with pytest.raises(RecordError, match="level"):
            rec.event(0.0, "x", level="loud")


def test_parallel_recorders_do_not_share_channels(tmp_path: Path, scenario) -> None:  # noqa: ANN001
    a, b = tmp_path / "a.mcap", tmp_path / "b.mcap"
    with Recorder(a, scenario=scenario, scenario_text="") as ra, \
            Recorder(b, scenario=scenario, scenario_text="") as rb:
        for i in range(10):
            ra.uav(i * 0.05, "uav1", sample(i * 0.05, 0))
            if i % 2:
                rb.uav(i * 0.05, "uav2", sample(i * 0.05, 1))
        ra.event(1.0, "only in a")
    ca, cb = read_log(a).message_counts, read_log(b).message_counts
    # The SDK writes a channel record with its first message: a topic never used is absent.
    assert (ca["/tf"], ca["/events"], ca.get("/uav/uav2/state", 0)) == (10, 1, 0)
    assert (cb["/tf"], cb.get("/events", 0), cb.get("/uav/uav1/state", 0), cb["/uav/uav2/state"]) == (5, 0, 0, 5)


def test_unknown_keywords_are_rejected(tmp_path: Path, scenario) -> None:  # noqa: ANN001
    with pytest.raises(TypeError):
        Recorder(tmp_path / "k.mcap", scenario=scenario, scenario_text="", bogus=1)  # type: ignore[call-arg]
    assert not (tmp_path / "k.mcap").exists()
    with pytest.raises(TypeError):
        NullRecorder(tmp_path / "k.mcap", scenario=scenario, scenario_text="", bogus=1)  # type: ignore[call-arg]
    with Recorder(tmp_path / "k2.mcap", scenario=scenario, scenario_text="") as rec:
        with pytest.raises(TypeError):
            rec.event(0.0, "x", colour="red")  # type: ignore[call-arg]
        with pytest.raises(TypeError):
            rec.scene(0.0, scenario, target_state={})  # type: ignore[call-arg]


def test_bad_pose_rate(tmp_path: Path, scenario) -> None:  # noqa: ANN001
    for bad in (0.0, -5.0, float("nan")):
        with pytest.raises(RecordError, match="pose_rate_hz"):
            Recorder(tmp_path / "r.mcap", scenario=scenario, scenario_text="", pose_rate_hz=bad)
    assert not (tmp_path / "r.mcap").exists()
    assert Recorder(tmp_path / "r.mcap", scenario=scenario, scenario_text="", pose_rate_hz=50).pose_rate_hz == 50.0


def test_null_recorder_has_the_same_api(tmp_path: Path, scenario) -> None:  # noqa: ANN001
    for name in ("scene", "plan", "uav", "event", "close", "__enter__", "__exit__"):
        assert inspect.signature(getattr(NullRecorder, name)).parameters.keys() == \
            inspect.signature(getattr(Recorder, name)).parameters.keys(), name
    with NullRecorder(tmp_path / "null.mcap", scenario=scenario, scenario_text="", pose_rate_hz=10) as rec:
        assert rec.pose_rate_hz == 10.0
        record_run(rec, scenario, run_s=1.0)  # type: ignore[arg-type]
        rec.close({"a": 1})
    assert rec.closed and not (tmp_path / "null.mcap").exists()


def test_recorders_leave_nothing_behind_in_the_sdk(tmp_path: Path, scenario) -> None:  # noqa: ANN001
    import foxglove.channel

    registry = getattr(foxglove.channel, "_channels_by_id", {})
    before = len(registry)
    for i in range(20):  # a sweep worker makes one recorder per run
        with Recorder(tmp_path / f"{i}.mcap", scenario=scenario, scenario_text="") as rec:
            rec.uav(0.0, "uav1", sample(0.0, 0))
    assert len(registry) == before
    state = read_log(tmp_path / "19.mcap").topics["/uav/uav1/state"]
    assert (state.schema, state.encoding, state.messages) == ("cosim.UavState", "json", 1)


def test_event_fields(tmp_path: Path, scenario) -> None:  # noqa: ANN001
    path = tmp_path / "ev.mcap"
    with Recorder(path, scenario=scenario, scenario_text="") as rec:
        rec.event(0.0, "classified", kind="target", subject="targ1", level="warning")
        rec.event(1.0, "incursion uav2: entered nfz1", kind="incursion", subject="uav2", level="error")
        rec.event(2.0, "plain")
    logs = [m.message for m in iter_messages(path, ("/events",))]
    assert [(g.name, g.message, g.level) for g in logs] == [
        ("target", "targ1: classified", 3), ("incursion", "incursion uav2: entered nfz1", 4),
        ("cosim", "plain", 2)]
