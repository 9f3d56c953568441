"""Fixtures for the decoupled planner's tests."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from cosim.scenario import load_scenario, parse_scenario
from cosim.scenario.aircraft_path import REPO_ROOT
from cosim.scenario.model import Scenario

SCENARIOS = REPO_ROOT / "scenarios"


def thesis_start(sc: Scenario) -> Scenario:
    """``sc`` with the thesis's start (``turn_in: false``: the path starts along its first leg)."""
    opts = dataclasses.replace(sc.planner.decoupled, turn_in=False)
    return dataclasses.replace(sc, planner=dataclasses.replace(sc.planner, decoupled=opts))


@pytest.fixture(scope="session")
def thesis() -> dict[str, Scenario]:
    """s1-s5 as the thesis planned them (``turn_in: false``)."""
    return {n: thesis_start(load_scenario(SCENARIOS / f"{n}.yaml")) for n in ("s1", "s2", "s3", "s4", "s5")}


@pytest.fixture
def parse():
    """Parse scenario YAML text as if it were a file in scenarios/ (for the aircraft)."""

    def _parse(text: str) -> Scenario:
        return parse_scenario(text, source="test.yaml", base_dir=Path(SCENARIOS).resolve())

    return _parse
