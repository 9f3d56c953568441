"""``cosim bench``: the aggregator, the cross-check between planners, the output forms.

Timings are not asserted here (shared machines are noisy): only that every benchmark
reports rows and targets of the documented shape.
"""

from __future__ import annotations

import json

import pytest

from cosim.bench import _planner_ratio, format_results


def test_planner_ratio_reads_both_benchmarks():
    dec = {"rows": [{"case": f"s{n}", "median_s": 0.002} for n in range(1, 6)] +
                   [{"case": "large", "median_s": 0.3}]}
    comb = {"rows": [{"case": f"thesis s{n}", "formulation": "thesis", "solve_s": 0.010} for n in range(1, 6)] +
                    [{"case": "scaling", "formulation": "improved", "solve_s": 5.0}]}
    r = _planner_ratio(dec, comb)
    assert r["rows"][0]["ratio"] == pytest.approx(0.2)
    assert r["targets"][0]["ok"] is True
    text = format_results([r])
    assert "[ok  ] decoupled / combined planning time on s1-s5: 0.2 (< 0.25)" in text


def test_unknown_benchmark_is_input_error(run_cli):
    code, out, err = run_cli("bench", "--only", "nope")
    assert code == 2 and err.startswith("error: --only: unknown benchmark 'nope'")


@pytest.mark.slow
def test_bench_cli_json_shape(run_cli):
    code, out, err = run_cli("bench", "--only", "decoupled", "--only", "combined", "--quick", "--json")
    assert code == 0, err
    doc = json.loads(out)
    keys = [b["key"] for b in doc["benchmarks"]]
    assert keys == ["decoupled", "combined", "planners"]
    for b in doc["benchmarks"]:
        assert b["rows"] and b["targets"]
        for t in b["targets"]:
            assert {"what", "value", "limit", "ok"} <= set(t)
