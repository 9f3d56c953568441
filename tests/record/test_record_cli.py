"""``cosim inspect``: output and exit codes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cosim.record import Recorder, read_log

from .conftest import SCENARIO_YAML, record_run, summary


@pytest.fixture
def log_path(tmp_path: Path, scenario) -> Path:  # noqa: ANN001
    path = tmp_path / "rec-decoupled.mcap"
    with Recorder(path, scenario=scenario, scenario_text=SCENARIO_YAML) as rec:
        record_run(rec, scenario, run_s=2.0)
        rec.close(summary())
    return path


def test_inspect_prints_the_run(run_cli, log_path: Path) -> None:  # noqa: ANN001
    code, out, err = run_cli("inspect", log_path)
    assert (code, err) == (0, "")
    assert f"{log_path}: complete" in out
    assert "rec, decoupled planner, plan optimal" in out
    assert "duration  1.95 s simulated" in out
    lines = {ln.split()[0]: ln for ln in out.splitlines() if ln.strip()}
    assert "done" in lines["uav1"] and "flown 18.4 m" in lines["uav1"] and "xtrack max 1.90 m" in lines["uav1"]
    assert "lost" in lines["uav2"] and "shot down by thr2" in lines["uav2"]
    assert "xtrack max -" in lines["uav2"]  # stored as null (it was NaN)
    assert "miss 0.70 m at 1.90 s" in lines["targ1"]
    counts = read_log(log_path).message_counts
    for topic, n in counts.items():
        assert lines[topic].split()[-2:] == [lines[topic].split()[-2], str(n)]
        assert lines[topic].split()[-1] == str(n)
    assert lines["/tf"].split()[1] == "foxglove.FrameTransforms"


def test_inspect_json(run_cli, log_path: Path) -> None:  # noqa: ANN001
    code, out, _ = run_cli("inspect", log_path, "--json")
    assert code == 0
    data = json.loads(out)
    want = summary()
    want["flight"]["uavs"]["uav2"]["xtrack_max_m"] = None
    assert {k: v for k, v in data.items() if k != "log"} == want
    log = data["log"]
    assert log["status"] == "complete" and log["scenario"] == "rec" and not log["recovered"]
    assert {t: v["messages"] for t, v in log["topics"].items()} == read_log(log_path).message_counts
    assert log["topics"]["/uav/uav1/state"] == {"schema": "cosim.UavState", "encoding": "json",
                                                "messages": 40}
    assert log["duration_s"] == pytest.approx(1.95)


def test_inspect_without_summary(run_cli, tmp_path: Path, scenario) -> None:  # noqa: ANN001
    path = tmp_path / "nosummary.mcap"
    with pytest.raises(KeyboardInterrupt):
        with Recorder(path, scenario=scenario, scenario_text=SCENARIO_YAML) as rec:
            record_run(rec, scenario, run_s=1.0)
            raise KeyboardInterrupt
    code, out, _ = run_cli("inspect", path)
    assert code == 0
    assert "interrupted (KeyboardInterrupt: )" in out and "scenario  rec" in out
    assert "no summary stored" in out
    code, out, _ = run_cli("inspect", path, "--json")
    assert code == 0 and list(json.loads(out)) == ["log"]


def test_inspect_shows_a_stored_error(run_cli, tmp_path: Path, scenario) -> None:  # noqa: ANN001
    path = tmp_path / "failed.mcap"
    with Recorder(path, scenario=scenario, scenario_text=SCENARIO_YAML) as rec:
        record_run(rec, scenario, run_s=0.5)
        rec.close({"status": "failed", "error": "TypeError: bad"}, status="failed")
    code, out, _ = run_cli("inspect", path)
    assert code == 0 and f"{path}: failed" in out and "error     TypeError: bad" in out


def test_inspect_truncated_file(run_cli, log_path: Path, tmp_path: Path) -> None:  # noqa: ANN001
    data = log_path.read_bytes()
    tail, half = tmp_path / "tail.mcap", tmp_path / "half.mcap"
    tail.write_bytes(data[: len(data) - 200])  # loses the footer, keeps the data section
    half.write_bytes(data[: len(data) // 2])   # as if killed mid-run: no status record
    code, out, _ = run_cli("inspect", tail)
    assert code == 0
    assert f"{tail}: complete" in out and "no footer" in out  # the status came before the cut
    code, out, _ = run_cli("inspect", half)
    assert code == 0 and f"{half}: unfinished" in out and "no footer" in out
    code, out, _ = run_cli("inspect", half, "--json")
    log = json.loads(out)["log"]
    assert log["recovered"] and not log["finished"] and log["status"] == "unfinished"
    assert 0 < log["messages"] < read_log(log_path).messages


@pytest.mark.parametrize("content, message", [
    (None, "no such file"),
    (b"name: not an mcap\n", "not an MCAP file"),
    (b"", "not an MCAP file"),
    (b"\x89MCAP0\r\n", "no readable MCAP record"),
])
def test_inspect_bad_input_exits_2(run_cli, tmp_path: Path, content: bytes | None, message: str) -> None:  # noqa: ANN001
    path = tmp_path / "bad.mcap"
    if content is not None:
        path.write_bytes(content)
    code, out, err = run_cli("inspect", path)
    assert code == 2 and out == ""
    assert err.startswith(f"error: {path}: {message}") and err.count("\n") == 1


def test_inspect_folder_exits_2(run_cli, tmp_path: Path) -> None:  # noqa: ANN001
    code, _, err = run_cli("inspect", tmp_path)
    assert code == 2 and "is a folder" in err
