"""#18 point 6: MCAP times are the literal epoch 2026-01-01T00:00:00Z + simulated time."""

from __future__ import annotations

import datetime as dt
from pathlib import Path

from cosim.record import Recorder, iter_messages, read_log, topics

from .conftest import SCENARIO_YAML, record_run

EPOCH = dt.datetime(2026, 1, 1, 0, 0, 0, tzinfo=dt.timezone.utc)


def _times(path: Path) -> list[tuple[str, int]]:
    return [(m.topic, m.log_time_ns) for m in iter_messages(path)]


def test_log_times_start_at_the_literal_epoch_and_two_runs_agree(tmp_path: Path, scenario) -> None:
    paths = [tmp_path / "a.mcap", tmp_path / "b.mcap"]
    for p in paths:
        with Recorder(p, scenario=scenario, scenario_text=SCENARIO_YAML) as rec:
            record_run(rec, scenario)
    log = read_log(paths[0])
    assert log.start_ns == int(EPOCH.timestamp()) * 1_000_000_000 == 1_767_225_600_000_000_000
    assert dt.datetime.fromtimestamp(log.start_ns / 1e9, tz=dt.timezone.utc).isoformat() == "2026-01-01T00:00:00+00:00"
    assert log.metadata[topics.META_RUN]["time_origin"] == "2026-01-01T00:00:00Z"
    assert _times(paths[0]) == _times(paths[1])  # wall clock never enters a log time
