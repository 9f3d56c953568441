"""The L1 gains' design (python-control) and the guidance bench's roll-dynamics floor."""

from __future__ import annotations

import json
import math

import pytest
import shapely

from cosim.bench.guidance import _kinematic, fillet_path, roll_floor_m
from cosim.errors import FlightError
from cosim.flight.guidance_design import (
    DAMPING,
    PHASE_MARGIN_DEG,
    design,
    phase_margin_deg,
    roll_lag_s,
)
from cosim.flight.guidance_gains import L1Gains, dump_l1_gains, load_l1_gains
from cosim.scenario.aircraft_path import REPO_ROOT

AIRCRAFT = ("mav85", "zagi")


@pytest.mark.parametrize("name", AIRCRAFT)
def test_guidance_yaml_is_what_the_design_gives(name):
    """Regenerating the gains gives the committed file (a changed autopilot must be followed
    by python -m cosim.flight.guidance_design)."""
    folder = REPO_ROOT / "aircraft" / name
    gains, report = design(folder)
    stored = load_l1_gains(folder)
    for f in ("period_s", "damping", "preview_ahead_s", "preview_exit_s", "preview_window_s",
              "preview_hold_gain"):
        assert getattr(stored, f) == pytest.approx(getattr(gains, f), rel=1e-6), f
    assert report["stable"] and report["phase_margin_deg"] == pytest.approx(PHASE_MARGIN_DEG)


def test_the_period_is_the_shortest_with_the_phase_margin():
    folder = REPO_ROOT / "aircraft" / "mav85"
    gains, report = design(folder)
    lag, delay, v = roll_lag_s(folder), report["delay_s"], report["cruise_mps"]
    assert phase_margin_deg(gains.period_s, DAMPING, v, lag, delay) == pytest.approx(
        PHASE_MARGIN_DEG, abs=0.01)
    assert phase_margin_deg(0.8 * gains.period_s, DAMPING, v, lag, delay) < PHASE_MARGIN_DEG
    # The L1 distance at cruise follows from the period and the damping.
    assert report["l1_at_cruise_m"] == pytest.approx(gains.period_s * DAMPING * v / math.pi,
                                                     abs=1e-3)


def test_gains_file_write_then_read(tmp_path):
    g = L1Gains(period_s=2.5, damping=0.8, preview_ahead_s=0.1, preview_exit_s=0.05,
                preview_window_s=0.3, preview_hold_gain=1.1)
    dump_l1_gains(tmp_path, g, {"note": "test"})
    assert load_l1_gains(tmp_path) == g


def test_gains_file_with_unknown_or_missing_keys_is_rejected(tmp_path):
    with pytest.raises(FlightError, match="missing"):
        load_l1_gains(tmp_path)
    (tmp_path / "guidance.yaml").write_text(json.dumps(
        {"l1": {"period_s": 2.0, "damping": 0.7, "preview_ahead_s": 0.1, "preview_exit_s": 0.05,
                "preview_window_s": 0.3, "preview_hold_gain": 1.1, "k_extra": 1.0}}))
    with pytest.raises(FlightError, match="exactly the keys"):
        load_l1_gains(tmp_path)


def test_the_floor_is_below_a_naive_roll_in():
    """The ideal follower's peak (rolls placed best) beats rolling in at the tangent point,
    and is not zero: the roll-in takes time."""
    kw = {"speed_mps": 13.41, "radius_m": 6.5, "bank_limit_rad": math.radians(74.0),
          "bank_rate_rps": math.radians(200.0), "lag_s": 0.04}
    floor = roll_floor_m(90.0, **kw)
    path = fillet_path(90.0, 6.5, exit_m=100.0)
    t_arc = path.segments[0].length_m / 13.41
    bank = math.atan(13.41 ** 2 / (9.80665 * 6.5))
    naive, _ = _kinematic(t_arc, t_arc + 0.5 * math.pi * 6.5 / 13.41, bank, v=13.41,
                          p=kw["bank_rate_rps"], tau=0.04, dt=1 / 120, horizon_s=t_arc + 3.0)
    naive_peak = float(shapely.distance(path.linestring(), shapely.points(naive)).max())
    assert 0.02 < floor < 0.5 * naive_peak


def test_the_preview_is_designed_for_the_plans_turn_not_the_bank_limit():
    """The turn delays and the window are those of the design radius's bank at cruise (70.5 deg
    for mav85's 6.5 m), below the 74 deg bank limit; the delays grow with the bank."""
    from cosim.flight.autopilot import load_gains
    from cosim.flight.course_loop import G_MPS2
    from cosim.flight.design import load_spec
    from cosim.flight.envelope import load_envelope
    from cosim.flight.guidance_design import turn_rate_delays_s

    folder = REPO_ROOT / "aircraft" / "mav85"
    env, ap = load_envelope(folder), load_gains(folder)
    radius = load_spec(folder).plan_turn_radius_m
    bank = math.atan(env.cruise_mps ** 2 / (G_MPS2 * radius))
    assert bank < env.bank_limit_rad
    gains, report = design(folder)
    assert report["plan_turn_radius_m"] == radius
    assert report["roll_in_bank_deg"] == pytest.approx(math.degrees(bank), abs=0.01)
    assert gains.preview_window_s == pytest.approx(bank / ap.bank_rate_rps, rel=1e-9)
    at_limit = turn_rate_delays_s(folder, env.bank_limit_rad, report["delay_s"],
                                  env.bank_limit_rad / ap.bank_rate_rps)
    assert at_limit[0] > gains.preview_ahead_s


def test_the_held_turn_flown_at_the_bank_the_gain_asks_for_turns_the_plans_rate():
    """mav85 turns faster than g tan(bank) / V through a held turn (the lift won back after
    the roll-in's sink); commanded, through a reversal, the bank for the plans' rate over
    that gain, it turns the plans' rate within 3 %."""
    from cosim.flight.autopilot import load_gains
    from cosim.flight.course_loop import G_MPS2
    from cosim.flight.envelope import load_envelope
    from cosim.flight.guidance_design import held_turn_gain

    folder = REPO_ROOT / "aircraft" / "mav85"
    gains, report = design(folder)
    env, ap = load_envelope(folder), load_gains(folder)
    radius = report["plan_turn_radius_m"]
    tan_plan = env.cruise_mps ** 2 / (G_MPS2 * radius)
    assert gains.preview_hold_gain > 1.05
    bank = math.atan(tan_plan / gains.preview_hold_gain)
    gain = held_turn_gain(folder, bank, report["delay_s"], bank / ap.bank_rate_rps,
                          math.pi * radius / env.cruise_mps,
                          (gains.preview_ahead_s, gains.preview_exit_s))
    assert gain * math.tan(bank) == pytest.approx(tan_plan, rel=0.03)
