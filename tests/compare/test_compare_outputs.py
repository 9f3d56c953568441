"""``cosim compare``'s output flags: checked before the comparison runs, never writing over a
user's file (``--markdown`` replaces only its block), bad ones exit 2 with one line."""

from __future__ import annotations

from cosim.compare.report import BLOCK_BEGIN, BLOCK_END


def _compare(run_cli, repo_root, *flags):
    return run_cli("compare", repo_root / "scenarios" / "s4.yaml", "--repeats", "1", *flags)


def test_markdown_refuses_a_file_without_the_block_and_keeps_it(run_cli, repo_root, tmp_path):
    notes = tmp_path / "notes.md"
    notes.write_text("# my notes\n\nnothing generated here\n")
    code, out, err = _compare(run_cli, repo_root, "--markdown", notes)
    assert code == 2 and out == ""
    assert err.startswith(f"error: --markdown: {notes}: exists and holds no") and err.count("\n") == 1
    assert "s4: decoupled" not in err  # refused before any planning
    assert notes.read_text() == "# my notes\n\nnothing generated here\n"


def test_markdown_replaces_only_the_block(run_cli, repo_root, tmp_path):
    doc = tmp_path / "doc.md"
    doc.write_text(f"before\n{BLOCK_BEGIN}\nold table\n{BLOCK_END}\nafter\n")
    code, _, err = _compare(run_cli, repo_root, "--markdown", doc)
    assert code == 0, err
    text = doc.read_text()
    assert text.startswith(f"before\n{BLOCK_BEGIN}\n") and text.endswith(f"{BLOCK_END}\nafter\n")
    assert "old table" not in text and "| s4 |" in text


def test_markdown_new_file_is_written(run_cli, repo_root, tmp_path):
    md = tmp_path / "new.md"
    code, _, err = _compare(run_cli, repo_root, "--markdown", md)
    assert code == 0, err
    assert md.read_text().startswith("# cosim comparison")


def test_markdown_in_a_missing_folder_is_refused_first(run_cli, repo_root, tmp_path):
    code, out, err = _compare(run_cli, repo_root, "--markdown", tmp_path / "no" / "x.md")
    assert code == 2 and out == ""
    assert err == f"error: --markdown: {tmp_path / 'no'}: no such folder\n"


def test_plot_and_out_naming_a_file_are_refused_first(run_cli, repo_root, tmp_path):
    taken = tmp_path / "taken.txt"
    taken.write_text("mine\n")
    for flag in ("--plot", "--out"):
        code, out, err = _compare(run_cli, repo_root, "--fly", flag, taken)
        assert code == 2 and out == "", (flag, err)
        assert err.startswith(f"error: {flag}: cannot write in {taken}") and err.count("\n") == 1
        assert "s4: decoupled" not in err
    assert taken.read_text() == "mine\n"


def test_plot_keeps_figures_it_finds_unless_forced(run_cli, repo_root, tmp_path):
    figs = tmp_path / "figs"
    figs.mkdir()
    (figs / "s4.png").write_bytes(b"my figure")
    code, out, err = _compare(run_cli, repo_root, "--plot", figs)
    assert code == 2 and out == ""
    assert err == f"error: --plot: {figs}: already holds s4.png; give --force to overwrite them, or another folder\n"
    assert (figs / "s4.png").read_bytes() == b"my figure" and not (figs / "summary.png").exists()
    code, _, err = _compare(run_cli, repo_root, "--plot", figs, "--force")
    assert code == 0, err
    assert (figs / "s4.png").read_bytes()[:4] == b"\x89PNG" and (figs / "summary.png").is_file()
