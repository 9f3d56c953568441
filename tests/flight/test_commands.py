"""The design and envelope commands regenerate the committed files."""

from __future__ import annotations

import argparse
import shutil

import pytest
import yaml

from cosim.cli import design as design_cmd
from cosim.cli import envelope as envelope_cmd
from cosim.errors import InputError
from cosim.flight.envelope import load_envelope


def run(cmd, aircraft):
    return cmd.run(argparse.Namespace(aircraft=str(aircraft)))


@pytest.fixture
def mav85_copy(tmp_path, mav85_dir):
    dest = tmp_path / "aircraft" / "mav85"
    shutil.copytree(mav85_dir, dest)
    return dest


def test_design_command_prints_margins_and_rewrites_the_same_gains(mav85_copy, mav85_dir,
                                                                    capsys):
    """The design writes autopilot.yaml and then guidance.yaml, the follower's gains designed
    against that autopilot: both as committed."""
    (mav85_copy / "autopilot.yaml").unlink()
    (mav85_copy / "guidance.yaml").unlink()
    assert run(design_cmd, mav85_copy) == 0
    out = capsys.readouterr().out
    for loop in ("roll", "yaw damper", "sideslip", "course", "pitch", "altitude", "airspeed"):
        assert loop in out
    assert "GM dB" in out and "PM deg" in out and "L1 period" in out
    # guidance.yaml keeps 10 significant digits.
    for name, block, rel in (("autopilot.yaml", "gains", 1e-8), ("guidance.yaml", "l1", 1e-6)):
        fresh = yaml.safe_load((mav85_copy / name).read_text())[block]
        committed = yaml.safe_load((mav85_dir / name).read_text())[block]
        assert fresh.keys() == committed.keys()
        for k in fresh:
            assert fresh[k] == pytest.approx(committed[k], rel=rel, abs=1e-12), (name, k)


@pytest.mark.slow
def test_envelope_command_rewrites_the_same_envelope(mav85_copy, mav85_dir, capsys):
    (mav85_copy / "envelope.yaml").unlink()
    assert run(envelope_cmd, mav85_copy) == 0
    assert "bank limit" in capsys.readouterr().out
    fresh = load_envelope(mav85_copy)
    committed = load_envelope(mav85_dir)
    assert fresh.bank_limit_rad == committed.bank_limit_rad
    assert fresh.min_speed_mps == committed.min_speed_mps
    assert fresh.turn_table.keys() == committed.turn_table.keys()
    for b, r in committed.turn_table.items():
        assert fresh.turn_table[b] == pytest.approx(r, rel=1e-3), b
    assert fresh.climb_mps == pytest.approx(committed.climb_mps, rel=1e-3)


def test_design_command_rejects_an_unknown_aircraft():
    with pytest.raises(InputError, match="no-such-aircraft: aircraft: no aircraft folder"):
        run(design_cmd, "no-such-aircraft")
