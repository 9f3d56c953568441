"""Recorder benchmark: a synthetic 6-UAV, 120 s run at 20 Hz poses, recorded and not.

The same loop (scene every 10 s, a plan at 0 s and a replan at 60 s, an event every 5 s,
poses of every UAV at ``pose_rate_hz``) drives a :class:`~cosim.record.Recorder` and a
:class:`~cosim.record.NullRecorder`; the difference is the recorder's own cost. The loop
builds its samples identically in both, so that cost is what remains.

Times are CPU seconds of the process (every thread, so the writer's own threads count; on a
machine shared with other work the wall clock measures the scheduler as much as the writer).
The targets are ratios within this run, so the machine's speed does not decide them:

* the writer backend: the recorder writes with the Foxglove SDK (Rust), chosen for speed;
  the same pose messages written with the pure-Python ``mcap`` + ``mcap-protobuf-support``
  writer must take at least a third longer (measured: over twice as long), or that choice
  should be revisited;
* compression: zstd chunks against uncompressed chunks of the same run.
"""

from __future__ import annotations

import math
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from cosim.planners.path import Path as PlanPath
from cosim.planners.plan import Plan, UavPlan
from cosim.record import NullRecorder, Recorder, UavSample, read_log
from cosim.scenario.model import Battlefield, CircleZone, Origin, Scenario, Target, Threat, Uav

N_UAVS = 6
RUN_S = 120.0
POSE_RATE_HZ = 20.0

#: Targets (see the module docstring): SDK / pure-Python writer time, zstd / no compression size.
MAX_SDK_TIME_RATIO = 0.75
MAX_ZSTD_SIZE_RATIO = 0.5


class _Uncompressed(Recorder):
    """The same recorder with uncompressed chunks, for the size comparison only."""

    _compression = None


def _scenario() -> tuple[Scenario, str]:
    uavs = tuple(Uav(f"uav{i + 1}", (5.0 + 7.0 * i, 5.0), (0.0, 13.41)) for i in range(N_UAVS))
    targets = tuple(Target(f"targ{i + 1}", (5.0 + 7.0 * i, 45.0)) for i in range(N_UAVS))
    sc = Scenario(name="bench-record", battlefield=Battlefield(0.0, 0.0, 50.0, 50.0), altitude_m=50.0,
                  aircraft="mav85", uavs=uavs, targets=targets,
                  nfz=(CircleZone("nfz1", (25.0, 25.0), 4.0),),
                  threats=(Threat("thr1", (40.0, 30.0), 4.0, 0.3),),
                  origin=Origin(39.65, -79.95, 300.0))
    lines = ["name: bench-record", "battlefield: [0, 0, 50, 50]",
             "origin: {lat_deg: 39.65, lon_deg: -79.95, ground_m: 300}", "altitude_m: 50",
             "aircraft: mav85", "uavs:"]
    lines += [f"  - {{id: {u.id}, position: [{u.position_m[0]}, {u.position_m[1]}], velocity: [0, 13.41]}}"
              for u in uavs]
    lines += ["targets:"] + [f"  - {{id: {t.id}, position: [{t.position_m[0]}, {t.position_m[1]}]}}"
                             for t in targets]
    lines += ["nfz:", "  - {id: nfz1, center: [25, 25], radius_m: 4}",
              "threats:", "  - {id: thr1, position: [40, 30], range_m: 4, pok: 0.3}"]
    return sc, "\n".join(lines) + "\n"


def _plan(sc: Scenario) -> Plan:
    uavs = {}
    for u, t in zip(sc.uavs, sc.targets, strict=True):
        p = PlanPath.polyline([u.position_m, (u.position_m[0] + 3.0, 25.0), t.position_m])
        uavs[u.id] = UavPlan(u.id, (t.id,), p, p.waypoints())
    return Plan(sc.name, "decoupled", "optimal", 0.0, uavs)


def _sample(start_m: tuple[float, float], t_s: float, k: int) -> UavSample:
    """The synthetic pose of UAV number ``k`` at ``t_s``, with a geodetic position as the
    flight model gives it (the loop hands JSBSim's latitude and longitude through)."""
    h = 0.2 * t_s + k
    return UavSample(start_m[0] + math.sin(h), start_m[1] + 0.3 * t_s, 50.0, 0.1 * math.sin(t_s), 0.02, h,
                     13.4, math.degrees(h) % 360.0, math.degrees(h) % 360.0, 0.3 * math.sin(t_s), 0.6, 5.7,
                     lat_deg=39.65 + 1e-6 * t_s, lon_deg=-79.95 + 1e-6 * k)


def _drive(rec: Recorder | NullRecorder, sc: Scenario, plan: Plan) -> int:
    """The sim loop's recording calls (one :meth:`~cosim.record.Recorder.poses` call per step);
    returns the number of pose samples."""
    steps = int(RUN_S * POSE_RATE_HZ)
    scene_every = int(10.0 * POSE_RATE_HZ)
    event_every = int(5.0 * POSE_RATE_HZ)
    for i in range(steps):
        t = i / POSE_RATE_HZ
        if i % scene_every == 0:
            rec.scene(t, sc, target_states={"targ1": "classified"})
        if i == 0 or i == steps // 2:
            rec.plan(t, plan)
        if i % event_every == 0:
            rec.event(t, f"tick {i}", kind="bench")
        rec.poses(t, [(u.id, _sample(u.position_m, t, k)) for k, u in enumerate(sc.uavs)])
    rec.close({"bench": True})
    return steps * len(sc.uavs)


def _pose_frames(sc: Scenario) -> list[tuple[int, list[tuple]]]:
    """Per step: (log time, per UAV (id, x, y, z, quaternion, lat, lon, alt, state JSON))."""
    from cosim.geo import local_to_geodetic
    from cosim.record import topics
    from cosim.record.frames import body_to_enu_quaternion

    o = sc.origin
    frames = []
    for i in range(int(RUN_S * POSE_RATE_HZ)):
        t = i / POSE_RATE_HZ
        ns = topics.time_ns(t)
        rows = []
        for k, u in enumerate(sc.uavs):
            h = 0.2 * t + k
            x, y, z = u.position_m[0] + math.sin(h), u.position_m[1] + 0.3 * t, 50.0
            lat, lon, _ = local_to_geodetic(o.lat_deg, o.lon_deg, o.ground_m, x, y, z)
            state = topics.state_json(ns, (t, x, y, math.degrees(h), 13.4, z, 5.7, 17.0, 17.0, 0.3, 0.6))
            rows.append((u.id, x, y, z, body_to_enu_quaternion(0.1, 0.02, h), lat, lon, o.ground_m + z, state))
        frames.append((ns, rows))
    return frames


def _write_sdk(path: Path, frames: list[tuple[int, list[tuple]]]) -> None:
    from foxglove.channels import FrameTransformsChannel, LocationFixChannel
    from foxglove.messages import FrameTransform, FrameTransforms, LocationFix, Quaternion, Vector3

    import foxglove
    from cosim.record import topics
    from cosim.record.scene import timestamp

    ctx = foxglove.Context()
    with foxglove.open_mcap(path, context=ctx) as _:
        tf = FrameTransformsChannel(topics.TF, context=ctx)
        fix = {r[0]: LocationFixChannel(topics.fix_topic(r[0]), context=ctx) for r in frames[0][1]}
        state = {r[0]: foxglove.Channel(topics.state_topic(r[0]), schema=topics.STATE_SCHEMA, context=ctx)
                 for r in frames[0][1]}
        for ns, rows in frames:
            ts = timestamp(ns)
            tf.log(FrameTransforms(transforms=[FrameTransform(
                timestamp=ts, parent_frame_id="world", child_frame_id=r[0],
                translation=Vector3(x=r[1], y=r[2], z=r[3]),
                rotation=Quaternion(x=r[4][0], y=r[4][1], z=r[4][2], w=r[4][3])) for r in rows]), log_time=ns)
            for r in rows:
                fix[r[0]].log(LocationFix(timestamp=ts, frame_id=r[0], latitude=r[5], longitude=r[6],
                                          altitude=r[7]), log_time=ns)
                state[r[0]].log(r[8], log_time=ns)


def _write_python(path: Path, frames: list[tuple[int, list[tuple]]]) -> None:
    import json

    from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms
    from foxglove_schemas_protobuf.LocationFix_pb2 import LocationFix
    from mcap.writer import CompressionType, Writer
    from mcap_protobuf.schema import register_schema

    from cosim.record import topics

    with open(path, "wb") as f:
        w = Writer(f, compression=CompressionType.ZSTD)
        w.start()
        tf_id = w.register_channel(topics.TF, "protobuf", register_schema(w, FrameTransforms))
        fix_schema = register_schema(w, LocationFix)
        state_schema = w.register_schema(topics.STATE_SCHEMA_NAME, "jsonschema",
                                         json.dumps(topics.STATE_SCHEMA).encode())
        ids = [r[0] for r in frames[0][1]]
        fix = {u: w.register_channel(topics.fix_topic(u), "protobuf", fix_schema) for u in ids}
        state = {u: w.register_channel(topics.state_topic(u), "json", state_schema) for u in ids}
        for ns, rows in frames:
            sec, nsec = divmod(ns, 1_000_000_000)
            msg = FrameTransforms()
            for r in rows:
                t = msg.transforms.add()
                t.timestamp.seconds, t.timestamp.nanos = sec, nsec
                t.parent_frame_id, t.child_frame_id = "world", r[0]
                t.translation.x, t.translation.y, t.translation.z = r[1], r[2], r[3]
                t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w = r[4]
            w.add_message(tf_id, log_time=ns, publish_time=ns, data=msg.SerializeToString())
            for r in rows:
                fx = LocationFix(frame_id=r[0], latitude=r[5], longitude=r[6], altitude=r[7])
                fx.timestamp.seconds, fx.timestamp.nanos = sec, nsec
                w.add_message(fix[r[0]], log_time=ns, publish_time=ns, data=fx.SerializeToString())
                w.add_message(state[r[0]], log_time=ns, publish_time=ns, data=r[8])
        w.finish()


def run(quick: bool = False) -> dict[str, Any]:
    """Time recording against not recording; report messages/s and MB written."""
    sc, text = _scenario()
    plan = _plan(sc)
    repeats = 1 if quick else 3
    rec_s, null_s = [], []
    poses = messages = size = 0
    with tempfile.TemporaryDirectory(prefix="cosim-bench-record-") as tmp:
        for r in range(repeats):
            t0 = time.process_time()
            poses = _drive(NullRecorder(pose_rate_hz=POSE_RATE_HZ), sc, plan)
            null_s.append(time.process_time() - t0)
            path = Path(tmp) / f"run{r}.mcap"
            t0 = time.process_time()
            _drive(Recorder(path, scenario=sc, scenario_text=text, pose_rate_hz=POSE_RATE_HZ), sc, plan)
            rec_s.append(time.process_time() - t0)
            size = path.stat().st_size
            messages = read_log(path).messages
        raw = Path(tmp) / "uncompressed.mcap"
        _drive(_Uncompressed(raw, scenario=sc, scenario_text=text, pose_rate_hz=POSE_RATE_HZ), sc, plan)
        raw_size = raw.stat().st_size
        frames = _pose_frames(sc)
        sdk_s, py_s = [], []
        for r in range(repeats):
            t0 = time.process_time()
            _write_sdk(Path(tmp) / f"sdk{r}.mcap", frames)
            sdk_s.append(time.process_time() - t0)
            t0 = time.process_time()
            _write_python(Path(tmp) / f"py{r}.mcap", frames)
            py_s.append(time.process_time() - t0)
        pose_messages = read_log(Path(tmp) / "py0.mcap").messages
        if read_log(Path(tmp) / "sdk0.mcap").message_counts != read_log(Path(tmp) / "py0.mcap").message_counts:
            raise RuntimeError("the two writers wrote different messages")  # the comparison would be void
    rec_med, null_med = statistics.median(rec_s), statistics.median(null_s)
    cost_s = max(rec_med - null_med, 1e-9)
    sdk_med, py_med = statistics.median(sdk_s), statistics.median(py_s)
    writer_ratio = sdk_med / py_med
    ratio = size / raw_size
    row = {
        "case": f"{N_UAVS} UAVs, {RUN_S:g} s at {POSE_RATE_HZ:g} Hz",
        "repeats": repeats,
        "messages": messages,
        "mb": round(size / 1e6, 3),
        "mb_uncompressed": round(raw_size / 1e6, 3),
        "record_s": round(rec_med, 4),
        "null_s": round(null_med, 4),
        "messages_per_s": round(messages / cost_s),
        "us_per_pose": round(1e6 * cost_s / poses, 2),
        "bytes_per_pose": round(size / poses, 1),
        "record_s_per_sim_s": round(rec_med / RUN_S, 5),
    }
    writers = {
        "case": "pose messages only, prebuilt: SDK vs pure-Python mcap writer",
        "messages": pose_messages,
        "sdk_s": round(sdk_med, 4),
        "python_s": round(py_med, 4),
        "sdk_messages_per_s": round(pose_messages / sdk_med),
        "python_messages_per_s": round(pose_messages / py_med),
    }
    return {
        "name": "recorder",
        "rows": [row, writers],
        "targets": [
            {"what": "writer time, Foxglove SDK / pure-Python mcap (same messages)", "value": writer_ratio,
             "limit": MAX_SDK_TIME_RATIO, "ok": writer_ratio < MAX_SDK_TIME_RATIO},
            {"what": "log size, zstd / uncompressed chunks (same run)", "value": ratio,
             "limit": MAX_ZSTD_SIZE_RATIO, "ok": ratio < MAX_ZSTD_SIZE_RATIO},
        ],
    }
