"""The loop's set-up: the aircraft's files parsed once per run, with PyYAML's C loader."""

from __future__ import annotations

from collections import Counter

import pytest
import yaml

import cosim.flight.autopilot
import cosim.flight.envelope
import cosim.flight.guidance_gains
from cosim.record.null import NullRecorder
from cosim.scenario import parse_scenario
from cosim.scenario.aircraft_path import find_aircraft
from cosim.scenario.strict_yaml import DuplicateKeyError, StrictSafeLoader
from cosim.scenario.strict_yaml import load as load_yaml
from cosim.sim.loop import CoSimulation
from cosim.sim.options import FlyOptions


def _three_uavs():
    doc = {"name": "three", "battlefield": [0, 0, 80, 80], "altitude_m": 50, "aircraft": "mav85",
           "uavs": [{"id": f"uav{i}", "position": [5, 20 * i], "velocity": [13.41, 0]} for i in (1, 2, 3)],
           "targets": [{"id": f"t{i}", "position": [60, 20 * i]} for i in (1, 2, 3)], "nfz": [], "threats": []}
    return parse_scenario(yaml.safe_dump(doc), source="three.yaml")


def test_aircraft_files_use_the_strict_c_loader_and_parse_alike():
    # One loader for every input file: the scenario's strict one (duplicate keys refused).
    if hasattr(yaml, "CSafeLoader"):
        assert issubclass(StrictSafeLoader, yaml.CSafeLoader)
    folder = find_aircraft("mav85")
    for name in ("autopilot.yaml", "envelope.yaml", "design_spec.yaml", "guidance.yaml"):
        text = (folder / name).read_text()
        assert load_yaml(text) == yaml.safe_load(text)
    with pytest.raises(yaml.YAMLError):
        load_yaml("a: [1, 2")
    with pytest.raises(yaml.YAMLError):  # a safe loader: no Python objects
        load_yaml("!!python/object/apply:os.getcwd []")
    with pytest.raises(DuplicateKeyError):
        load_yaml("kp: 1\nkp: 2\n")


def test_aircraft_files_are_parsed_once_per_run_not_per_vehicle(monkeypatch):
    parsed: Counter[str] = Counter()

    def counting(module, key, name):
        real = getattr(module, name)

        def load(*args, **kwargs):
            parsed[key] += 1
            return real(*args, **kwargs)
        monkeypatch.setattr(module, name, load)

    counting(cosim.flight.autopilot, "autopilot.yaml", "load_block")
    counting(cosim.flight.envelope, "envelope.yaml", "read_aircraft_file")
    counting(cosim.flight.guidance_gains, "guidance.yaml", "load_block")
    sim = CoSimulation(_three_uavs(), "decoupled", options=FlyOptions(time_limit_s=0.2), recorder=NullRecorder())
    result = sim.run()
    assert len(sim.agents) == 3 and {u.status for u in result.uavs.values()} == {"timeout"}
    assert parsed == {"autopilot.yaml": 1, "envelope.yaml": 1, "guidance.yaml": 1}


@pytest.mark.parametrize("limit_s", [1e-9, 0.2])
def test_a_timeout_names_the_limit_as_given(limit_s):
    """The reason gives the time limit as the user set it (a 1e-9 s limit read '0.0 s')."""
    sim = CoSimulation(_three_uavs(), "decoupled", options=FlyOptions(time_limit_s=limit_s), recorder=NullRecorder())
    result = sim.run()
    assert {u.reason for u in result.uavs.values()} == {f"time limit {limit_s:g} s reached before the end of the path"}
