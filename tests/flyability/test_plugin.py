"""The pytest plugin end to end, as a user runs it on their own scenario folder."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.flyability


def _pytest(cwd: Path, *args: str) -> subprocess.CompletedProcess:
    # A separate process in a folder of its own: no repository ini file, only the installed plugin.
    return subprocess.run([sys.executable, "-m", "pytest", "--pyargs", "cosim.testing.suite", "-q",
                           "-p", "no:cacheprovider", *args], cwd=cwd, capture_output=True, text=True, timeout=300)


def test_scenarios_dir_golden_files_written_then_compared(tmp_path: Path, scenarios_dir: Path) -> None:
    mine = tmp_path / "mine"
    mine.mkdir()
    shutil.copy(scenarios_dir / "s4.yaml", mine / "s4.yaml")

    first = _pytest(tmp_path, "--scenarios", str(mine))
    assert first.returncode == 1, first.stdout
    assert "2 failed" in first.stdout
    # Paths are shown relative to the working folder.
    assert f"no golden file {Path('mine', 'golden', 's4-decoupled.json')}" in first.stdout
    # The command it gives names the packaged suite: without it, pytest ran no test and wrote nothing.
    hint = f"python -m pytest --pyargs cosim.testing.suite --scenarios {mine} --update-golden"
    assert f"write it with: {hint}" in first.stdout

    update = subprocess.run([sys.executable, *hint.split()[1:], "-q", "-p", "no:cacheprovider"], cwd=tmp_path,
                            capture_output=True, text=True, timeout=300)
    assert update.returncode == 0, update.stdout
    assert "rewrote 2 golden file(s)" in update.stdout
    golden = mine / "golden" / "s4-decoupled.json"
    assert golden.is_file() and (mine / "golden" / "s4-combined.json").is_file()

    again = _pytest(tmp_path, "--scenarios", str(mine))
    assert again.returncode == 0 and "2 passed" in again.stdout, again.stdout

    doc = json.loads(golden.read_text())
    doc["values"]["uav1.xtrack_max_m"] += 1.0
    golden.write_text(json.dumps(doc, indent=1))
    moved = _pytest(tmp_path, "--scenarios", str(mine), "-m", "flyability and not slow")
    assert moved.returncode == 1 and "1 failed, 1 passed" in moved.stdout, moved.stdout
    row = next(line for line in moved.stdout.splitlines() if line.split()[:1] == ["uav1.xtrack_max_m"])
    assert row.split()[-1] == "FAIL" and row.split()[3] == "-1"


def test_suite_without_a_scenario_folder_says_what_to_give(tmp_path: Path) -> None:
    r = _pytest(tmp_path)
    assert r.returncode != 0
    assert "needs --scenarios DIR" in r.stdout + r.stderr
