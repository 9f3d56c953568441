"""Every bad scenario input exits 2 with one ``error:`` line naming the file and the field."""

from __future__ import annotations

import copy
import math
from pathlib import Path

import pytest
import yaml

from cosim.errors import ScenarioError
from cosim.scenario import CircleZone, PolygonZone, load_scenario, parse_scenario

BASE = {
    "name": "t",
    "battlefield": [0, 0, 50, 50],
    "altitude_m": 50,
    "aircraft": "mav85",
    "uavs": [
        {"id": "uav1", "position": [20.5, 15], "velocity": [13.41, 0]},
        {"id": "uav2", "position": [15, 20.5], "velocity": [0, 13.41]},
    ],
    "targets": [{"id": "targ1", "position": [30, 27]}, {"id": "targ2", "position": [27, 30]}],
    "nfz": [{"id": "nfz1", "center": [19, 19], "radius_m": 3},
            {"id": "ridge", "polygon": [[40, 5], [45, 5], [45, 20]]}],
    "threats": [{"id": "thr1", "position": [55, 55], "range_m": 4, "pok": 0.0}],
}


def mutate(path: str, value, base=BASE) -> dict:
    """Copy of ``base`` with the dotted ``path`` set to ``value`` (``...`` deletes it)."""
    data = copy.deepcopy(base)
    keys = path.split(".")
    obj = data
    for k in keys[:-1]:
        obj = obj[int(k)] if isinstance(obj, list) else obj[k]
    last = keys[-1]
    if isinstance(obj, list):
        obj[int(last)] = value
    elif value is ...:
        del obj[last]
    else:
        obj[last] = value
    return data


# (case id, scenario text or data, field expected in the message, words expected)
CASES = [
    ("empty", "", "", "empty"),
    ("whitespace", "   \n\n", "", "empty"),
    ("not-yaml", "battlefield: [0, 0\nuavs: {", "", "not valid YAML"),
    ("not-mapping", "- 1\n- 2\n", "", "must be a mapping"),
    ("scalar", "42\n", "", "must be a mapping"),
    ("unknown-top", mutate("battlefeild", [0, 0, 1, 1]), "battlefeild", "did you mean 'battlefield'"),
    ("unknown-uav-key", mutate("uavs.0.posiiton", [1, 1]), "uavs[0].posiiton", "did you mean 'position'"),
    ("unknown-planner-key", mutate("planner", {"decoupled": {"min_turn_radius": 6.5}}),
     "planner.decoupled.min_turn_radius", "did you mean 'min_turn_radius_m'"),
    ("unknown-combined-key", mutate("planner", {"combined": {"timesteps": 3}}),
     "planner.combined.timesteps", "unknown key"),
    ("unknown-planner", mutate("planner", {"milp": {}}), "planner.milp", "unknown key"),
    ("missing-battlefield", mutate("battlefield", ...), "battlefield", "missing"),
    ("missing-uavs", mutate("uavs", ...), "uavs", "missing"),
    ("missing-targets", mutate("targets", ...), "targets", "missing"),
    ("missing-altitude", mutate("altitude_m", ...), "altitude_m", "missing"),
    ("missing-aircraft", mutate("aircraft", ...), "aircraft", "missing"),
    ("empty-uavs", mutate("uavs", []), "uavs", "must not be empty"),
    ("uavs-not-list", mutate("uavs", {"id": "u"}), "uavs", "must be a list"),
    ("uav-missing-velocity", mutate("uavs.0", {"id": "uav1", "position": [1, 1]}), "uavs[0].velocity", "missing"),
    ("position-wrong-type", mutate("uavs.1.position", "here"), "uavs[1].position", "list of 2 numbers"),
    ("position-wrong-length", mutate("uavs.1.position", [1, 2, 3]), "uavs[1].position", "must have 2 numbers"),
    ("position-string-item", mutate("targets.0.position", [1, "a"]), "targets[0].position[1]", "must be a number"),
    ("position-bool", mutate("targets.0.position", [True, 3]), "targets[0].position[0]", "must be a number"),
    ("battlefield-length", mutate("battlefield", [0, 0, 50]), "battlefield", "must have 4 numbers"),
    ("battlefield-inverted", mutate("battlefield", [50, 0, 0, 50]), "battlefield", "xmax > xmin"),
    ("nan", mutate("battlefield", [0, 0, float("nan"), 50]), "battlefield[2]", "must be finite"),
    ("inf", mutate("altitude_m", float("inf")), "altitude_m", "must be finite"),
    ("nan-velocity", mutate("uavs.0.velocity", [float("nan"), 1]), "uavs[0].velocity[0]", "must be finite"),
    ("zero-altitude", mutate("altitude_m", 0), "altitude_m", "must be positive"),
    ("negative-altitude", mutate("altitude_m", -5), "altitude_m", "must be positive"),
    ("zero-radius", mutate("nfz.0.radius_m", 0), "nfz[0].radius_m", "must be positive"),
    ("negative-radius", mutate("nfz.0.radius_m", -3), "nfz[0].radius_m", "must be positive"),
    ("zero-range", mutate("threats.0.range_m", 0), "threats[0].range_m", "must be positive"),
    ("pok-above-one", mutate("threats.0.pok", 1.5), "threats[0].pok", "at most 1"),
    ("pok-negative", mutate("threats.0.pok", -0.1), "threats[0].pok", "at least 0"),
    ("threat-no-range", mutate("threats.0", {"id": "t", "position": [55, 55], "pok": 0.1}),
     "threats[0].range_m", "missing"),
    ("threat-unknown-type", mutate("threats.0", {"id": "t", "position": [55, 55], "type": "SA-77"}),
     "threats[0].type", "did you mean"),
    ("degenerate-polygon", mutate("nfz.1.polygon", [[40, 5], [45, 5], [50, 5]]), "nfz[1].polygon", "degenerate"),
    ("two-vertex-polygon", mutate("nfz.1.polygon", [[40, 5], [45, 5]]), "nfz[1].polygon", "at least 3"),
    ("self-intersecting", mutate("nfz.1.polygon", [[40, 5], [45, 10], [45, 5], [40, 10]]), "nfz[1].polygon",
     "not a simple polygon"),
    ("zone-both-shapes",
     mutate("nfz.0", {"id": "z", "center": [5, 5], "radius_m": 1, "polygon": [[0, 0], [1, 0], [1, 1]]}),
     "nfz[0]", "not both"),
    ("zone-no-shape", mutate("nfz.0", {"id": "z"}), "nfz[0].center", "missing"),
    ("duplicate-uav-id", mutate("uavs.1.id", "uav1"), "uavs[1].id", "duplicate id 'uav1'"),
    ("duplicate-across-groups", mutate("targets.0.id", "nfz1"), "targets[0].id", "duplicate id 'nfz1'"),
    ("uav-in-nfz", mutate("uavs.1.position", [19.5, 19]), "uavs[1].position", "inside no-fly zone nfz1"),
    ("target-in-polygon-nfz", mutate("targets.0.position", [44, 8]), "targets[0].position",
     "inside no-fly zone ridge"),
    ("uav-outside-field", mutate("uavs.0.position", [60, 10]), "uavs[0].position", "outside the battlefield"),
    ("target-outside-field", mutate("targets.1.position", [27, -1]), "targets[1].position", "outside the battlefield"),
    ("zero-speed", mutate("uavs.0.velocity", [0, 0]), "uavs[0].velocity", "must not be zero"),
    ("no-aircraft-folder", mutate("aircraft", "nosuchplane"), "aircraft", "no aircraft folder 'nosuchplane'"),
    ("aircraft-path-escape", mutate("aircraft", "../mav85"), "aircraft", "no aircraft folder"),
    ("option-wrong-type", mutate("planner", {"combined": {"time_steps": 2.5}}), "planner.combined.time_steps",
     "must be an integer"),
    ("option-bad-choice", mutate("planner", {"combined": {"formulation": "fancy"}}), "planner.combined.formulation",
     "must be one of thesis, improved"),
    ("option-negative", mutate("planner", {"decoupled": {"min_turn_radius_m": -1}}),
     "planner.decoupled.min_turn_radius_m", "must not be negative"),
    ("option-deflate", mutate("planner", {"decoupled": {"inflate": 0.9}}), "planner.decoupled.inflate",
     "at least 1"),
    ("id-wrong-type", mutate("uavs.0.id", [1]), "uavs[0].id", "must be a string"),
    ("value-negative", mutate("targets.0.value", -1), "targets[0].value", "must not be negative"),
    ("mission-unknown-key", mutate("mission", {"dynamc": True}), "mission.dynamc", "did you mean 'dynamic'"),
    ("mission-probability", mutate("mission", {"p_misidentify": 1.2}), "mission.p_misidentify", "at most 1"),
    ("mission-choice", mutate("mission", {"threats_fire": "twice"}), "mission.threats_fire", "must be one of"),
    ("mission-radius", mutate("mission", {"sensor_radius_m": 0}), "mission.sensor_radius_m", "must be positive"),
    ("mission-turn-in", mutate("mission", {"replan_turn_in": "yes"}), "mission.replan_turn_in",
     "must be true or false"),
    ("target-state", mutate("targets.0.state", "destroyed"), "targets[0].state", "must be one of"),
    ("appears-negative", mutate("targets.0.appears_s", -2), "targets[0].appears_s", "must not be negative"),
    # Ids and names that could escape a folder, forge an output line or break a topic name.
    ("id-slash", mutate("uavs.0.id", "a/b"), "uavs[0].id", "has the character '/'"),
    ("id-dotdot", mutate("nfz.0.id", ".."), "nfz[0].id", "starts with '.'"),
    ("id-newline", mutate("targets.0.id", "t1\nerror: forged"), "targets[0].id", "has the character '\\n'"),
    ("id-nul", mutate("threats.0.id", "th\0r"), "threats[0].id", "has the character '\\x00'"),
    ("id-space", mutate("uavs.1.id", "uav 2"), "uavs[1].id", "has the character ' '"),
    ("id-dash-first", mutate("uavs.1.id", "-uav2"), "uavs[1].id", "starts with '-'"),
    ("id-too-long", mutate("uavs.0.id", "u" * 65), "uavs[0].id", "65 characters long"),
    ("name-traversal", mutate("name", "../../outside"), "name", "has the character '/'"),
    ("name-absolute", mutate("name", "/tmp/evil"), "name", "has the character '/'"),
    ("name-300-chars", mutate("name", "n" * 300), "name", "300 characters long"),
    ("name-nul", mutate("name", "s\0"), "name", "has the character '\\x00'"),
    ("name-hidden", mutate("name", ".hidden"), "name", "starts with '.'"),
    # Strict YAML: a repeated key is an error naming it and both lines, at any depth.
    ("duplicate-top-key", "name: t\nuavs: []\nbattlefield: [0, 0, 1, 1]\nuavs: []\n", "uavs",
     "duplicate key (lines 2 and 4)"),
    ("duplicate-nested-key", yaml.safe_dump(BASE, sort_keys=False).replace("radius_m: 3", "radius_m: 3\n  radius_m: 4"),
     "radius_m", "duplicate key (lines"),
    # Counts and physical bounds.
    ("too-many-targets", mutate("targets", [{"id": f"t{i}", "position": [1, 1]} for i in range(1001)]),
     "targets", "has 1001 entries; at most 1000"),
    ("too-many-vertices", mutate("nfz.1.polygon", [[40 + i / 1000, 5 + (i % 2)] for i in range(1001)]),
     "nfz[1].polygon", "has 1001 entries; at most 1000"),
    ("altitude-100-km", mutate("altitude_m", 100_000), "altitude_m", "at most 5000"),
]


def _write(tmp_path: Path, content) -> Path:
    f = tmp_path / "bad.yaml"
    f.write_text(content if isinstance(content, str) else yaml.safe_dump(content, sort_keys=False))
    return f


@pytest.mark.parametrize("content,field,words", [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_scenario_exits_2_naming_file_and_field(tmp_path, run_cli, content, field, words):
    f = _write(tmp_path, content)
    code, out, err = run_cli("plan", f, "--planner", "decoupled")
    assert code == 2
    assert out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    prefix = f"error: {f}: {field}: " if field else f"error: {f}: "
    assert lines[0].startswith(prefix), lines[0]
    assert words in lines[0]


def test_missing_file_exits_2(run_cli, tmp_path):
    code, _, err = run_cli("plan", tmp_path / "nope.yaml", "--planner", "combined")
    assert code == 2 and err.strip() == f"error: {tmp_path / 'nope.yaml'}: no such file"


def test_directory_exits_2(run_cli, tmp_path):
    code, _, err = run_cli("plan", tmp_path, "--planner", "combined")
    assert code == 2 and "is a directory" in err


def test_bad_flag_exits_2_one_line(run_cli, scenarios_dir):
    code, out, err = run_cli("plan", scenarios_dir / "s4.yaml", "--planner", "milp")
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and err.startswith("error: cosim plan: argument --planner")


def test_valid_base_loads_with_frozen_records(tmp_path):
    s = load_scenario(_write(tmp_path, BASE))
    assert s.name == "t" and s.battlefield.width_m == 50
    assert isinstance(s.nfz[0], CircleZone) and isinstance(s.nfz[1], PolygonZone)
    assert s.uavs[0].speed_mps == pytest.approx(13.41)
    assert s.uavs[0].course_rad == pytest.approx(3.14159265 / 2)
    with pytest.raises(AttributeError):
        s.altitude_m = 3  # type: ignore[misc]


def test_default_name_is_file_stem(tmp_path):
    data = mutate("name", ...)
    f = tmp_path / "my-mission.yaml"
    f.write_text(yaml.safe_dump(data))
    assert load_scenario(f).name == "my-mission"


def test_threat_catalogue_type_and_override(tmp_path):
    data = mutate("threats", [{"id": "a", "position": [10, 40], "type": "SA-7"},
                              {"id": "b", "position": [40, 40], "type": "Crotale", "range_m": 7, "pok": 0.3}])
    s = load_scenario(_write(tmp_path, data))
    assert (s.threats[0].range_m, s.threats[0].pok, s.threats[0].type) == (5000.0, 0.5, "SA-7")
    assert (s.threats[1].range_m, s.threats[1].pok) == (7.0, 0.3)


def test_planner_options_parsed(tmp_path):
    data = mutate("planner", {"decoupled": {"min_turn_radius_m": 5, "split_segments": 4},
                              "combined": {"formulation": "improved", "time_steps": 6, "dt_s": 0.5,
                                           "big_m": None}})
    s = load_scenario(_write(tmp_path, data))
    assert s.planner.decoupled.min_turn_radius_m == 5.0 and s.planner.decoupled.split_segments == 4
    assert s.planner.decoupled.inflate == 1.15
    assert s.planner.combined.formulation == "improved" and s.planner.combined.time_steps == 6
    assert s.planner.combined.big_m is None


def test_parse_scenario_raises_scenario_error():
    with pytest.raises(ScenarioError) as e:
        parse_scenario("uavs: 3\n", source="inline.yaml")
    assert str(e.value).startswith("inline.yaml: ")


def test_wind_section(tmp_path):
    data = mutate("wind", {"east_mps": -3, "north_mps": 1.5, "turbulence": "light"})
    s = load_scenario(_write(tmp_path, data))
    assert (s.wind.east_mps, s.wind.north_mps, s.wind.down_mps, s.wind.turbulence) == (-3.0, 1.5, 0.0, "light")


def test_wind_gusts(tmp_path):
    gusts = [{"start_s": 1, "east_mps": 3}, {"start_s": 4, "north_mps": -2, "rise_s": 0.5, "hold_s": 0, "fall_s": 2}]
    s = load_scenario(_write(tmp_path, mutate("wind", {"gusts": gusts})))
    a, b = s.wind.gusts
    assert (a.start_s, a.east_mps, a.rise_s, a.hold_s, a.fall_s) == (1.0, 3.0, 1.0, 1.0, 1.0)
    assert (b.start_s, b.north_mps, b.rise_s, b.hold_s, b.fall_s) == (4.0, -2.0, 0.5, 0.0, 2.0)


@pytest.mark.parametrize("wind,field,words", [
    ({"gusts": [{"east_mps": 3}]}, "wind.gusts[0].start_s", "missing required key"),
    ({"gusts": [{"start_s": 1, "speed": 3}]}, "wind.gusts[0].speed", "unknown key"),
    ({"gusts": [{"start_s": 1, "rise_s": 0}]}, "wind.gusts[0].rise_s", "must be positive"),
    ({"gusts": [{"start_s": -1}]}, "wind.gusts[0].start_s", "must not be negative"),
    ({"gusts": [{"start_s": 1}, {"start_s": 2}]}, "wind.gusts[1].start_s", "before gust 0 ends at 4 s"),
    ({"gusts": {"start_s": 1}}, "wind.gusts", "must be a list"),
    ({"east": 3}, "wind.east", "did you mean 'east_mps'"),
    ({"turbulence": "gale"}, "wind.turbulence", "must be one of light, moderate, severe"),
    ({"north_mps": 99}, "wind.north_mps", "at most 60"),
])
def test_bad_wind_exits_2(tmp_path, run_cli, wind, field, words):
    f = _write(tmp_path, mutate("wind", wind))
    code, _, err = run_cli("plan", f, "--planner", "decoupled")
    assert code == 2 and err.startswith(f"error: {f}: {field}: ") and words in err


def test_a_file_over_the_size_limit_is_refused_before_parsing(tmp_path, run_cli):
    from cosim.scenario.limits import MAX_FILE_BYTES

    f = tmp_path / "huge.yaml"
    text = yaml.safe_dump(BASE, sort_keys=False)
    # A comment pads the file past the limit: valid YAML, so only the size can refuse it.
    f.write_text(text + "#" + "x" * (MAX_FILE_BYTES - len(text)) + "\n")
    code, out, err = run_cli("plan", f, "--planner", "decoupled")
    assert code == 2 and out == ""
    assert err.strip().splitlines() == [f"error: {f}: is 10.0 MiB; scenario files are limited to 10 MiB"]
    with pytest.raises(ScenarioError, match="limited to 10 MiB"):
        parse_scenario("#" * (MAX_FILE_BYTES + 1))


def test_a_file_at_the_limits_loads(tmp_path):
    """1000 UAVs, 1000 targets and a 1000-vertex polygon are within the limits."""
    data = copy.deepcopy(BASE)
    data["battlefield"] = [0, 0, 5000, 5000]
    data["uavs"] = [{"id": f"u{i}", "position": [10 + i, 100], "velocity": [13.41, 0]} for i in range(1000)]
    data["targets"] = [{"id": f"t{i}", "position": [10 + i, 200]} for i in range(1000)]
    ring = [[3000 + 100 * math.cos(2 * math.pi * k / 1000), 3000 + 100 * math.sin(2 * math.pi * k / 1000)]
            for k in range(1000)]
    data["nfz"] = [{"id": "round", "polygon": ring}]
    s = load_scenario(_write(tmp_path, data))
    assert len(s.uavs) == 1000 and len(s.targets) == 1000 and len(s.nfz[0].vertices_m) == 1000


def test_the_strict_loader_is_the_c_loader_where_pyyaml_has_it():
    from cosim.scenario.strict_yaml import StrictSafeLoader

    expected = yaml.CSafeLoader if getattr(yaml, "__with_libyaml__", False) else yaml.SafeLoader
    assert issubclass(StrictSafeLoader, expected)


def test_yaml_merge_keys_may_override():
    """``<<`` merges are not duplicates: the merged mapping's keys may be overridden."""
    from cosim.scenario.strict_yaml import load

    assert load("a: &a {p: 1, q: 2}\nb: {<<: *a, p: 3}\n")["b"] == {"p": 3, "q": 2}


def test_a_default_name_from_an_unsafe_file_stem_is_made_safe(tmp_path):
    data = mutate("name", ...)
    f = tmp_path / "my mission (v2).yaml"
    f.write_text(yaml.safe_dump(data))
    assert load_scenario(f).name == "my_mission__v2_"


@pytest.mark.parametrize("text,value", [("1e-3", 0.001), ("1e3", 1000.0), ("2.5e3", 2500.0),
                                        ("-1E+2", -100.0), (".5e1", 5.0), ("1.0e+2", 100.0)])
def test_exponent_floats_are_numbers_as_in_yaml_1_2(text, value):
    """PyYAML (YAML 1.1) left ``1e-3`` a string; scenario files read it as the number it is."""
    from cosim.scenario.strict_yaml import load

    assert load(f"a: {text}\n")["a"] == value
    assert load("a: uav1e3\n")["a"] == "uav1e3" and load("a: '1e3'\n")["a"] == "1e3"


def test_an_exponent_option_loads_and_an_overflowing_one_is_refused(tmp_path, run_cli):
    f = tmp_path / "e.yaml"
    f.write_text(yaml.safe_dump(BASE) + "planner: {combined: {epsilon: 1e-3, time_limit_s: 6e1}}\n")
    s = load_scenario(f)
    assert s.planner.combined.epsilon == 0.001 and s.planner.combined.time_limit_s == 60.0
    code, out, err = run_cli("plan", f, "--planner", "decoupled", "--set", "altitude_m=1e400")
    assert code == 2 and err == "error: --set altitude_m: must be finite, got inf\n"


def test_an_aircraft_folder_without_its_model_file_is_named(tmp_path, run_cli, repo_root):
    """A copied airframe whose model keeps its old name was "no aircraft folder", pointing away
    from the folder the user made."""
    import shutil

    shutil.copytree(repo_root / "aircraft" / "mav85", tmp_path / "aircraft" / "myplane")
    f = _write(tmp_path, mutate("aircraft", "myplane"))
    code, out, err = run_cli("plan", f, "--planner", "decoupled")
    assert code == 2 and out == "" and err.count("\n") == 1
    assert (f"{tmp_path / 'aircraft' / 'myplane'} exists but holds no myplane.xml "
            "(JSBSim loads aircraft/<name>/<name>.xml: rename the model file after its folder)") in err
    (tmp_path / "aircraft" / "myplane" / "mav85.xml").rename(tmp_path / "aircraft" / "myplane" / "myplane.xml")
    assert load_scenario(f).aircraft == "myplane"
