"""Fixtures of the flight-model tests: the aircraft folders of the repository."""

from __future__ import annotations

from pathlib import Path

import pytest
from flight_helpers import AIRCRAFT, AIRCRAFT_DIR  # the test folder is on sys.path


@pytest.fixture(params=AIRCRAFT)
def aircraft_dir(request) -> Path:
    return AIRCRAFT_DIR / request.param


@pytest.fixture
def mav85_dir() -> Path:
    return AIRCRAFT_DIR / "mav85"


@pytest.fixture
def zagi_dir() -> Path:
    return AIRCRAFT_DIR / "zagi"
