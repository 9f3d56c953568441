"""The recorder benchmark runs and reports what it says it measures."""

from __future__ import annotations

import pytest

from cosim.bench.record import N_UAVS, POSE_RATE_HZ, RUN_S, run


def test_bench_reports_rows_and_targets() -> None:
    result = run(quick=True)
    assert result["name"] == "recorder"
    row, writers = result["rows"]
    steps = int(RUN_S * POSE_RATE_HZ)
    # Per step: one /tf, and a fix and a state per UAV; plus scenes and their /map, plans, events, /uavs.
    assert row["messages"] == steps * (1 + 2 * N_UAVS) + 2 * 12 + 2 + 24 + 1
    assert 0 < row["mb"] < row["mb_uncompressed"]
    assert row["record_s"] > row["null_s"] > 0 and row["messages_per_s"] > 0
    assert row["bytes_per_pose"] == pytest.approx(row["mb"] * 1e6 / (steps * N_UAVS), rel=2e-3)
    assert writers["messages"] == steps * (1 + 2 * N_UAVS)  # the same pose messages, both writers
    assert writers["sdk_s"] > 0 and writers["python_s"] > 0
    assert [t["what"] for t in result["targets"]] == [
        "writer time, Foxglove SDK / pure-Python mcap (same messages)",
        "log size, zstd / uncompressed chunks (same run)"]
    for t in result["targets"]:
        assert t["ok"] == (t["value"] < t["limit"])
    assert result["targets"][0]["value"] == pytest.approx(writers["sdk_s"] / writers["python_s"], rel=0.01)
