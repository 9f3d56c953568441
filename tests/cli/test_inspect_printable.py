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


def test_an_mcap_file_cosim_did_not_write_is_not_shown_as_an_unfinished_run(run_cli, tmp_path):
    from mcap.writer import Writer

    path = tmp_path / "other.mcap"
    with path.open("wb") as f:
        w = Writer(f)
        w.start()
        channel = w.register_channel("/a", "json", w.register_schema("x", "jsonschema", b"{}"))
        w.add_message(channel, log_time=0, data=b"{}", publish_time=0)
        w.finish()
    for flags in ((), ("--json",)):
        code, out, err = run_cli("inspect", path, *flags)
        assert code == 2 and out == ""
        assert err == f"error: {path}: an MCAP file, but not a cosim log (no 'cosim.run' metadata)\n"
