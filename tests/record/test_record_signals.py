"""A recording process stopped by a signal leaves a readable file.

SIGTERM: the CLI turns it into KeyboardInterrupt, the recorder's ``__exit__`` finishes the
file with status ``interrupted``. SIGKILL: nothing can run, the file has no footer, and the
reader recovers every complete chunk by scanning the data section.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from cosim.cli.main import main
from cosim.record import read_log

from .conftest import SCENARIO_YAML, make_scenario

# The child records 20 s of simulated time at once (so chunks are flushed, see
# writer.FLUSH_INTERVAL_S), says "ready", then keeps recording slowly until it is stopped.
CHILD = textwrap.dedent("""
    import signal, sys, time
    from pathlib import Path
    import numpy as np
    from cosim.cli.main import _interrupt
    from cosim.planners.path import Path as PlanPath
    from cosim.planners.plan import Plan, UavPlan
    from cosim.record import Recorder, UavSample
    from cosim.scenario import parse_scenario

    signal.signal(signal.SIGTERM, _interrupt)  # exactly what the CLI installs
    folder, out = Path(sys.argv[1]), Path(sys.argv[2])
    text = (folder / "scenario.yaml").read_text()
    sc = parse_scenario(text, base_dir=folder)
    path = PlanPath.polyline([(20.5, 15.0), (30.0, 27.0)])
    plan = Plan(sc.name, "decoupled", "optimal", 0.0,
                {"uav1": UavPlan("uav1", ("targ1",), path, path.waypoints())})
    try:
        with Recorder(out, scenario=sc, scenario_text=text) as rec:
            rec.scene(0.0, sc)
            rec.plan(0.0, plan)
            i = 0
            while True:
                t = i / rec.pose_rate_hz
                for k, u in enumerate(sc.uavs):
                    rec.uav(t, u.id, UavSample(10.0 + k + t, 5.0 + t, 50.0, 0.0, 0.0, 0.3 * t,
                                               13.4, 17.0, 17.0, 0.1, 0.6, 0.0))
                if i == 400:
                    print("ready", flush=True)
                if i > 400:
                    time.sleep(0.001)
                i += 1
    except KeyboardInterrupt:
        sys.exit(130)
""")


def _start(tmp_path: Path) -> tuple[subprocess.Popen, Path]:
    make_scenario(tmp_path)  # the placeholder aircraft folder the child's loader wants
    (tmp_path / "scenario.yaml").write_text(SCENARIO_YAML, encoding="utf-8")
    out = tmp_path / "sig.mcap"
    proc = subprocess.Popen([sys.executable, "-c", CHILD, str(tmp_path), str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = proc.stdout.readline()
    if line.strip() != "ready":
        proc.kill()
        pytest.fail(f"the recording child did not start: {line!r} {proc.stderr.read()}")
    return proc, out


def test_sigterm_leaves_a_finished_file(tmp_path: Path) -> None:
    proc, out = _start(tmp_path)
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=20) == 130, proc.stderr.read()
    assert out.read_bytes()[-8:] == b"\x89MCAP0\r\n"
    log = read_log(out)
    assert log.finished and not log.recovered
    assert log.status == "interrupted" and "signal 15" in log.reason
    assert log.message_counts["/tf"] >= 401  # everything up to "ready" at least
    # Nothing lost at the end either: the last step's transforms are written by close(). The
    # signal lands anywhere in a step, so one topic may hold that last step and another not.
    n_fix = log.message_counts["/uav/uav1/fix"]
    assert abs(log.message_counts["/tf"] - n_fix) <= 1
    assert abs(log.message_counts["/uav/uav2/fix"] - n_fix) <= 1


def test_sigkill_leaves_a_recoverable_file(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    proc, out = _start(tmp_path)
    proc.kill()
    proc.wait(timeout=20)
    assert out.read_bytes()[-8:] != b"\x89MCAP0\r\n"  # no footer: nothing ran after the kill
    log = read_log(out)
    assert log.recovered and not log.finished and log.status == "unfinished"
    # At "ready" 20 s were recorded; chunks are finished every 10 s of simulated time.
    assert log.end_s is not None and log.end_s >= 10.0
    assert log.scenario_text is not None and log.message_counts["/plan"] == 1
    assert main(["inspect", str(out)]) == 0
    assert "no footer" in capsys.readouterr().out
