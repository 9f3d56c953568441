"""``cosim compare``: the thesis's Tables 3 and 4 for both planners, reproduced and flown."""

from __future__ import annotations

import json

import pytest

from cosim.compare.thesis import TABLE3_COST_M, TABLE4_TIME_S

SCEN = [f"s{n}" for n in range(1, 6)]


@pytest.fixture(scope="module")
def table(request):
    """The comparison's JSON for s1-s5 (the CLI path is exercised by the --fly test below)."""
    from cosim.compare import compare_scenarios
    from cosim.compare.report import to_json

    repo = request.config.rootpath
    return json.loads(json.dumps(to_json(compare_scenarios(
        [repo / "scenarios" / f"{s}.yaml" for s in SCEN], repeats=2)), allow_nan=False))


def rows(doc, planner):
    return {r["scenario"]: r for r in doc["rows"] if r["planner"] == planner}


def test_both_tables_for_both_planners(table):
    for planner in ("decoupled", "combined"):
        r = rows(table, planner)
        assert sorted(r) == SCEN
        for s, row in r.items():
            assert row["status"] == "optimal"
            k = 0 if planner == "decoupled" else 1
            assert row["thesis_cost_m"] == TABLE3_COST_M[s][k]
            assert row["thesis_time_s"] == TABLE4_TIME_S[s][k]
            assert row["cost_diff_m"] == pytest.approx(row["cost_m"] - row["thesis_cost_m"], abs=1e-3)
            assert row["solve_s"] > 0


def test_partial_column_reproduced(table):
    for s, row in rows(table, "decoupled").items():
        assert abs(row["cost_m"] - row["thesis_cost_m"]) <= 1.5, s
        assert row["reproduced"] is True
    assert rows(table, "decoupled")["s4"]["cost_m"] == pytest.approx(30.6, abs=0.3)


def test_combined_costs_are_a_range_of_equal_optima(table):
    for s, row in rows(table, "combined").items():
        lo, hi = row["cost_range_m"]
        assert lo <= row["cost_m"] + 1e-6 and row["cost_m"] <= hi + 1e-6, s
        assert hi > lo, s  # the objective fixes times, not lengths
    assert rows(table, "combined")["s4"]["objective"] == pytest.approx(2.004)
    assert any("equally optimal" in n for n in table["notes"])


def test_decoupled_is_faster_than_combined_here_not_in_the_thesis(table):
    d, c = rows(table, "decoupled"), rows(table, "combined")
    for s in SCEN:
        assert d[s]["thesis_time_s"] > c[s]["thesis_time_s"]


@pytest.mark.slow
def test_compare_fly_markdown_and_plots(run_cli, repo_root, tmp_path):
    md, plots = tmp_path / "report.md", tmp_path / "figs"
    code, out, err = run_cli("compare", repo_root / "scenarios" / "s4.yaml", "--fly", "--repeats", "1",
                             "--markdown", md, "--plot", plots)
    assert code == 0, err
    assert "Table 3: mission cost (m)" in out and "Table 4: planning time (s)" in out
    assert "Flown (JSBSim)" in out
    text = md.read_text()
    assert text.startswith("# cosim comparison") and "| s4 |" in text
    assert (plots / "s4.png").stat().st_size > 20_000 and (plots / "summary.png").stat().st_size > 10_000
    code, out, _ = run_cli("compare", repo_root / "scenarios" / "s4.yaml", "--fly", "--repeats", "1", "--json")
    doc = json.loads(out)
    for r in doc["rows"]:
        fl = r["flown"]
        assert set(fl) >= {"flown_m", "xtrack_max_m", "xtrack_mean_m", "nfz_incursions", "threat_time_s",
                           "complete_s", "statuses"}
        assert fl["flown_m"] > 0 and fl["complete_s"] > 0
