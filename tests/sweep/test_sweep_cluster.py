"""Cluster sweeps without a shared file system: a run carries its scenario, not a path."""

from __future__ import annotations

import dataclasses
import pickle
import shutil
from pathlib import Path

import pytest

from cosim.errors import InputError
from cosim.scenario.aircraft_path import DATA_DIR, examples_dir
from cosim.sweep.runs import RunSpec, run_one, scenario_of, specs_for


@pytest.fixture
def private_scenario(tmp_path: Path) -> Path:
    folder = tmp_path / "only-on-the-driver"
    folder.mkdir()
    path = folder / "s4.yaml"
    shutil.copyfile(examples_dir() / "s4.yaml", path)
    return path


def test_a_spec_carries_text_and_aircraft_not_the_path(private_scenario: Path) -> None:
    (spec,) = specs_for(private_scenario, planner="decoupled", seed=1, runs=1)
    assert spec.scenario_text == private_scenario.read_text(encoding="utf-8")
    assert spec.aircraft == "mav85" and spec.scenario_name == "s4"
    assert str(private_scenario.parent) not in repr(spec)
    assert (Path(spec.aircraft_root or "") / "aircraft").resolve() == (DATA_DIR / "aircraft").resolve()
    assert pickle.loads(pickle.dumps(spec)) == spec


def test_a_worker_without_the_driver_s_aircraft_folder_uses_its_installed_one(private_scenario: Path) -> None:
    (spec,) = specs_for(private_scenario, planner="decoupled", seed=1, runs=1)
    elsewhere = dataclasses.replace(spec, aircraft_root="/nonexistent/on/this/worker")
    assert scenario_of(elsewhere).aircraft_dir == (DATA_DIR / "aircraft" / "mav85").resolve()
    with pytest.raises(InputError, match="aircraft"):
        scenario_of(dataclasses.replace(spec, aircraft="zagi"))


def test_runspec_has_no_path_field() -> None:
    assert not any("path" in f.name for f in dataclasses.fields(RunSpec))


@pytest.mark.slow
def test_local_cluster_runs_a_scenario_from_a_folder_it_never_sees(private_scenario: Path) -> None:
    distributed = pytest.importorskip("distributed")
    specs = specs_for(private_scenario, planner="decoupled", seed=5, runs=2)
    local = [run_one(s) for s in specs]
    shutil.rmtree(private_scenario.parent)  # gone before any worker starts
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, distributed.Client(cluster) as client:
        rows = client.gather(client.map(run_one, specs, pure=False))
    assert [r["outcome"] for r in rows] == ["flown", "flown"]
    keys = ("index", "run_seed", "cost_m", "flown_m", "statuses")
    assert [{k: r[k] for k in keys} for r in rows] == [{k: r[k] for k in keys} for r in local]
