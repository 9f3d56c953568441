"""``cosim compare --variants thesis,improved``: each planner under each variant, checked against
separate ``cosim plan`` and ``cosim fly`` runs of the same scenario and overrides."""

from __future__ import annotations

import dataclasses
import json
import statistics

import pytest

from cosim.compare.variants import VARIANTS, Variant, variant_sets
from cosim.flight.envelope import load_envelope
from cosim.scenario.model import CombinedOptions, DecoupledOptions

PLANNERS = ("decoupled", "combined")


def _settings(name):
    return dict(text.split("=", 1) for text in VARIANTS[name].sets)


def _root():
    from pathlib import Path

    return Path(__file__).resolve().parents[2]


def test_variants_are_the_issues_settings():
    thesis, improved = _settings("thesis"), _settings("improved")
    assert thesis["planner.decoupled.turn_in"] == "false" and improved["planner.decoupled.turn_in"] == "true"
    assert thesis["planner.combined.formulation"] == "thesis"
    assert improved["planner.combined.formulation"] == "improved"
    # Once the loader knows the exact-path roadmap (#16 point 3), the variants must name it.
    if "roadmap" in {f.name for f in dataclasses.fields(DecoupledOptions)}:
        assert thesis["planner.decoupled.roadmap"] == "voronoi"
        assert improved["planner.decoupled.roadmap"] == "visibility"
    # The improved MILP is limited by the aircraft's own envelope (#16 point 2).
    assert dict(VARIANTS["improved"].from_envelope) == {"planner.combined.turn_radius_m": "min_turn_radius_m",
                                                        "planner.combined.vmin_mps": "min_speed_mps"}
    mav85 = load_envelope(_root() / "aircraft" / "mav85")
    resolved = dict(t.split("=", 1) for t in variant_sets("improved", _root() / "aircraft" / "mav85"))
    assert float(resolved["planner.combined.turn_radius_m"]) == mav85.min_turn_radius_m
    assert float(resolved["planner.combined.vmin_mps"]) == mav85.min_speed_mps
    # Every key a variant sets is a scenario key today (a variant never fails validation).
    known = {"decoupled": {f.name for f in dataclasses.fields(DecoupledOptions)},
             "combined": {f.name for f in dataclasses.fields(CombinedOptions)}}
    for name in VARIANTS:
        for key in [*_settings(name), *dict(VARIANTS[name].from_envelope)]:
            top, planner, option = key.split(".")
            assert top == "planner" and option in known[planner], (name, key)


def _fly_json(run_cli, path, planner, sets):
    args = ["fly", path, "--planner", planner, "--json", "--no-record", "--nfz-policy", "fly-through"]
    for s in sets:
        args += ["--set", s]
    code, out, err = run_cli(*args)
    assert code == 0, err
    return json.loads(out)


def _expected(plan, flight):
    """The head-to-head figures recomputed from ``cosim plan`` / ``cosim fly`` JSON, by hand."""
    uavs = list(flight["uavs"].values())
    targets = [t for u in uavs for t in u["targets"].values()]

    def over(key, reduce):
        vals = [u[key] for u in uavs if key in u and u[key] is not None]
        return round(reduce(vals), 6) if vals else None

    out = {
        "cost_m": plan["cost_m"],
        "flown_m": round(sum(u["flown_m"] for u in uavs), 6),
        "xtrack_max_m": max(u["xtrack_max_m"] for u in uavs),
        "nfz_incursions": sum(u["nfz_incursions"] for u in uavs),
        "nfz_depth_max_m": max(u["nfz_depth_max_m"] for u in uavs),
        "threat_time_s": round(sum(u["threat_time_s"] for u in uavs), 6),
        "p_kill_max": max(u["p_kill"] for u in uavs),
        "miss_max_m": max(t["miss_m"] for t in targets),
        "xtrack_capture_max_m": over("xtrack_capture_max_m", max),
        "xtrack_track_max_m": over("xtrack_track_max_m", max),
        "xtrack_track_rms_m": over("xtrack_track_rms_m", max),
        "time_error_max_m": over("time_error_max_m", max),
        "time_error_mean_m": over("time_error_mean_m", statistics.fmean),
        "separation_min_m": flight.get("separation_min_m"),
    }
    errs = [abs(t["arrival_error_s"]) for t in targets if t.get("arrival_error_s") is not None]
    out["arrival_error_max_s"] = round(max(errs), 6) if errs else None
    if any("capture_s" in u for u in uavs):
        caps = [u.get("capture_s") for u in uavs]
        out["capture_s"] = "never" if None in caps else round(max(caps), 6)
    else:
        out["capture_s"] = None
    return out


@pytest.mark.parametrize("scenario", ["s4", pytest.param("s2", marks=pytest.mark.slow)])
def test_figures_match_separate_plan_and_fly_runs(run_cli, repo_root, scenario):
    path = repo_root / "scenarios" / f"{scenario}.yaml"
    extra = ["planner.combined.time_steps=4"]  # the user's --set, applied after each variant's
    args = ["compare", path, "--fly", "--variants", "thesis,improved", "--repeats", "1", "--json"]
    for s in extra:
        args += ["--set", s]
    code, out, err = run_cli(*args)
    assert code == 0, err
    rows = json.loads(out)["rows"]
    assert [(r["variant"], r["planner"]) for r in rows] == [(v, p) for v in ("thesis", "improved") for p in PLANNERS]
    for r in rows:
        sets = list(variant_sets(r["variant"], repo_root / "aircraft" / "mav85")) + extra
        flown = _fly_json(run_cli, path, r["planner"], sets)
        code, plan_out, err = run_cli("plan", path, "--planner", r["planner"], "--json",
                                      *[a for s in sets for a in ("--set", s)])
        assert code == 0, err
        plan = json.loads(plan_out)
        assert plan == {**flown["plan"], "solve_s": plan["solve_s"]}  # the flight flew that plan
        fig = r["figures"]
        assert fig["solve_s"] > 0  # wall clock: not compared
        expected = _expected(plan, flown["flight"])
        assert {k: fig[k] for k in expected} == expected, (r["variant"], r["planner"])
        assert r["flight_status"] == "done"
    by = {(r["variant"], r["planner"]): r["figures"] for r in rows}
    # The variants are different plans: the start turns in from the release course.
    assert by["thesis", "decoupled"]["cost_m"] != by["improved", "decoupled"]["cost_m"]


def test_unreported_metrics_are_a_dash_not_a_number(run_cli, repo_root, tmp_path):
    md = tmp_path / "t.md"
    code, out, err = run_cli("compare", repo_root / "scenarios" / "s4.yaml", "--variants", "thesis,improved",
                             "--repeats", "1", "--markdown", md)
    assert code == 0, err
    lines = [line for line in out.splitlines() if line.strip().startswith("s4")]
    assert len(lines) == 4
    for line in lines:
        cells = line.split()
        assert cells[-2:] == ["not", "flown"]
        assert "—" in cells  # not flown: no flight figure
    text = md.read_text()
    assert "## Thesis versus improved" in text and text.count("| s4 |") == 4
    assert "Table 3: mission cost" not in text


def test_unknown_variant_is_one_line(run_cli, repo_root):
    code, out, err = run_cli("compare", repo_root / "scenarios" / "s4.yaml", "--variants", "thesis,best")
    assert code == 2 and out == ""
    assert err == "error: --variants: unknown variant 'best'; known: thesis, improved\n"


def test_a_variants_bad_key_names_the_variant(run_cli, repo_root, monkeypatch):
    monkeypatch.setitem(VARIANTS, "improved", Variant("planted", ("planner.decoupled.nokey=1",)))
    code, _, err = run_cli("compare", repo_root / "scenarios" / "s4.yaml", "--variants", "improved")
    assert code == 2
    assert err.startswith("error: --variants improved planner.decoupled.nokey: unknown key") and err.count("\n") == 1


def test_tables_use_the_thesis_variant(run_cli, repo_root, monkeypatch):
    """Without --variants, the rows beside Tables 3 and 4 are planned with the thesis's settings,
    whatever the defaults become; --set still applies on top."""
    s4 = repo_root / "scenarios" / "s4.yaml"

    def cost(*args):
        code, out, err = run_cli(*args)
        assert code == 0, err
        doc = json.loads(out)
        return {r["planner"]: r["cost_m"] for r in doc["rows"]} if "rows" in doc else doc["cost_m"]

    thesis_sets = [a for s in VARIANTS["thesis"].sets for a in ("--set", s)]
    tables = cost("compare", s4, "--repeats", "1", "--json")
    assert tables["decoupled"] == pytest.approx(cost("plan", s4, "--planner", "decoupled", "--json", *thesis_sets),
                                                abs=1e-3)
    turned = cost("compare", s4, "--repeats", "1", "--json", "--set", "planner.decoupled.turn_in=true")
    assert turned["decoupled"] != tables["decoupled"]
