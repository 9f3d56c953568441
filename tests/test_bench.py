"""``cosim bench``: the aggregator, the cross-check between planners, the output forms.

Timings are not asserted here (shared machines are noisy): only that every benchmark
reports rows and targets of the documented shape.
"""

from __future__ import annotations

import json
import math
import sys
import types

import pytest

from cosim.bench import format_results
from cosim.bench.planners import summarise


def test_planner_ratio_is_the_ratio_of_the_medians_over_s1_s5():
    rows = [{"case": f"s{n}", "decoupled_s": 0.001 * n, "combined_s": 0.010 * (6 - n),
             "combined_highs_s": 0.009, "ratio": 0.1 * n / (6 - n)} for n in range(1, 6)]
    r = summarise(rows)
    # Medians: decoupled 3 ms, combined 30 ms (not the median of per-scenario ratios, 1.0).
    assert r["rows"][-1]["ratio"] == pytest.approx(0.1)
    # The quarter-of-the-combined target is retired (#18): the ratio is information only.
    assert r["targets"] == []
    text = format_results([r])
    assert "case=median s1-s5" in text and "ratio=0.1" in text and "[ok" not in text and "[MISS" not in text


def test_unknown_benchmark_is_input_error(run_cli):
    code, out, err = run_cli("bench", "--only", "nope")
    assert code == 2 and err.startswith("error: --only: unknown benchmark 'nope'")


def test_a_target_not_reached_is_null_in_json_and_a_dash_in_text(run_cli, monkeypatch):
    # An unsolved case's time is infinite (the improved 30-step row under load): JSON has no
    # infinity, so the CLI once failed with a traceback instead of reporting the MISS.
    fake = types.ModuleType("cosim_fake_bench")
    fake.run = lambda quick=False: {  # type: ignore[attr-defined]
        "name": "fake", "rows": [{"case": "unsolved", "solve_s": math.inf, "times": (1.0, math.nan)}],
        "targets": [{"what": "solved in 1 s", "value": math.inf, "limit": 1.0, "ok": False}]}
    monkeypatch.setitem(sys.modules, "cosim_fake_bench", fake)
    monkeypatch.setitem(__import__("cosim.bench").bench.BENCHMARKS, "fake", "cosim_fake_bench")
    code, out, err = run_cli("bench", "--only", "fake", "--json")
    assert code == 0, err
    (b,) = json.loads(out)["benchmarks"]
    assert b["rows"] == [{"case": "unsolved", "solve_s": None, "times": [1.0, None]}]
    assert b["targets"][0]["value"] is None and b["targets"][0]["ok"] is False
    code, out, err = run_cli("bench", "--only", "fake")
    assert code == 0 and "[MISS] solved in 1 s: - (limit 1)" in out


@pytest.mark.slow
def test_bench_cli_json_shape(run_cli):
    code, out, err = run_cli("bench", "--only", "decoupled", "--only", "combined", "--only", "planners",
                             "--quick", "--json")
    assert code == 0, err
    doc = json.loads(out)
    keys = [b["key"] for b in doc["benchmarks"]]
    assert keys == ["decoupled", "combined", "planners"]
    for b in doc["benchmarks"]:
        assert b["rows"] and (b["targets"] or b["key"] == "planners")
    side = doc["benchmarks"][2]["rows"]
    assert [r["case"] for r in side] == ["s1", "s2", "s3", "s4", "s5", "median s1-s5"]
    for r in side:
        # The combined planner's whole time includes its HiGHS time.
        assert r["combined_s"] >= r["combined_highs_s"] > 0 and r["decoupled_s"] > 0
        for t in b["targets"]:
            assert {"what", "value", "limit", "ok"} <= set(t)


@pytest.mark.slow
def test_guidance_bench_rows_and_target(run_cli):
    code, out, err = run_cli("bench", "--only", "guidance", "--quick", "--json")
    assert code == 0, err
    (b,) = json.loads(out)["benchmarks"]
    assert [r["case"] for r in b["rows"]] == ["fillet 30 deg", "fillet 90 deg", "fillet 180 deg"]
    for r in b["rows"]:
        assert 0 < r["floor_m"] < r["l1_peak_m"]
    assert b["targets"][0]["limit"] == 1.5
