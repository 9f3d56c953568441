"""The committed Foxglove layout matches its generator and the topics the recorder writes."""

from __future__ import annotations

import json
import re
import runpy
from pathlib import Path

import pytest

from cosim.record import topics

FOXGLOVE_DIR = Path(__file__).resolve().parents[2] / "foxglove"


def _generator() -> dict:
    return runpy.run_path(str(FOXGLOVE_DIR / "make_layout.py"))


def _leaves(node: object) -> list[str]:
    if isinstance(node, str):
        return [node]
    assert isinstance(node, dict) and node["direction"] in ("row", "column")
    assert 0 < node["splitPercentage"] < 100
    return _leaves(node["first"]) + _leaves(node["second"])


def test_committed_layout_is_the_generated_one() -> None:
    committed = (FOXGLOVE_DIR / "cosim-layout.json").read_text(encoding="utf-8")
    assert committed == _generator()["dumps"](), \
        "regenerate: python foxglove/make_layout.py --out foxglove/cosim-layout.json"


def test_layout_panels_and_topics() -> None:
    layout = json.loads((FOXGLOVE_DIR / "cosim-layout.json").read_text(encoding="utf-8"))
    assert {"configById", "globalVariables", "userNodes", "playbackConfig", "layout"} <= set(layout)
    config = layout["configById"]
    assert sorted(_leaves(layout["layout"])) == sorted(config)  # every panel placed once
    by_type: dict[str, list[dict]] = {}
    for pid, cfg in config.items():
        by_type.setdefault(pid.split("!")[0], []).append(cfg)
    assert set(by_type) == {"3D", "map", "Plot", "RosOut"}  # Foxglove's panel type ids

    (three_d,) = by_type["3D"]
    assert three_d["followTf"] == topics.WORLD_FRAME
    assert {t for t, v in three_d["topics"].items() if v["visible"]} == {topics.SCENE, topics.PLAN, topics.UAVS}

    (log,) = by_type["RosOut"]
    assert log["topicToRender"] == topics.EVENTS

    (map_panel,) = by_type["map"]
    assert map_panel["followTopic"] == topics.fix_topic("uav1")
    assert set(map_panel["topicColors"]) == {topics.fix_topic(f"uav{i}") for i in range(1, 5)}

    plotted = set()
    for plot in by_type["Plot"]:
        for path in plot["paths"]:
            m = re.fullmatch(r"(/uav/([^/.]+)/state)\.(\w+)", path["value"])
            assert m, path["value"]
            assert m.group(1) == topics.state_topic(m.group(2))
            assert m.group(3) in topics.STATE_FIELDS
            plotted.add(m.group(3))
    assert plotted == {"xtrack_m", "airspeed_mps", "bank_deg", "altitude_m"}


def test_generator_takes_uav_ids(capsys) -> None:  # noqa: ANN001
    assert _generator()["main"](["--uavs", "scout", "u7"]) == 0
    layout = json.loads(capsys.readouterr().out)
    values = {p["value"] for cfg in layout["configById"].values() for p in cfg.get("paths", [])}
    assert "/uav/scout/state.xtrack_m" in values and "/uav/u7/state.altitude_m" in values
    assert not any("uav1" in v for v in values)


def test_a_run_layout_fits_its_scenario() -> None:
    from cosim.record.layout import scenario_layout
    from cosim.scenario import load_scenario
    from cosim.scenario.aircraft_path import examples_dir

    m1 = load_scenario(examples_dir() / "m1.yaml")
    s4 = load_scenario(examples_dir() / "s4.yaml")
    big, small = scenario_layout(m1), scenario_layout(s4)
    bf = m1.battlefield
    side = max(bf.xmax_m - bf.xmin_m, bf.ymax_m - bf.ymin_m)
    cam, grid = big["configById"]["3D!cosim"]["cameraState"], big["configById"]["3D!cosim"]["layers"]["grid"]
    assert cam["target"][:2] == [(bf.xmin_m + bf.xmax_m) / 2, (bf.ymin_m + bf.ymax_m) / 2]
    assert cam["distance"] == pytest.approx(2.2 * side) and cam["far"] > cam["distance"] + side
    assert grid["size"] == pytest.approx(2 * side) and grid["position"][:2] == cam["target"][:2]
    small_cam = small["configById"]["3D!cosim"]["cameraState"]
    assert small_cam["distance"] == 110 and small_cam["target"] == [25, 25, 0]
    assert big["configById"]["map!cosim"]["zoomLevel"] < small["configById"]["map!cosim"]["zoomLevel"]
    for plot in (c for k, c in big["configById"].items() if k.startswith("Plot!")):
        assert [p["label"] for p in plot["paths"]] == [u.id for u in m1.uavs]
    assert set(big["configById"]["map!cosim"]["topicColors"]) == {topics.fix_topic(u.id) for u in m1.uavs}


def test_the_log_stores_its_layout_and_writes_it_beside(tmp_path: Path) -> None:
    from cosim.record import Recorder, read_log
    from cosim.record.layout import dumps, layout_path, scenario_layout

    from .conftest import SCENARIO_YAML, make_scenario, record_run

    sc = make_scenario(tmp_path)
    path = tmp_path / "run.mcap"
    with Recorder(path, scenario=sc, scenario_text=SCENARIO_YAML) as rec:
        record_run(rec, sc, run_s=1.0)
    beside = layout_path(path)
    assert beside == tmp_path / "run.layout.json"
    assert beside.read_text(encoding="utf-8") == dumps(scenario_layout(sc))
    assert "layout.json" in read_log(path).attachments
    from mcap.reader import make_reader

    with open(path, "rb") as f:
        (att,) = [a for a in make_reader(f).iter_attachments() if a.name == "layout.json"]
    assert att.data.decode("utf-8") == beside.read_text(encoding="utf-8")
    assert json.loads(att.data)["configById"]["Plot!xtrack_m"]["paths"][1]["value"] == "/uav/uav2/state.xtrack_m"
