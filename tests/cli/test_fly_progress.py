"""The progress line: given by the loop once a flight has run a while, shown at a terminal only."""

from __future__ import annotations

import pytest

import cosim.sim.loop as loop
from cosim.cli import _common
from cosim.record.null import NullRecorder
from cosim.scenario import load_scenario
from cosim.sim.loop import CoSimulation


def test_the_loop_reports_progress_after_its_wall_time(monkeypatch, scenarios_dir):
    monkeypatch.setattr(loop, "PROGRESS_AFTER_S", 0.0)
    monkeypatch.setattr(loop, "PROGRESS_EVERY_S", 0.0)
    lines: list[str] = []
    sim = CoSimulation(load_scenario(scenarios_dir / "s2.yaml"), "decoupled", recorder=NullRecorder(),
                       on_progress=lines.append)
    sim.run()
    ticks = sim._ticks
    assert len(lines) == ticks // loop.PROGRESS_TICKS
    assert lines[0].startswith("t = ") and "of 2 UAVs flying" in lines[0]
    first = float(lines[0].split()[2])
    last = float(lines[-1].split()[2])
    assert 0.0 < first <= last <= sim.t_s


def test_a_short_flight_reports_no_progress(scenarios_dir):
    lines: list[str] = []
    CoSimulation(load_scenario(scenarios_dir / "s2.yaml"), "decoupled", recorder=NullRecorder(),
                 on_progress=lines.append).run()
    assert lines == []  # 2.4 simulated seconds take well under PROGRESS_AFTER_S


@pytest.mark.parametrize("tty, as_json, shown", [(True, False, True), (False, False, False), (True, True, False)])
def test_the_command_shows_progress_only_at_a_terminal_without_json(monkeypatch, run_cli, scenarios_dir,
                                                                       tty, as_json, shown):
    monkeypatch.setattr(loop, "PROGRESS_AFTER_S", 0.0)
    monkeypatch.setattr(_common.ProgressLine, "wanted", staticmethod(lambda: tty))
    code, out, err = run_cli("fly", scenarios_dir / "s2.yaml", "--planner", "decoupled", "--no-record",
                             *(["--json"] if as_json else []))
    assert code == 0
    assert ("UAVs flying" in err) is shown
    if shown:
        assert "\r" in err and "\x1b[K\n" in err  # rewritten in place, then ended
        assert "UAVs flying" not in out
