"""Monte Carlo sweeps: the same per-seed results on a local pool and on a Dask cluster,
rows streamed to disk, resumed after an interruption."""

from __future__ import annotations

import json

import pytest
import yaml

from cosim.errors import InputError
from cosim.sweep import Perturbation, run_sweep
from cosim.sweep.stats import mean_ci

pytestmark = pytest.mark.slow

#: A small dynamic mission whose random events (misidentification, failed kills, a threat
#: that may hit) differ from seed to seed.
MISSION = {
    "name": "mc",
    "battlefield": [0, 0, 80, 60],
    "altitude_m": 50,
    "aircraft": "mav85",
    "base": [8, 8],
    "uavs": [{"id": "uav1", "position": [5, 30], "velocity": [13.41, 0]},
             {"id": "uav2", "position": [5, 12], "velocity": [13.41, 0]}],
    "targets": [{"id": "t1", "position": [40, 30]}, {"id": "t2", "position": [60, 15]}],
    "threats": [{"id": "sam", "position": [61, 16], "range_m": 3, "pok": 0.5}],
    "mission": {"dynamic": True, "p_misidentify": 0.3, "p_survive_attack": 0.3, "time_limit_s": 20},
    "planner": {"decoupled": {"turn_in": True}},
}

COMPARED = ("index", "run_seed", "outcome", "targets_destroyed", "uavs_lost", "mission_s", "flown_m",
            "xtrack_max_m", "statuses", "replans")


@pytest.fixture(scope="module")
def mission_file(tmp_path_factory):
    f = tmp_path_factory.mktemp("sweep") / "mc.yaml"
    f.write_text(yaml.safe_dump(MISSION))
    return f


@pytest.fixture(scope="module")
def local_rows(mission_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("local") / "rows.jsonl"
    res = run_sweep(mission_file, planner="decoupled", runs=8, seed=7, workers=2, out_path=out,
                    perturbation=Perturbation(position_m=0.5, heading_deg=3.0))
    return res, out


def _key(rows):
    return [{k: r.get(k) for k in COMPARED} for r in rows]


def test_local_sweep_streams_every_run(local_rows):
    res, out = local_rows
    assert res.stats["runs"] == 8 and res.stats["flown"] == 8
    lines = [json.loads(x) for x in out.read_text().splitlines()]
    assert sorted(r["index"] for r in lines) == list(range(8))
    assert [r["index"] for r in res.rows] == list(range(8))
    # The random events really vary with the seed.
    assert len({json.dumps(r["statuses"]) + str(r["targets_destroyed"]) + str(r["mission_s"]) for r in res.rows}) > 1


def test_dask_cluster_gives_the_same_runs(mission_file, local_rows):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        res = run_sweep(mission_file, planner="decoupled", runs=8, seed=7, scheduler=cl.scheduler_address,
                        perturbation=Perturbation(position_m=0.5, heading_deg=3.0))
    assert res.backend.startswith("dask")
    assert _key(res.rows) == _key(local_rows[0].rows)


def test_one_worker_gives_the_same_runs(mission_file, local_rows):
    res = run_sweep(mission_file, planner="decoupled", runs=3, seed=7, workers=1,
                    perturbation=Perturbation(position_m=0.5, heading_deg=3.0))
    assert _key(res.rows) == _key(local_rows[0].rows[:3])


def test_resume_runs_only_what_is_missing(mission_file, local_rows, tmp_path):
    _, out = local_rows
    partial = tmp_path / "partial.jsonl"
    lines = out.read_text().splitlines()
    # An interrupted sweep: three finished rows and a torn fourth line.
    partial.write_text("\n".join(lines[:3]) + "\n" + lines[3][: len(lines[3]) // 2])
    res = run_sweep(mission_file, planner="decoupled", runs=8, seed=7, workers=2, out_path=partial, resume=True,
                    perturbation=Perturbation(position_m=0.5, heading_deg=3.0))
    assert res.resumed == 3 and res.stats["runs"] == 8
    assert _key(res.rows) == _key(local_rows[0].rows)


def test_existing_output_needs_resume(mission_file, local_rows):
    with pytest.raises(InputError, match="--resume"):
        run_sweep(mission_file, planner="decoupled", runs=2, seed=7, out_path=local_rows[1])


def test_resume_refuses_another_seed(mission_file, local_rows, tmp_path):
    f = tmp_path / "x.jsonl"
    f.write_text(local_rows[1].read_text())
    with pytest.raises(InputError, match="another seed"):
        run_sweep(mission_file, planner="decoupled", runs=8, seed=8, out_path=f, resume=True)


def test_unreachable_scheduler_is_input_error(mission_file):
    pytest.importorskip("distributed")
    with pytest.raises(InputError, match="cannot reach the Dask scheduler"):
        run_sweep(mission_file, planner="decoupled", runs=1, scheduler="tcp://127.0.0.1:9")


def test_cli_sweep_prints_statistics(mission_file, tmp_path, run_cli):
    out = tmp_path / "cli.jsonl"
    code, stdout, err = run_cli("sweep", mission_file, "--runs", "4", "--workers", "2", "--seed", "7",
                                "--out", out, "--csv", tmp_path / "cli.csv", "--json")
    assert code == 0, err
    doc = json.loads(stdout)
    st = doc["sweeps"]["decoupled"]["stats"]
    assert st["runs"] == 4 and 0.0 <= st["survival_rate"] <= 1.0
    assert st["targets_destroyed"]["n"] == 4
    assert len((tmp_path / "cli.csv").read_text().splitlines()) == 5
    code, stdout, err = run_cli("sweep", mission_file, "--runs", "0")
    assert code == 2 and "--runs" in err


def test_mean_ci_matches_the_t_interval():
    m = mean_ci([1.0, 2.0, 3.0, 4.0])
    # mean 2.5, sd 1.2910, t(0.975, 3) = 3.1824 -> half width 2.0543
    assert m["mean"] == pytest.approx(2.5) and m["ci_high"] - m["mean"] == pytest.approx(2.0543, abs=1e-3)
    assert mean_ci([])["mean"] is None and mean_ci([5.0])["ci_low"] is None
