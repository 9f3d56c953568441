"""Shared fixtures for the cosim test suite."""

from __future__ import annotations

from pathlib import Path

import pytest

from cosim.scenario.aircraft_path import REPO_ROOT

SCENARIOS_DIR = REPO_ROOT / "scenarios"


@pytest.fixture
def repo_root() -> Path:
    return REPO_ROOT


@pytest.fixture
def scenarios_dir() -> Path:
    return SCENARIOS_DIR


@pytest.fixture
def run_cli(capsys):
    """Run ``cosim`` in-process: returns (exit code, stdout, stderr)."""
    from cosim.cli.main import main

    def _run(*argv: str) -> tuple[int, str, str]:
        code = main([str(a) for a in argv])
        out = capsys.readouterr()
        return code, out.out, out.err

    return _run
