"""cosim installed anywhere: aircraft search order, the bundled examples, a wheel in a fresh venv."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from cosim.cli.examples import copy_examples, example_files
from cosim.errors import InputError, ScenarioError
from cosim.scenario import load_scenario
from cosim.scenario.aircraft_path import (
    AIRCRAFT_PATH_ENV,
    DATA_DIR,
    REPO_ROOT,
    aircraft_roots,
    find_aircraft,
    installed_aircraft,
)

THESIS_EXAMPLES = {"s1", "s2", "s3", "s4", "s5", "m1"}


def _fake_aircraft(root: Path, name: str = "mav85") -> Path:
    folder = root / "aircraft" / name
    folder.mkdir(parents=True)
    (folder / f"{name}.xml").write_text('<?xml version="1.0"?><fdm_config name="x"/>\n', encoding="utf-8")
    return folder.resolve()


def test_search_order_beside_then_env_then_installed(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    scen_dir = tmp_path / "study"
    env_root = tmp_path / "env"
    scen_dir.mkdir()
    monkeypatch.setenv(AIRCRAFT_PATH_ENV, str(env_root))
    assert aircraft_roots(scen_dir) == [scen_dir, tmp_path, env_root, DATA_DIR]
    installed = find_aircraft("mav85", scen_dir)
    assert installed == (DATA_DIR / "aircraft" / "mav85").resolve()
    env = _fake_aircraft(env_root)
    assert find_aircraft("mav85", scen_dir) == env
    beside = _fake_aircraft(scen_dir)
    assert find_aircraft("mav85", scen_dir) == beside


def test_installed_aircraft_are_the_repositorys(tmp_path: Path) -> None:
    assert set(installed_aircraft()) >= {"mav85", "zagi"}
    # In a checkout the installed data is the repository's own folder (one copy in git).
    if (REPO_ROOT / "aircraft").is_dir():
        assert (DATA_DIR / "aircraft").resolve() == (REPO_ROOT / "aircraft").resolve()


def test_missing_aircraft_error_lists_where_it_looked(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv(AIRCRAFT_PATH_ENV, str(tmp_path / "envroot"))
    scen = tmp_path / "x.yaml"
    text = (example_files()[[p.stem for p in example_files()].index("s4")]).read_text(encoding="utf-8")
    scen.write_text(text.replace("aircraft: mav85", "aircraft: nosuchplane"), encoding="utf-8")
    with pytest.raises(ScenarioError) as err:
        load_scenario(scen)
    msg = str(err.value)
    for root in (tmp_path, tmp_path / "envroot", DATA_DIR):
        assert str(root / "aircraft" / "nosuchplane") in msg
    assert AIRCRAFT_PATH_ENV in msg and "\n" not in msg


def test_examples_are_the_thesis_scenarios_and_load_from_anywhere(tmp_path: Path) -> None:
    copied = copy_examples(tmp_path / "mine")
    assert {p.stem for p in copied} == THESIS_EXAMPLES
    for p in copied:  # no aircraft folder beside them: the installed aircraft are found
        sc = load_scenario(p)
        assert sc.aircraft_dir == (DATA_DIR / "aircraft" / sc.aircraft).resolve()


def test_examples_cli_lists_copies_and_never_overwrites(run_cli, tmp_path: Path) -> None:
    code, out, err = run_cli("examples")
    assert code == 0 and err == ""
    assert {line.split()[0] for line in out.splitlines()} == THESIS_EXAMPLES
    code, out, err = run_cli("examples", tmp_path / "ex")
    assert code == 0 and sorted(Path(line).name for line in out.splitlines()) == sorted(
        f"{n}.yaml" for n in THESIS_EXAMPLES)
    assert (tmp_path / "ex" / "s4.yaml").read_bytes() == (REPO_ROOT / "scenarios" / "s4.yaml").read_bytes() \
        or not (REPO_ROOT / "scenarios").is_dir()
    code, out, err = run_cli("examples", tmp_path / "ex")
    assert code == 2 and out == "" and err.startswith(f"error: {tmp_path / 'ex'}: already holds ")


def test_copy_examples_refuses_a_file(tmp_path: Path) -> None:
    f = tmp_path / "f"
    f.write_text("", encoding="utf-8")
    with pytest.raises(InputError, match="is not a folder"):
        copy_examples(f)


def _build_wheel(out: Path) -> Path:
    cmd = [sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", str(out), str(REPO_ROOT)]
    try:
        import wheel  # noqa: F401 - present: build without downloading the build backend
        cmd.insert(4, "--no-build-isolation")
    except ImportError:
        pass
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (whl,) = out.glob("cosim-*.whl")
    return whl


@pytest.mark.slow
def test_wheel_in_a_fresh_venv_flies_a_copied_example(tmp_path: Path) -> None:
    if not (REPO_ROOT / "pyproject.toml").is_file():
        pytest.skip("needs the source checkout to build the wheel")
    whl = _build_wheel(tmp_path / "dist")
    venv = tmp_path / "venv"
    # System site-packages hold the dependencies (no download); cosim itself must come from the wheel.
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", "--without-pip", str(venv)],
                   check=True, timeout=300)
    py = venv / "bin" / "python"
    proc = subprocess.run([sys.executable, "-m", "pip", "--python", str(py), "install", "-q", "--no-deps",
                           "--force-reinstall", str(whl)], capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    work = tmp_path / "empty"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", AIRCRAFT_PATH_ENV)}

    def run(*args: str) -> subprocess.CompletedProcess[str]:
        return subprocess.run([str(py), *args], cwd=work, env=env, capture_output=True, text=True, timeout=900)

    where = run("-c", "import cosim; print(cosim.__file__)")
    assert where.returncode == 0, where.stderr
    assert Path(where.stdout.strip()).resolve().is_relative_to(venv.resolve()), where.stdout
    cosim_cmd = venv / "bin" / "cosim"
    assert cosim_cmd.is_file()
    assert run(str(cosim_cmd), "examples", "mine").returncode == 0
    shutil.rmtree(work / "mine")  # copy only one: the folder holds nothing but the scenario
    ex = run("-c", "from cosim.cli.examples import example_files; import shutil; "
                   "shutil.copy([p for p in example_files() if p.stem == 's4'][0], 's4.yaml')")
    assert ex.returncode == 0, ex.stderr
    fly = run(str(cosim_cmd), "fly", "s4.yaml", "--planner", "decoupled", "--json", "--out", "logs")
    assert fly.returncode == 0, fly.stderr
    out = json.loads(fly.stdout)
    assert {u["status"] for u in out["flight"]["uavs"].values()} == {"done"}
    assert (work / out["mcap"]).is_file()
    layout = json.loads((work / out["mcap"]).with_suffix(".layout.json").read_text(encoding="utf-8"))
    assert layout["configById"]["Plot!xtrack_m"]["paths"][1]["value"] == "/uav/uav2/state.xtrack_m"
    static = run("-c", "from cosim.scenario.aircraft_path import static_layout_path as p; print(p().is_file())")
    assert static.stdout.strip() == "True"  # the static layout is installed too
    assert sorted(p.name for p in work.iterdir()) == ["logs", "s4.yaml"]


def test_a_checkout_without_symlinks_falls_back_to_its_own_folders(tmp_path: Path,
                                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    from cosim.scenario import aircraft_path

    stub = tmp_path / "data"
    stub.mkdir()
    (stub / "aircraft").write_text("../../aircraft", encoding="utf-8")  # what git writes without symlinks
    monkeypatch.setattr(aircraft_path, "DATA_DIR", stub)
    assert aircraft_path.data_root() == REPO_ROOT
    assert aircraft_path.find_aircraft("mav85") == (REPO_ROOT / "aircraft" / "mav85").resolve()
