"""A ``cosim fly`` stopped mid-run (SIGTERM, Ctrl-C) still leaves a finished, readable log."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest

from cosim.record.reader import read_log

pytestmark = pytest.mark.slow


def _m1_under_way(repo_root, tmp_path) -> subprocess.Popen:  # noqa: ANN001
    """A ``cosim fly`` of m1 whose log exists and whose flight is under way."""
    # A run started in the background of a shell without job control (as CI runners may
    # start the tests) inherits SIGINT ignored; the child gets the terminal's default back,
    # as `cosim fly` typed at a prompt has it.
    proc = subprocess.Popen([sys.executable, "-m", "cosim.cli.main", "fly", str(repo_root / "scenarios" / "m1.yaml"),
                             "--planner", "decoupled", "--out", str(tmp_path)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 120
    while not list(tmp_path.glob("*.mcap")) and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(2.0)
    return proc


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_signal_mid_flight_finishes_the_log(repo_root, tmp_path, sig):
    proc = _m1_under_way(repo_root, tmp_path)
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=120)
    # The end of stdout says how far the run got if the signal was missed.
    assert proc.returncode == 130, (err, out[-1500:])
    assert "interrupted at t = " in err and "Traceback" not in err
    (log,) = tmp_path.glob("m1-decoupled-*.mcap")
    run = read_log(log)
    assert run.finished and run.status == "interrupted"
    assert run.summary is not None and run.summary["flight"]["status"] == "interrupted"
    assert run.topics["/uav/uav1/state"].messages > 10
    assert all(u["status"] in ("interrupted", "lost", "done") for u in run.summary["flight"]["uavs"].values())


@pytest.mark.parametrize("second", [signal.SIGINT, signal.SIGTERM])
def test_a_second_signal_within_50_ms_does_not_cut_the_finishing_short(repo_root, tmp_path, second):
    """Two Ctrl-C (or a Ctrl-C and a SIGTERM) in quick succession: still exit 130, the log
    finished with its end event and summary, and the message names the log."""
    proc = _m1_under_way(repo_root, tmp_path)
    proc.send_signal(signal.SIGINT)
    time.sleep(0.01)
    proc.send_signal(second)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, (err, out[-1500:])
    (log,) = tmp_path.glob("m1-decoupled-*.mcap")
    last = err.strip().splitlines()[-1]
    assert last.startswith("error: interrupted at t = ") and last.endswith(f"the log up to then is in {log}")
    assert "Traceback" not in err
    run = read_log(log)
    assert run.finished and run.status == "interrupted"
    assert run.summary is not None and run.summary["flight"]["status"] == "interrupted"
