"""The top-level Python API, called as a notebook user calls it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import cosim
from cosim.errors import InputError
from cosim.scenario.aircraft_path import examples_dir

S4 = examples_dir() / "s4.yaml"


def test_import_cosim_is_cheap() -> None:
    code = ("import sys, cosim; heavy = [m for m in ('jsbsim', 'highspy', 'scipy', 'foxglove', 'mcap') "
            "if m in sys.modules]; print(heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
    assert {"load_scenario", "plan", "fly", "read_log"} <= set(dir(cosim))
    with pytest.raises(AttributeError):
        cosim.no_such_function  # noqa: B018 - the attribute access is the test


def test_load_scenario_from_path_and_from_text_agree() -> None:
    from_path = cosim.load_scenario(S4)
    from_text = cosim.load_scenario(S4.read_text(encoding="utf-8"))
    assert from_path == from_text and from_path.name == "s4"
    assert cosim.load_scenario(str(S4)) == from_path


def test_load_scenario_rejects_bad_input(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such file"):
        cosim.load_scenario(tmp_path / "missing.yaml")
    with pytest.raises(InputError, match="altitude_m"):
        cosim.load_scenario(S4.read_text(encoding="utf-8").replace("altitude_m: 50", "altitude_m: -5"))
    with pytest.raises(InputError, match="path_or_text"):
        cosim.load_scenario(42)  # type: ignore[arg-type]


def test_plan_with_overrides_changes_the_plan() -> None:
    sc = cosim.load_scenario(S4)
    # The thesis's start: its straight first legs pass nfz1, so a wider margin lengthens them
    # (the default start's turns already keep clear of it on s4).
    base = cosim.plan(sc, "decoupled", turn_in=False)
    wide = cosim.plan(sc, "decoupled", inflate=2.0, turn_in=False)  # a wider margin round nfz1: a longer way
    assert base.to_json()["uavs"].keys() == wide.to_json()["uavs"].keys()
    assert wide.cost_m > base.cost_m
    assert sc.planner.decoupled.inflate == 1.15  # the scenario record is not changed
    assert cosim.plan(S4, "decoupled", turn_in=False).cost_m == base.cost_m  # a path works as well as a record


def test_plan_rejects_unknown_planner_option_and_bad_values() -> None:
    sc = cosim.load_scenario(S4)
    known = r"planner\.decoupled\.no_such_option: unknown key; expected one of: .*inflate"
    with pytest.raises(InputError, match=known):
        cosim.plan(sc, "decoupled", no_such_option=1)
    with pytest.raises(InputError, match="time_steps"):
        cosim.plan(sc, "combined", time_steps="many")
    with pytest.raises(InputError, match="unknown planner 'astar'"):
        cosim.plan(sc, "astar")


def test_fly_rejects_unknown_options_before_flying(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="cosim.fly: speed: unknown option; known: .*seed"):
        cosim.fly(S4, "decoupled", speed=2)
    with pytest.raises(InputError, match="nfz_policy"):
        cosim.fly(S4, "decoupled", nfz_policy="ignore")
    for seed in (-1, 1.5, True):  # numpy would refuse -1 only at the first draw, mid-run
        with pytest.raises(InputError, match="seed must be a whole number of at least 0"):
            cosim.fly(S4, "decoupled", seed=seed)
    # Values of the wrong type failed mid-run (AttributeError, TypeError) or were flown (loiter_s < 0).
    for bad, words in (({"wind": {"east_mps": 2}}, "wind must be a cosim.scenario.wind.Wind or None, got dict"),
                       ({"gains": 3}, "gains must be a cosim.flight.autopilot.Gains or None, got int"),
                       ({"rate_hz": "fast"}, "rate_hz must be a number, got str 'fast'"),
                       ({"loiter_s": -5}, "loiter_s must be a finite number of at least 0 s, got -5")):
        with pytest.raises(InputError, match=f"^cosim.fly: {words}$"):
            cosim.fly(S4, "decoupled", record=tmp_path, **bad)
    with pytest.raises(InputError, match="record"):
        cosim.fly(S4, "decoupled", record=tmp_path / "log.txt")
    assert list(tmp_path.iterdir()) == []


def test_fly_returns_records_and_the_log_reads_back(tmp_path: Path) -> None:
    result = cosim.fly(S4, "decoupled", record=f"{tmp_path}/logs/", seed=3)
    assert set(result.uavs) == {"uav1", "uav2"}
    for uid, u in result.uavs.items():
        assert u.status == "done", (uid, u.reason)
        assert isinstance(u.track.data, np.ndarray) and u.track.xy_m.shape[1] == 2
        assert np.all(np.diff(u.track.t_s) > 0)
        assert u.metrics.xtrack_max_m >= u.metrics.xtrack_mean_m >= 0.0
    assert [e.kind for e in result.events][:1] == ["plan"]
    log = cosim.read_log(result.mcap)
    assert log.status == "complete"
    assert log.scenario_text == S4.read_text(encoding="utf-8")
    assert log.summary is not None and log.summary["flight"]["uavs"].keys() == result.uavs.keys()
    assert Path(result.mcap).parent == tmp_path / "logs"



def test_fly_refuses_a_plan_of_another_scenario_or_planner(tmp_path: Path) -> None:
    """s4's plan was flown in s2's world without a word, and a decoupled plan logged as combined."""
    s4 = cosim.load_scenario(S4)
    s2 = cosim.load_scenario(examples_dir() / "s2.yaml")
    p4 = cosim.plan(s4, "decoupled")
    with pytest.raises(InputError, match=r"cosim.fly: plan: is the decoupled planner's plan of scenario 's4' "
                                         r"\(UAVs uav1, uav2\); this run flies 's2' \(UAVs uav1, uav2\) with the "
                                         r"decoupled planner"):
        cosim.fly(s2, "decoupled", plan=p4, record=tmp_path)
    with pytest.raises(InputError, match="with the combined planner"):
        cosim.fly(s4, "combined", plan=p4, record=tmp_path)
    assert list(tmp_path.iterdir()) == []
    assert cosim.fly(s4, "decoupled", plan=p4).plan is p4


def test_arguments_of_the_wrong_type_are_input_errors(tmp_path: Path) -> None:
    """A string of overrides was read character by character ("--set: 'a': must be KEY=VALUE");
    a record, planner_options or log path of the wrong type was a TypeError."""
    with pytest.raises(InputError, match=r"^cosim.load_scenario: overrides: must be a list of KEY=VALUE strings, "
                                         r"got the string 'altitude_m=60' \(give \['altitude_m=60'\]\)$"):
        cosim.load_scenario(S4, overrides="altitude_m=60")
    assert cosim.load_scenario(S4, overrides=["altitude_m=60"]).altitude_m == 60.0
    with pytest.raises(InputError, match="^cosim.fly: record: must be a folder or a .mcap file, got int$"):
        cosim.fly(S4, "decoupled", record=123)
    with pytest.raises(InputError, match="^cosim.fly: planner_options: must be a dict"):
        cosim.fly(S4, "decoupled", planner_options=[("turn_in", False)])
    with pytest.raises(InputError, match="^cosim.read_log: path: must be a path, got int$"):
        cosim.read_log(123)  # type: ignore[arg-type]
