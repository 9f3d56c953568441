"""``cosim sweep``'s bad input: one line, exit 2, before any run; ``--resume`` never appends to a
file that is not a sweep's, and a torn last line is cut off before rows are appended."""

from __future__ import annotations

import json

import pytest


def _sweep(run_cli, repo_root, *flags):
    return run_cli("sweep", repo_root / "scenarios" / "s4.yaml", "--workers", "1", "--json", *flags)


def _one_line(code, out, err, start):
    assert code == 2, err
    assert out == "" and "Traceback" not in err
    line = err.strip().splitlines()[-1]
    assert line.startswith(start), err
    return line


def test_resume_refuses_a_file_that_is_not_a_sweep_and_leaves_it(run_cli, repo_root, tmp_path):
    other = tmp_path / "accounts.txt"
    text = "root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1::/:/usr/sbin/nologin\n"
    other.write_text(text)
    line = _one_line(*_sweep(run_cli, repo_root, "--runs", "1", "--out", other, "--resume"),
                     f"error: {other}: line 1: not a sweep result row")
    assert "cannot resume" in line
    assert other.read_text() == text


def test_resume_cuts_a_torn_last_line_before_appending(run_cli, repo_root, tmp_path):
    rows = tmp_path / "rows.jsonl"
    code, _, err = _sweep(run_cli, repo_root, "--runs", "1", "--out", rows)
    assert code == 0, err
    first = rows.read_text()
    rows.write_text(first + first[: len(first) // 2])  # interrupted while writing run 1
    code, out, err = _sweep(run_cli, repo_root, "--runs", "2", "--out", rows, "--resume")
    assert code == 0, err
    assert json.loads(out)["sweeps"]["decoupled"]["resumed"] == 1
    lines = rows.read_text().splitlines()
    assert [json.loads(x)["index"] for x in lines] == [0, 1]  # every line a row: none glued to the torn one


def test_resume_keeps_a_last_row_whose_newline_was_lost(run_cli, repo_root, tmp_path):
    rows = tmp_path / "rows.jsonl"
    code, _, err = _sweep(run_cli, repo_root, "--runs", "1", "--out", rows)
    assert code == 0, err
    rows.write_text(rows.read_text().rstrip("\n"))
    code, out, err = _sweep(run_cli, repo_root, "--runs", "2", "--out", rows, "--resume")
    assert code == 0, err
    assert json.loads(out)["sweeps"]["decoupled"]["resumed"] == 1
    assert [json.loads(x)["index"] for x in rows.read_text().splitlines()] == [0, 1]


@pytest.mark.parametrize("flags,start", [
    (["--seed", "-1"], "error: cosim sweep: argument --seed: must be at least 0"),
    (["--scheduler", "foo"], "error: --scheduler: cannot reach the Dask scheduler at foo"),
])
def test_bad_flags_exit_2(run_cli, repo_root, tmp_path, flags, start):
    if "--scheduler" in flags:
        pytest.importorskip("distributed")
    out = tmp_path / "rows.jsonl"
    _one_line(*_sweep(run_cli, repo_root, "--runs", "1", "--out", out, *flags), start)
    assert not out.exists() or out.read_text() == ""


def test_out_naming_a_folder_or_an_unwritable_place_exits_2(run_cli, repo_root, tmp_path):
    _one_line(*_sweep(run_cli, repo_root, "--runs", "1", "--out", tmp_path), f"error: --out: {tmp_path}: is a folder")
    _one_line(*_sweep(run_cli, repo_root, "--runs", "1", "--out", tmp_path, "--resume"),
              f"error: --out: {tmp_path}: is a folder")
    blocked = tmp_path / "file.txt"
    blocked.write_text("x\n")
    _one_line(*_sweep(run_cli, repo_root, "--runs", "1", "--out", blocked / "rows.jsonl"),
              f"error: --out: cannot write {blocked / 'rows.jsonl'}")


def test_an_existing_csv_is_kept_unless_resuming(run_cli, repo_root, tmp_path):
    mine = tmp_path / "mine.csv"
    mine.write_text("a,b\n1,2\n")
    rows = tmp_path / "rows.jsonl"
    _one_line(*_sweep(run_cli, repo_root, "--runs", "1", "--out", rows, "--csv", mine),
              f"error: --csv: {mine}: exists; pass --resume")
    assert mine.read_text() == "a,b\n1,2\n" and not rows.exists()  # refused before any run
    code, _, err = _sweep(run_cli, repo_root, "--runs", "1", "--out", rows, "--csv", tmp_path / "new.csv")
    assert code == 0, err
    code, _, err = _sweep(run_cli, repo_root, "--runs", "2", "--out", rows, "--csv", tmp_path / "new.csv", "--resume")
    assert code == 0, err
    assert len((tmp_path / "new.csv").read_text().splitlines()) == 3  # the header and both runs


def test_a_sweep_of_a_piped_scenario_reads_it_once(repo_root, tmp_path):
    """``cat s4.yaml | cosim sweep /dev/stdin``: the file was read again for the runs (and again
    for the second planner), so a pipe gave 'the file is empty'."""
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "cosim.cli.main", "sweep", "/dev/stdin", "--runs", "1",
                           "--workers", "1", "--planner", "both", "--out", str(tmp_path / "rows.jsonl"), "--json"],
                          input=(repo_root / "scenarios" / "s4.yaml").read_text(), capture_output=True, text=True,
                          timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    sweeps = json.loads(proc.stdout)["sweeps"]
    assert {p: s["stats"]["flown"] for p, s in sweeps.items()} == {"decoupled": 1, "combined": 1}


def test_the_progress_bar_is_for_a_terminal_only(run_cli, repo_root, tmp_path, monkeypatch):
    """Into a file or pipe (the runner's stderr is neither a terminal) the bar left a carriage-
    returned copy per run; fly's progress line was already terminal-only."""
    import sys

    rows = tmp_path / "rows.jsonl"
    code, _, err = run_cli("sweep", repo_root / "scenarios" / "s4.yaml", "--workers", "1", "--runs", "2", "--out", rows)
    assert code == 0 and "runs" not in err and "\r" not in err, err
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    code, _, err = run_cli("sweep", repo_root / "scenarios" / "s4.yaml", "--workers", "1", "--runs", "3", "--out",
                           rows, "--resume")
    assert code == 0 and err.endswith("] 3/3 runs\n"), err
