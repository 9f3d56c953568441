"""``cosim inspect`` cannot be made to print a forged line by what a log holds."""

from __future__ import annotations

from cosim.record.writer import Recorder
from cosim.scenario import load_scenario


def test_control_characters_in_a_log_are_escaped(run_cli, repo_root, tmp_path):
    sc = load_scenario(repo_root / "scenarios" / "s4.yaml")
    path = tmp_path / "x.mcap"
    forged = {"flight": {"uavs": {"uav1\nerror: forged line": {"status": "done\rerror: too",
                                                              "reason": "a\x00b"}}}}
    with Recorder(path, scenario=sc, scenario_text="") as rec:
        rec.close(forged, status="complete")
    code, out, err = run_cli("inspect", path)
    assert code == 0, err
    assert not any(line.startswith("error") for line in out.splitlines())
    assert "uav1\\nerror: forged line" in out and "done\\rerror: too" in out and "a\\x00b" in out
