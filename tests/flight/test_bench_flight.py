"""The flight-loop benchmark's report: the whole loop against bare JSBSim, per fleet size."""

from __future__ import annotations

import pytest

from cosim.bench.flight import FLEETS, MIN_RATIO, run


@pytest.mark.slow
def test_bench_report():
    r = run(quick=True)
    assert r["name"] == "flight loop"
    fleets = [row for row in r["rows"] if row["case"].startswith("whole loop")]
    assert [row["case"] for row in fleets] == [f"whole loop of cosim fly --no-record, {n} UAV" for n in FLEETS]
    for row in fleets:
        assert row["steps_per_cpu_s"] > 1000 and row["bare_steps_per_cpu_s"] > row["steps_per_cpu_s"] / 1.2
        assert 0.0 < row["ratio"] <= 1.2 and 0.0 < row["wall_ratio"]
        # The Python share per UAV and tick is the two rates' difference over a tick's steps.
        per_step_s = 1.0 / row["steps_per_cpu_s"] - 1.0 / row["bare_steps_per_cpu_s"]
        assert row["python_us_per_uav_tick"] == pytest.approx(1e6 * row["steps_per_tick"] * per_step_s, abs=0.2)
    assert len(r["rows"]) == len(FLEETS) + 2
    assert [t["what"] for t in r["targets"]] == [
        f"whole loop / bare JSBSim steps per second, {n} UAV" for n in FLEETS]
    for t, row in zip(r["targets"], fleets, strict=True):
        assert t["limit"] == MIN_RATIO == 0.6
        assert round(t["value"], 3) == row["ratio"]
        assert t["ok"] == (t["value"] >= MIN_RATIO)
