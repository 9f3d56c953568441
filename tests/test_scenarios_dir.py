"""Every scenario shipped in scenarios/ loads and is what its comments say."""

from __future__ import annotations

import pytest

from cosim.scenario import load_scenario
from cosim.scenario.aircraft_path import REPO_ROOT

SCENARIO_FILES = sorted((REPO_ROOT / "scenarios").glob("*.yaml"))


def test_there_are_scenarios():
    names = {f.stem for f in SCENARIO_FILES}
    assert {"s1", "s2", "s3", "s4", "s5"} <= names


@pytest.mark.parametrize("path", SCENARIO_FILES, ids=[f.stem for f in SCENARIO_FILES])
def test_scenario_loads(path):
    s = load_scenario(path)
    assert s.name == path.stem
    assert s.uavs and s.targets
    assert s.aircraft_dir is not None and (s.aircraft_dir / f"{s.aircraft}.xml").is_file()


@pytest.mark.parametrize("n", [1, 2, 3, 4, 5])
def test_thesis_scenarios_share_the_field(n):
    s = load_scenario(REPO_ROOT / "scenarios" / f"s{n}.yaml")
    assert (s.battlefield.xmin_m, s.battlefield.ymin_m, s.battlefield.xmax_m, s.battlefield.ymax_m) == (0, 0, 50, 50)
    assert [t.position_m for t in s.targets] == [(30.0, 27.0), (27.0, 30.0)]
    (z,) = s.nfz
    assert (z.center_m, z.radius_m) == ((19.0, 19.0), 3.0)
    (thr,) = s.threats
    assert thr.position_m == (55.0, 55.0) and thr.pok == 0.0
    assert thr.range_m < 55 - 50  # the threat's range stays off the field
    assert s.aircraft == "mav85"
    assert len(s.uavs) == 2 and all(0 < u.speed_mps <= 13.41 + 1e-9 for u in s.uavs)


def test_scenario4_is_appendix_d():
    s = load_scenario(REPO_ROOT / "scenarios" / "s4.yaml")
    assert [(u.position_m, u.velocity_mps) for u in s.uavs] == [((20.5, 15.0), (13.41, 0.0)),
                                                                 ((15.0, 20.5), (0.0, 13.41))]


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_reconstructed_values_are_labelled(n):
    text = (REPO_ROOT / "scenarios" / f"s{n}.yaml").read_text()
    assert "RECONSTRUCTED" in text
