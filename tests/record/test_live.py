"""The live view: Foxglove's WebSocket protocol as a client sees it, and the pacing."""

from __future__ import annotations

import asyncio
import json
import struct

import pytest
from foxglove.channels import SceneUpdateChannel
from foxglove.messages import SceneEntity, SceneUpdate

from cosim.errors import InputError
from cosim.record.live import SUBPROTOCOL, LiveView, parse_speed

websockets = pytest.importorskip("websockets")

# Binary opcodes of Foxglove's WebSocket protocol (server to client).
MESSAGE_DATA, TIME = 0x01, 0x02


async def _advertised(ws) -> dict[str, int]:
    """Read text frames until the channels are advertised: topic -> channel id."""
    while True:
        frame = json.loads(await asyncio.wait_for(ws.recv(), 10))
        if frame["op"] == "advertise":
            return {c["topic"]: c["id"] for c in frame["channels"]}


def test_late_subscriber_gets_the_latest_scene_and_the_simulated_time():
    live = LiveView(port=0, speed=None)
    try:
        scene = live.tee("/scene", SceneUpdateChannel("/scene", context=live.context),
                         SceneUpdateChannel("/scene", context=live.context))
        # Logged before any client exists: dropped by the server, kept by the view.
        scene.log(SceneUpdate(entities=[SceneEntity(id="old")]), log_time=5)
        scene.log(SceneUpdate(entities=[SceneEntity(id="new")]), log_time=7)

        async def client() -> tuple[str, bytes, bytes]:
            async with websockets.connect(live.url, subprotocols=[SUBPROTOCOL]) as ws:
                channels = await _advertised(ws)
                await ws.send(json.dumps({"op": "subscribe",
                                          "subscriptions": [{"id": 9, "channelId": channels["/scene"]}]}))
                data = await asyncio.wait_for(ws.recv(), 10)
                live.pace(2.5, 2_500_000_000)
                clock = await asyncio.wait_for(ws.recv(), 10)
                return ws.subprotocol, data, clock

        protocol, data, clock = asyncio.run(client())
    finally:
        live.stop()
    assert protocol == SUBPROTOCOL
    op, subscription, log_time = struct.unpack("<BIQ", data[:13])
    assert (op, subscription, log_time) == (MESSAGE_DATA, 9, 7)
    assert b"new" in data[13:] and b"old" not in data[13:]
    assert struct.unpack("<BQ", clock[:9]) == (TIME, 2_500_000_000)


def test_pace_holds_the_run_to_the_requested_speed():
    wall = [100.0]
    slept: list[float] = []

    def sleep(s: float) -> None:
        slept.append(s)
        wall[0] += s

    live = LiveView(port=0, speed=2.0, clock=lambda: wall[0], sleep=sleep)
    try:
        live.pace(0.0, 0)
        live.pace(1.0, 1)       # 1 simulated second at 2x: 0.5 s of wall time
        wall[0] += 0.2          # the simulation itself took 0.2 s
        live.pace(2.0, 2)       # due at wall 101.0; now 100.7
    finally:
        live.stop()
    assert slept == pytest.approx([0.5, 0.3])


def test_unpaced_never_sleeps():
    live = LiveView(port=0, speed=None, sleep=lambda s: pytest.fail("slept"))
    try:
        for k in range(5):
            live.pace(k * 10.0, k)
    finally:
        live.stop()


@pytest.mark.parametrize("text, value", [("1", 1.0), ("2.5", 2.5), ("max", None), ("MAX", None)])
def test_parse_speed(text, value):
    assert parse_speed(text) == value


@pytest.mark.parametrize("text", ["0", "-1", "inf", "nan", "fast"])
def test_parse_speed_rejects(text):
    with pytest.raises(InputError, match="--speed"):
        parse_speed(text)


def test_bad_port_is_input_error():
    with pytest.raises(InputError, match="--port"):
        LiveView(port=70000)
