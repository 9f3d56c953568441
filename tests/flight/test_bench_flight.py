"""The flight-loop benchmark's report."""

from __future__ import annotations

import pytest

from cosim.bench.flight import MIN_RATIO, run


@pytest.mark.slow
def test_bench_report():
    r = run(quick=True)
    assert r["name"] == "flight loop"
    assert len(r["rows"]) == 3
    assert all(row["steps_per_s"] > 1000 for row in r["rows"])
    (target,) = r["targets"]
    assert target["what"] == "loop/bare steps per second"
    assert target["limit"] == MIN_RATIO
    assert 0.0 < target["value"] <= 1.2
    assert target["ok"] == (target["value"] >= MIN_RATIO)
