"""``--set KEY=VALUE``: dotted scenario overrides on plan, fly, compare and sweep, validated like the file."""

from __future__ import annotations

import json

import pytest
import yaml

from cosim.errors import ScenarioError
from cosim.scenario.overrides import apply_overrides, parse_override


def _plan(run_cli, path, *sets, planner="decoupled"):
    args = ["plan", path, "--planner", planner, "--json"]
    for s in sets:
        args += ["--set", s]
    code, out, err = run_cli(*args)
    assert code == 0, err
    doc = json.loads(out)
    doc.pop("solve_s")
    return doc


def _with(path, tmp_path, edit):
    """A copy of the scenario file with ``edit`` applied to its mapping (the file-side twin of --set)."""
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    edit(data)
    out = tmp_path / path.name  # same stem: same scenario name
    out.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return out


@pytest.mark.parametrize("planner", ["decoupled", "combined"])
def test_set_plans_what_the_same_edit_in_the_file_plans(run_cli, repo_root, tmp_path, planner):
    s4 = repo_root / "scenarios" / "s4.yaml"

    def edit(d):
        d["uavs"][0]["position"] = [21.5, 14]
        d.setdefault("planner", {}).setdefault("decoupled", {})["turn_in"] = True
        d["planner"].setdefault("combined", {})["time_steps"] = 4

    sets = ("uavs[0].position=[21.5, 14]", "planner.decoupled.turn_in=true", "planner.combined.time_steps=4")
    overridden = _plan(run_cli, s4, *sets, planner=planner)
    assert overridden == _plan(run_cli, _with(s4, tmp_path, edit), planner=planner)
    assert overridden != _plan(run_cli, s4, planner=planner)
    assert next(iter(overridden["uavs"].values()))["waypoints"][0] == [21.5, 14.0]


def test_later_set_wins_and_scalars_are_yaml(run_cli, repo_root):
    s4 = repo_root / "scenarios" / "s4.yaml"
    assert (_plan(run_cli, s4, "uavs[0].position=[1,2]", "uavs[0].position=[21.5, 14]")
            == _plan(run_cli, s4, "uavs[0].position=[21.5, 14]"))
    named = _plan(run_cli, s4, "name=renamed", "altitude_m=60")
    assert named["scenario"] == "renamed"


@pytest.mark.parametrize("sets, line", [
    (["planner.decoupled.foo=1"],
     "error: --set planner.decoupled.foo: unknown key; expected one of: "),
    (["planner.decoupled.turn_inn=true"],
     "error: --set planner.decoupled.turn_inn: unknown key (did you mean 'turn_in'?)"),
    (["planner.decoupled.turn_in=maybe"],
     "error: --set planner.decoupled.turn_in: must be true or false, got the string 'maybe'"),
    (["altitude_m=-5"], "error: --set altitude_m: must be positive, got -5"),
    # A value is read by the scenario's strict loader too: a repeated key is not dropped.
    (["planner.decoupled={inflate: 1.1, inflate: 1.2}"],
     "error: --set planner.decoupled: value '{inflate: 1.1, inflate: 1.2}' is not valid YAML"),
    (["uavs[0].position=[1,2,3]"], "error: --set uavs[0].position: must have 2 numbers, got 3"),
    (["uavs[0].position=[19,19]"], "error: --set uavs[0].position: inside no-fly zone nfz1"),
    (["uavs[1].id=uav1"], "error: --set uavs[1].id: duplicate id 'uav1' (already used in uavs[0])"),
    (["uavs[7].position=[1,2]"], "error: --set uavs[7]: index 7 is past the end of uavs (2 items; [2] appends one)"),
    (["uavs[2].position=[1,2]"], "error: --set uavs[2].id: missing required key"),
    (["altitude_m.x=1"], "error: --set altitude_m.x: altitude_m is int 50, not a mapping"),
    (["battlefield[2]=-5"],
     "error: --set battlefield: must be [xmin, ymin, xmax, ymax] with xmax > xmin and ymax > ymin"),
    (["origin.lat_deg=10", "origin={lat_deg: 10}"], "error: --set origin.lon_deg: missing required key"),
    (["uavs[0].velocity={a: 1"], "error: --set uavs[0].velocity: value '{a: 1' is not valid YAML"),
    (["foo..bar=1"], "error: --set: 'foo..bar=1': KEY must be dotted scenario keys with [N] list indices"),
    (["turn_in"], "error: --set: 'turn_in': must be KEY=VALUE"),
])
def test_bad_set_is_one_line_naming_the_flag(run_cli, repo_root, sets, line):
    args = ["plan", repo_root / "scenarios" / "s4.yaml", "--planner", "decoupled"]
    for s in sets:
        args += ["--set", s]
    code, out, err = run_cli(*args)
    assert code == 2 and out == ""
    assert err.startswith(line) and err.count("\n") == 1, err
    assert "Traceback" not in err


def test_file_errors_still_name_the_file(run_cli, repo_root, tmp_path):
    bad = _with(repo_root / "scenarios" / "s4.yaml", tmp_path, lambda d: d.update(altitude_m="high"))
    code, _, err = run_cli("plan", bad, "--planner", "decoupled", "--set", "uavs[0].position=[21.5, 14]")
    assert code == 2 and err == f"error: {bad}: altitude_m: must be a number, got the string 'high'\n"


@pytest.mark.parametrize("command", [
    ["plan", "--planner", "decoupled"],
    ["fly", "--planner", "decoupled", "--no-record"],
    ["compare"],
    ["compare", "--variants", "thesis,improved", "--fly"],
    ["sweep", "--runs", "2"],
])
def test_every_subcommand_validates_set_before_any_work(run_cli, repo_root, tmp_path, monkeypatch, command):
    monkeypatch.chdir(tmp_path)  # a sweep would write logs/ here
    code, out, err = run_cli(command[0], repo_root / "scenarios" / "s4.yaml", *command[1:],
                             "--set", "planner.decoupled.foo=1")
    assert code == 2 and out == ""
    assert err.startswith("error: --set planner.decoupled.foo: unknown key") and err.count("\n") == 1, err
    assert not (tmp_path / "logs").exists()


def test_fly_records_the_scenario_as_flown(run_cli, repo_root, tmp_path):
    from cosim.record.reader import read_log
    from cosim.scenario.load import parse_scenario

    code, out, err = run_cli("fly", repo_root / "scenarios" / "s4.yaml", "--planner", "decoupled", "--json",
                             "--out", tmp_path, "--set", "uavs[0].position=[21.5, 14]")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["plan"]["uavs"]["uav1"]["waypoints"][0] == [21.5, 14.0]
    log = read_log(doc["mcap"])
    assert "--set uavs[0].position=[21.5, 14]" in log.scenario_text
    stored = parse_scenario(log.scenario_text, source="stored", base_dir=repo_root / "scenarios")
    assert stored.uavs[0].position_m == (21.5, 14.0) and stored.name == "s4"


def test_sweep_carries_overrides_to_workers(run_cli, repo_root, tmp_path):
    s4 = repo_root / "scenarios" / "s4.yaml"
    moved = "uavs[0].position=[21.5, 14]"
    out = tmp_path / "sweep.jsonl"
    code, _, err = run_cli("sweep", s4, "--runs", "2", "--workers", "2", "--out", out, "--json", "--set", moved)
    assert code == 0, err
    rows = [json.loads(line) for line in out.read_text().splitlines()]
    assert len(rows) == 2
    planned = _plan(run_cli, s4, moved)["cost_m"]
    assert planned != _plan(run_cli, s4)["cost_m"]
    for row in rows:
        assert row["overrides"] == [moved]
        assert row["outcome"] == "flown" and row["cost_m"] == pytest.approx(planned, abs=1e-3)
    # A sweep is resumed only with the overrides it was run with.
    code, _, err = run_cli("sweep", s4, "--runs", "3", "--out", out, "--resume", "--json")
    assert code == 2 and "another seed, planner or --set" in err


def test_apply_overrides_copies_creates_and_appends():
    data = {"uavs": [{"id": "a"}], "nfz": None}
    out, written = apply_overrides(data, [parse_override("planner.decoupled.turn_in=true"),
                                          parse_override("uavs[1]={id: b}"),
                                          parse_override("nfz[0].id=z"),
                                          parse_override("uavs[0].id=c")])
    assert data == {"uavs": [{"id": "a"}], "nfz": None}  # the input is not changed
    assert out == {"uavs": [{"id": "c"}, {"id": "b"}], "nfz": [{"id": "z"}],
                   "planner": {"decoupled": {"turn_in": True}}}
    # Each override owns the shallowest part it created.
    assert [w.path for w in written] == [("planner",), ("uavs", 1), ("nfz",), ("uavs", 0, "id")]


def test_parse_override_values_are_yaml():
    assert parse_override("a.b=visibility").value == "visibility"
    assert parse_override("a=60").value == 60 and parse_override("a=6.5").value == 6.5
    assert parse_override("a=[1, 2]").value == [1, 2] and parse_override("a=off").value is False
    assert parse_override("a=").value is None and parse_override("a='x=y'").value == "x=y"
    assert parse_override("uavs[0].position=[1,2]").path == ("uavs", 0, "position")
    for bad in ("=1", "a.=1", "[0]=1", "a[x]=1", "a b=1"):
        with pytest.raises(ScenarioError):
            parse_override(bad)
