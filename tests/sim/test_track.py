"""The track recorder: states and commands in, the columns of COLUMNS out."""

from __future__ import annotations

import numpy as np
import pytest

from cosim.flight.vehicle import AircraftState
from cosim.sim.track import COLUMNS, TrackRecorder


def _state(k: int) -> AircraftState:
    # Every field a different value, so that a column cut from the wrong field shows.
    return AircraftState(*(100.0 * k + j for j in range(len(AircraftState._fields))))


def test_a_frozen_track_holds_each_state_field_and_command_in_its_column():
    rec = TrackRecorder()
    for k in range(3):
        rec.append(_state(k), course_cmd_rad=0.5 + k, xtrack_m=-1.0 - k)
    assert len(rec) == 3
    tr = rec.freeze()
    assert tr.data.shape == (3, len(COLUMNS)) and not tr.data.flags.writeable
    for k in range(3):
        st = _state(k)
        for name in COLUMNS:
            want = {"course_cmd_rad": 0.5 + k, "xtrack_m": -1.0 - k}.get(name)
            assert tr.column(name)[k] == (getattr(st, name) if want is None else want), name
    np.testing.assert_array_equal(tr.xy_m, [[1.0, 2.0], [101.0, 102.0], [201.0, 202.0]])


def test_an_empty_track_has_no_rows_and_every_column():
    tr = TrackRecorder().freeze()
    assert tr.data.shape == (0, len(COLUMNS)) and len(tr) == 0


def test_append_takes_only_its_keywords():
    with pytest.raises(TypeError):
        TrackRecorder().append(_state(0), course_cmd_rad=0.0, xtrack=0.0)  # type: ignore[call-arg]


def test_the_roll_rate_is_the_banks_change_over_the_last_two_samples():
    rec = TrackRecorder()
    assert rec.roll_rate_rps() == 0.0
    first = _state(0)._replace(t_s=1.0, bank_rad=0.2)
    rec.append(first, 0.0, 0.0)
    assert rec.roll_rate_rps() == 0.0  # one sample: no rate
    rec.append(first._replace(t_s=1.025, bank_rad=0.15), 0.0, 0.0)
    assert rec.roll_rate_rps() == pytest.approx(-2.0)
    rec.append(first._replace(t_s=1.05, bank_rad=0.2), 0.0, 0.0)
    assert rec.roll_rate_rps() == pytest.approx(2.0)
