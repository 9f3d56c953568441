"""Golden values, comparison with tolerances, the table, and small-diff regeneration."""

from __future__ import annotations

import json
from pathlib import Path

from cosim.testing.golden import (
    compare,
    format_table,
    golden_values,
    merge_for_update,
    read_golden,
    tolerance_for,
    write_golden,
)


def _fly_json(xtrack_max_m: float = 2.0, mission: dict | None = None) -> dict:
    uav = {"status": "done", "flown_m": 20.0, "planned_m": 18.0, "flight_s": 1.5, "xtrack_max_m": xtrack_max_m,
           "xtrack_mean_m": 0.8, "nfz_incursions": 0, "nfz_time_s": 0.0, "nfz_depth_max_m": 0.0,
           "threat_time_s": 0.0, "p_kill": 0.0, "altitude_dev_max_m": 0.1,
           "targets": {"targ1": {"miss_m": 0.5, "time_s": 1.4}}}
    out = {"plan": {"status": "optimal", "cost_m": 18.0, "uavs": {"uav1": {"targets": ["targ1"]}}},
           "flight": {"sim_s": 1.5, "uavs": {"uav1": uav}}}
    if mission is not None:
        out["mission"] = mission
        out["replans"] = [{"time_s": 3.0}, {"time_s": 9.0}]
    return out


def test_values_of_a_static_flight() -> None:
    v = golden_values(_fly_json())
    assert v["uav1.targets"] == "targ1" and v["uav1.xtrack_max_m"] == 2.0
    assert v["uav1.targets.targ1.miss_m"] == 0.5 and v["complete_s"] == 1.5
    assert not any(k.startswith("mission.") for k in v)


def test_values_of_a_dynamic_mission() -> None:
    v = golden_values(_fly_json(mission={"end": "every UAV home", "end_s": 250.0,
                                         "targets": {"targ1": "destroyed"}}))
    assert v["mission.end"] == "every UAV home" and v["mission.replans"] == 2
    assert v["mission.targ1.state"] == "destroyed" and v["complete_s"] == 250.0


def test_compare_within_and_beyond_tolerance() -> None:
    golden = golden_values(_fly_json())
    a, r = tolerance_for("uav1.xtrack_max_m")
    bound = a + r * 2.0
    assert all(row.ok for row in compare(golden, golden_values(_fly_json(2.0 + 0.9 * bound))))
    rows = {row.name: row for row in compare(golden, golden_values(_fly_json(2.0 + 1.1 * bound)))}
    assert not rows["uav1.xtrack_max_m"].ok and rows["uav1.xtrack_max_m"].tolerance == f"±{bound:.3g}"
    assert all(row.ok for name, row in rows.items() if name != "uav1.xtrack_max_m")


def test_a_quantity_on_one_side_only_fails() -> None:
    rows = {row.name: row for row in compare({"a.status": "done"}, {"a.status": "done", "b.status": "lost"})}
    assert rows["a.status"].ok and not rows["b.status"].ok and rows["b.status"].golden == "<missing>"


def test_table_in_the_check_case_style() -> None:
    rows = compare({"uav1.xtrack_max_m": 2.0, "uav1.status": "done"},
                   {"uav1.xtrack_max_m": 5.0, "uav1.status": "done"})
    lines = format_table("s4-decoupled", rows, only_failures=True).splitlines()
    assert lines[0] == "s4-decoupled: 1 of 2 quantities moved beyond tolerance"
    assert lines[1].split() == ["quantity", "golden", "now", "diff", "tolerance", "result"]
    assert lines[2].split() == ["uav1.xtrack_max_m", "2", "5", "+3", "±0.35", "FAIL"]
    assert len(lines) == 3


def test_regeneration_rewrites_only_what_moved(tmp_path: Path) -> None:
    golden = golden_values(_fly_json(2.0))
    now = golden_values(_fly_json(2.01))  # within tolerance
    now["uav1.flown_m"] = 30.0  # moved
    merged = merge_for_update(golden, now)
    assert merged["uav1.xtrack_max_m"] == 2.0 and merged["uav1.flown_m"] == 30.0
    assert merge_for_update(merged, now) == merged  # regenerating twice changes nothing
    assert merge_for_update({**golden, "uav9.status": "done"}, now).keys() == now.keys()


def test_golden_file_is_sorted_one_value_per_line(tmp_path: Path) -> None:
    path = tmp_path / "g" / "s4-decoupled.json"
    values = golden_values(_fly_json())
    assert write_golden(path, values, scenario="s4", planner="decoupled")
    assert not write_golden(path, values, scenario="s4", planner="decoupled")  # unchanged text
    assert read_golden(path) == values
    text = path.read_text()
    lines = [ln for ln in text.splitlines() if ln.startswith('  "')]
    assert len(lines) == len(values)
    assert [ln.split('"')[1] for ln in lines] == sorted(values)
    assert json.loads(text)["regenerate"] == "python -m pytest tests/flyability --update-golden"
