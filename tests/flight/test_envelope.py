"""The published envelopes: loaded, consistent with the flights that measured them."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import yaml

from cosim.errors import FlightError
from cosim.flight.autopilot import load_gains
from cosim.flight.envelope import Envelope, load_envelope
from cosim.flight.measure import fit_circle, fly_turn


def test_load_every_envelope(aircraft_dir):
    env = load_envelope(aircraft_dir)
    assert isinstance(env, Envelope)
    assert env.min_speed_mps < env.cruise_mps < env.max_speed_mps
    assert 0.0 < env.bank_limit_rad < math.radians(85.0)
    assert env.climb_mps > 0.5
    banks = sorted(env.turn_table)
    radii = [env.turn_table[b] for b in banks]
    assert all(r1 > r2 for r1, r2 in itertools.pairwise(radii)), "radius falls as bank grows"
    assert banks[-1] == pytest.approx(math.degrees(env.bank_limit_rad))
    assert env.min_turn_radius_m == pytest.approx(radii[-1])
    assert env.radius_at(env.bank_limit_rad) == pytest.approx(env.min_turn_radius_m)
    # Measured radii stay within 10 % of V^2 / (g tan(bank)).
    for b, r in env.turn_table.items():
        formula = env.cruise_mps ** 2 / (9.81 * math.tan(math.radians(b)))
        assert r == pytest.approx(formula, rel=0.10), b


def test_mav85_envelope_meets_the_thesis(mav85_dir):
    env = load_envelope(mav85_dir)
    assert env.cruise_mps == pytest.approx(13.41)
    assert env.min_turn_radius_m <= 6.5 * 1.05
    assert env.rate_hz >= 120.0


def test_zagi_envelope_is_the_kilometre_class(zagi_dir):
    env = load_envelope(zagi_dir)
    assert 15.0 <= env.cruise_mps <= 25.0
    assert env.min_speed_mps <= 15.0 and env.max_speed_mps >= 25.0


def test_envelope_yaml_is_generated(aircraft_dir):
    doc = yaml.safe_load((aircraft_dir / "envelope.yaml").read_text())
    assert doc["generated_by"] == f"cosim envelope {aircraft_dir.name}"
    assert all("held" in row for row in doc["turn_table"])


@pytest.mark.slow
def test_table_radius_reproduced_in_flight(aircraft_dir):
    env = load_envelope(aircraft_dir)
    bank = sorted(env.turn_table)[len(env.turn_table) // 2]
    r = fly_turn(aircraft_dir, load_gains(aircraft_dir), math.radians(bank))
    assert r["held"]
    assert r["radius_m"] == pytest.approx(env.turn_table[bank], rel=1e-3)


def test_fit_circle_exact():
    t = np.linspace(0.0, 1.5, 40)
    x, y = 3.0 + 6.5 * np.cos(t), -2.0 + 6.5 * np.sin(t)
    assert fit_circle(x, y) == pytest.approx((3.0, -2.0, 6.5), abs=1e-9)


def test_missing_or_broken_envelope(tmp_path):
    with pytest.raises(FlightError, match="missing"):
        load_envelope(tmp_path)
    (tmp_path / "envelope.yaml").write_text("cruise_mps: 13\n")
    with pytest.raises(FlightError, match="incomplete"):
        load_envelope(tmp_path)
    # Not YAML: one line naming the file and where (PyYAML's own text is four lines about a
    # "<unicode string>").
    (tmp_path / "envelope.yaml").write_text("cruise_mps: 13\nturn_table: [1, 2\n")
    with pytest.raises(FlightError) as err:
        load_envelope(tmp_path)
    assert str(err.value).startswith(f"{tmp_path / 'envelope.yaml'}: not valid YAML at line 3, column 1")
    assert "\n" not in str(err.value) and "unicode string" not in str(err.value)
