"""`cosim fly --live`: a Foxglove client connects while the run flies; Ctrl-C ends both."""

from __future__ import annotations

import asyncio
import json
import re
import signal
import struct
import subprocess
import sys
import time

import pytest

from cosim.record.live import SUBPROTOCOL
from cosim.record.reader import read_log

websockets = pytest.importorskip("websockets")

MESSAGE_DATA, TIME = 0x01, 0x02


def _start(repo_root, tmp_path, *extra: str) -> tuple[subprocess.Popen, str]:
    proc = subprocess.Popen(
        [sys.executable, "-m", "cosim.cli.main", "fly", str(repo_root / "scenarios" / "s2.yaml"),
         "--planner", "decoupled", "--out", str(tmp_path), "--live", "--port", "0", *extra],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    assert proc.stderr is not None
    while time.monotonic() < deadline:
        line = proc.stderr.readline()
        m = re.search(r"live: serving (ws://\S+)", line)
        if m:
            return proc, m.group(1)
        if not line and proc.poll() is not None:
            break
    proc.kill()
    pytest.fail(f"no live address printed: {proc.communicate()}")


async def _watch(url: str) -> tuple[str, set[str], dict[str, int], int]:
    """Connect and subscribe to every channel as it is advertised (the recorder creates its
    channels one by one, so a client that connects early sees them in several advertise
    messages); count data messages per topic and time messages."""
    async with websockets.connect(url, subprotocols=[SUBPROTOCOL]) as ws:
        topics: dict[int, str] = {}   # channel id -> topic
        subs: dict[int, int] = {}     # subscription id -> channel id
        counts: dict[str, int] = {}
        times = 0
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline and (times < 3 or len(counts) < 3):
            data = await asyncio.wait_for(ws.recv(), 30)
            if isinstance(data, str):
                frame = json.loads(data)
                if frame["op"] == "advertise":
                    new = [c for c in frame["channels"] if c["id"] not in topics]
                    topics.update({c["id"]: c["topic"] for c in new})
                    first = len(subs)
                    subs.update({first + i: c["id"] for i, c in enumerate(new)})
                    await ws.send(json.dumps({"op": "subscribe", "subscriptions": [
                        {"id": first + i, "channelId": c["id"]} for i, c in enumerate(new)]}))
            elif data[0] == MESSAGE_DATA:
                topic = topics[subs[struct.unpack("<I", data[1:5])[0]]]
                counts[topic] = counts.get(topic, 0) + 1
            elif data[0] == TIME:
                times += 1
        return ws.subprotocol, set(topics.values()), counts, times


@pytest.mark.slow
def test_live_view_serves_the_run_and_ctrl_c_ends_both(repo_root, tmp_path):
    # At half real time s2's 2.4 s flight lasts about 5 s of wall time: long enough to watch.
    proc, url = _start(repo_root, tmp_path, "--speed", "0.25")
    try:
        protocol, advertised, counts, times = asyncio.run(_watch(url))
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert protocol == SUBPROTOCOL
    # The same channels as the file.
    assert {"/tf", "/scene", "/plan", "/uavs", "/map", "/events", "/uav/uav1/fix",
            "/uav/uav1/state", "/uav/uav2/state"} <= advertised
    # Subscribed after they were logged, the static topics arrive all the same.
    assert counts.get("/scene", 0) >= 1 and counts.get("/plan", 0) >= 1
    assert counts.get("/tf", 0) >= 1
    assert times >= 3
    assert proc.returncode == 130, err
    logs = list(tmp_path.glob("*.mcap"))
    assert len(logs) == 1 and str(logs[0]) in err
    log = read_log(logs[0])
    assert log.status == "interrupted"


def test_live_with_no_record_is_bad_input(run_cli, scenarios_dir):
    code, _, err = run_cli("fly", scenarios_dir / "s2.yaml", "--planner", "decoupled", "--live", "--no-record")
    assert code == 2
    assert err.strip().splitlines()[-1].startswith("error: --live:")


def test_a_port_in_use_is_a_bad_port(run_cli, scenarios_dir, tmp_path):
    """As an --out that cannot be written is a bad --out: exit 2 (was 1, an internal failure)."""
    import socket

    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        code, out, err = run_cli("fly", scenarios_dir / "s2.yaml", "--planner", "decoupled", "--live",
                                 "--port", port, "--out", tmp_path)
    assert code == 2 and out == ""
    assert err.startswith(f"error: --port: live view cannot serve on 127.0.0.1:{port}: ") and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []  # refused before the log was created


@pytest.mark.parametrize("flags", [["--port", "9000"], ["--speed", "10"]])
def test_live_view_flags_without_live_are_bad_input(run_cli, scenarios_dir, flags):
    # They were silently unused: the run flew unserved, unpaced, as if obeyed.
    code, out, err = run_cli("fly", scenarios_dir / "s2.yaml", "--planner", "decoupled", "--no-record", *flags)
    assert code == 2 and out == ""
    assert err == f"error: {flags[0]}: sets the live view; give --live too\n"


@pytest.mark.parametrize("speed", ["0", "-2", "fast", "inf"])
def test_bad_live_speed_is_bad_input(run_cli, scenarios_dir, tmp_path, speed):
    code, _, err = run_cli("fly", scenarios_dir / "s2.yaml", "--planner", "decoupled", "--live",
                           "--out", tmp_path, "--speed", speed)
    assert code == 2
    assert "--speed" in err
    assert not list(tmp_path.glob("*.mcap"))


def test_fly_plot_draws_the_flight_and_refuses_to_overwrite(run_cli, scenarios_dir, tmp_path):
    png = tmp_path / "s4.png"
    code, _, err = run_cli("fly", scenarios_dir / "s4.yaml", "--planner", "decoupled", "--no-record", "--plot", png)
    assert code == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    code, _, err = run_cli("fly", scenarios_dir / "s4.yaml", "--planner", "decoupled", "--no-record", "--plot", png)
    assert code == 2 and "--plot" in err
    code, _, err = run_cli("fly", scenarios_dir / "s4.yaml", "--planner", "decoupled", "--no-record", "--plot", png,
                           "--force")
    assert code == 0, err
