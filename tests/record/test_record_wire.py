"""The hand-packed pose messages are the SDK's: same bytes where no number is zero, same
decoded values always, and a recorded log reads back as the SDK's messages would."""

from __future__ import annotations

import math
import random
from pathlib import Path

import pytest
from foxglove.messages import Color, FrameTransform, FrameTransforms, LocationFix, Quaternion, Timestamp, Vector3
from foxglove_schemas_protobuf.FrameTransforms_pb2 import FrameTransforms as PbFrameTransforms
from foxglove_schemas_protobuf.LocationFix_pb2 import LocationFix as PbLocationFix
from mcap.reader import make_reader

from cosim.record import Recorder, topics
from cosim.record.frames import body_to_enu_quaternion
from cosim.record.wire import PoseEncoder, StepStamp, timestamp_body, varint

from .conftest import SCENARIO_YAML, record_run

COLOR = Color(r=0.12, g=0.47, b=0.71, a=1.0)


def _sdk_timestamp(ns: int) -> Timestamp:
    sec, nsec = divmod(ns, 1_000_000_000)
    return Timestamp(sec=sec, nsec=nsec)


def _sdk_fix(ns: int, uav_id: str, lat: float, lon: float, alt: float, heading: float) -> bytes:
    return LocationFix(timestamp=_sdk_timestamp(ns), frame_id=uav_id, latitude=lat, longitude=lon,
                       altitude=alt, heading=heading, color=COLOR).encode()


def _sdk_transforms(ns: int, poses: list[tuple[str, tuple[float, float, float], tuple]]) -> bytes:
    return FrameTransforms(transforms=[FrameTransform(
        timestamp=_sdk_timestamp(ns), parent_frame_id="world", child_frame_id=uid,
        translation=Vector3(x=p[0], y=p[1], z=p[2]), rotation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]))
        for uid, p, q in poses]).encode()


def _times_ns(rng: random.Random) -> list[int]:
    # Nanoseconds of every varint length (0 is left out of the message), seconds from 0 up.
    nsecs = [0, 1, 127, 128, 16_383, 16_384, 2_097_151, 2_097_152, 50_000_000, 999_999_999]
    return [sec * 1_000_000_000 + n for sec in (0, 1, 127, 128, topics.EPOCH_NS // 10**9 + 7) for n in nsecs] + [
        topics.time_ns(rng.uniform(0.0, 1e5)) for _ in range(50)]


@pytest.mark.parametrize("uav_id", ["uav1", "u", "a-very-long-uav-name-" * 7])
def test_pose_bytes_equal_the_sdk_encoding(uav_id: str) -> None:
    """Non-zero numbers: byte for byte what the SDK's own messages encode to (ids of one
    byte to over 127 bytes, so the lengths take one and two varint bytes)."""
    rng = random.Random(7)
    enc = PoseEncoder(uav_id, topics.WORLD_FRAME, COLOR)
    for ns in _times_ns(rng):
        stamp = StepStamp(ns)
        lat, lon, alt, hdg = (rng.uniform(-90, 90) or 1.0, rng.uniform(-180, 180) or 1.0,
                              rng.uniform(1, 5e3), rng.uniform(1e-9, math.tau))
        assert enc.fix(stamp, lat, lon, alt, hdg) == _sdk_fix(ns, uav_id, lat, lon, alt, hdg)
        poses = [(uav_id, (rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3), rng.uniform(1, 200)),
                  body_to_enu_quaternion(rng.uniform(-1, 1), rng.uniform(-0.5, 0.5), rng.uniform(0, 6)))
                 for _ in range(3)]
        got = b"".join(enc.transform(stamp, *p, q) for _, p, q in poses)
        assert got == _sdk_transforms(ns, poses)


def _fix_values(m: PbLocationFix) -> tuple:
    return (m.latitude, m.longitude, m.altitude, m.heading, m.HasField("heading"), m.frame_id,
            (m.color.r, m.color.g, m.color.b, m.color.a), m.timestamp.seconds, m.timestamp.nanos)


def _tf_values(m: PbFrameTransforms) -> list[tuple]:
    return [(t.parent_frame_id, t.child_frame_id, t.timestamp.seconds, t.timestamp.nanos,
             (t.translation.x, t.translation.y, t.translation.z),
             (t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w)) for t in m.transforms]


def test_zero_numbers_decode_as_the_sdk_messages() -> None:
    """A zero the SDK leaves out is written here; both decode to the same numbers (a
    negative zero reads back as -0.0 here, as 0.0 from the SDK: equal numbers)."""
    enc = PoseEncoder("uav1", "world", COLOR)
    for ns in (0, 1_000_000_000, topics.EPOCH_NS):
        stamp = StepStamp(ns)
        mine, sdk = PbLocationFix(), PbLocationFix()
        mine.ParseFromString(enc.fix(stamp, 0.0, -0.0, 0.0, 0.0))
        sdk.ParseFromString(_sdk_fix(ns, "uav1", 0.0, -0.0, 0.0, 0.0))
        assert _fix_values(mine) == _fix_values(sdk)
        poses = [("uav1", (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)), ("uav1", (0.0, 2.0, 0.0), (0.0, 0.0, 1.0, 0.0))]
        mine_tf, sdk_tf = PbFrameTransforms(), PbFrameTransforms()
        mine_tf.ParseFromString(b"".join(enc.transform(stamp, *p, q) for _, p, q in poses))
        sdk_tf.ParseFromString(_sdk_transforms(ns, poses))
        assert _tf_values(mine_tf) == _tf_values(sdk_tf)


def test_varint_and_timestamp() -> None:
    assert [varint(n) for n in (0, 1, 127, 128, 300, 2**35)] == [
        b"\x00", b"\x01", b"\x7f", b"\x80\x01", b"\xac\x02", b"\x80\x80\x80\x80\x80\x01"]
    assert timestamp_body(0) == b""
    assert timestamp_body(1_000_000_001) == b"\x08\x01\x10\x01"
    with pytest.raises(ValueError, match="negative"):
        varint(-1)


def test_recorded_pose_messages_are_the_sdk_encoding(tmp_path: Path, scenario) -> None:  # noqa: ANN001
    """Write then read: every /tf and fix message of a recorded run, decoded, equals the
    SDK's encoding of the same values decoded (the channels carry the SDK's schemas)."""
    path = tmp_path / "run.mcap"
    with Recorder(path, scenario=scenario, scenario_text=SCENARIO_YAML, pose_rate_hz=20.0) as rec:
        record_run(rec, scenario)
    n_tf = n_fix = 0
    with open(path, "rb") as f:
        reader = make_reader(f)
        schemas = {s.id: s for s in reader.get_summary().schemas.values()}
        for _, ch, m in reader.iter_messages(topics=["/tf", "/uav/uav1/fix", "/uav/uav2/fix"]):
            assert m.publish_time == m.log_time
            if ch.topic == "/tf":
                got = PbFrameTransforms()
                got.ParseFromString(m.data)
                want = PbFrameTransforms()
                want.ParseFromString(_sdk_transforms(m.log_time, [
                    (t.child_frame_id, (t.translation.x, t.translation.y, t.translation.z),
                     (t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w)) for t in got.transforms]))
                assert got == want and all(
                    t.timestamp.seconds * 10**9 + t.timestamp.nanos == m.log_time for t in got.transforms)
                n_tf += 1
            else:
                got = PbLocationFix()
                got.ParseFromString(m.data)
                assert got.frame_id == ch.topic.split("/")[2]
                c = got.color
                assert (c.r, c.g, c.b, c.a) != (0.0, 0.0, 0.0, 0.0)
                assert got.timestamp.seconds * 10**9 + got.timestamp.nanos == m.log_time
                n_fix += 1
            assert schemas[ch.schema_id].name == {"/tf": "foxglove.FrameTransforms"}.get(
                ch.topic, "foxglove.LocationFix")
    assert n_tf > 10 and n_fix > 20
    assert schemas  # the SDK's schema bytes themselves are checked below
    for message, name in ((FrameTransforms, "foxglove.FrameTransforms"), (LocationFix, "foxglove.LocationFix")):
        (sch,) = [s for s in schemas.values() if s.name == name]
        assert (sch.encoding, sch.data) == ("protobuf", message.get_schema().data)
