"""``cosim design`` and ``cosim envelope``: bad aircraft names are input errors."""

from __future__ import annotations

import pytest


@pytest.mark.parametrize("command", ["design", "envelope"])
def test_unknown_aircraft_exits_2(run_cli, command):
    code, out, err = run_cli(command, "no-such-plane")
    assert code == 2 and out == ""
    line = err.strip()
    assert "\n" not in line
    assert line.startswith("error: no-such-plane: aircraft: no aircraft folder 'no-such-plane' (looked in ")
    assert "COSIM_AIRCRAFT_PATH" in line


def test_resolve_aircraft_by_name_and_folder(repo_root):
    from cosim.scenario.aircraft_path import resolve_aircraft

    assert resolve_aircraft("mav85") == (repo_root / "aircraft" / "mav85").resolve()
    assert resolve_aircraft(str(repo_root / "aircraft" / "zagi")) == (repo_root / "aircraft" / "zagi").resolve()
    assert resolve_aircraft("../mav85") is None


def test_a_broken_aircraft_file_is_one_line_naming_it(run_cli, tmp_path, repo_root):
    """A user's copy of an aircraft whose envelope.yaml is not YAML: fly stops before any log
    with exit 1 (a broken model) and one line naming the file and where, not PyYAML's four
    lines about a "<unicode string>" reported as an internal failure."""
    import shutil

    shutil.copytree(repo_root / "aircraft" / "mav85", tmp_path / "aircraft" / "mav85")
    with (tmp_path / "aircraft" / "mav85" / "envelope.yaml").open("a") as f:
        f.write("extra: [1, 2\n")
    scenario = tmp_path / "s4.yaml"
    scenario.write_text((repo_root / "scenarios" / "s4.yaml").read_text())
    code, out, err = run_cli("fly", scenario, "--planner", "decoupled", "--no-record")
    line = err.strip()
    assert code == 1 and "\n" not in line, err
    assert line.startswith(f"error: {tmp_path / 'aircraft' / 'mav85' / 'envelope.yaml'}: not valid YAML at line ")
    assert "internal failure" not in line and "unicode string" not in line


def test_a_model_jsbsim_cannot_load_is_one_line(run_cli, tmp_path, repo_root):
    """JSBSim reports a broken model over several lines (with colour codes): the error is
    still one line, naming the folder, the file and the line JSBSim stopped at."""
    import shutil

    folder = tmp_path / "aircraft" / "mav85"
    shutil.copytree(repo_root / "aircraft" / "mav85", folder)
    model = folder / "mav85.xml"
    text = model.read_text()
    model.write_text(text.replace("<metrics>", "<metrics><<<>", 1))
    scenario = tmp_path / "s4.yaml"
    scenario.write_text((repo_root / "scenarios" / "s4.yaml").read_text())
    code, _, err = run_cli("fly", scenario, "--planner", "decoupled", "--no-record")
    line = err.strip()
    assert code == 1 and "\n" not in line and "\x1b" not in line, err
    assert line.startswith(f"error: {folder}: JSBSim cannot load the model: ")
    assert "mav85.xml" in line and "XML parse error" in line
