"""``--plot`` without matplotlib (the ``plot`` extra, not installed by ``pip install cosim``): one
line and exit 2 before any work, not exit 1 after a whole flight or comparison."""

from __future__ import annotations

import sys

import pytest


@pytest.mark.parametrize("command", ["plan", "fly", "compare"])
def test_plot_without_matplotlib_is_refused_first(run_cli, repo_root, tmp_path, monkeypatch, command):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # as if not installed
    target = tmp_path / ("figs" if command == "compare" else "x.png")
    extra = {"plan": ["--planner", "decoupled"], "fly": ["--planner", "decoupled", "--out", tmp_path / "logs"],
             "compare": ["--repeats", "1"]}[command]
    code, out, err = run_cli(command, repo_root / "scenarios" / "s4.yaml", *extra, "--plot", target, "--json")
    assert code == 2 and out == ""
    assert err == "error: --plot: needs matplotlib: pip install 'cosim[plot]'\n"
    assert list(tmp_path.iterdir()) == []  # no plot, no log folder: nothing was run
