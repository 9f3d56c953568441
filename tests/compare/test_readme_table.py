"""The README's thesis-versus-improved table is the command's output, not typed in, and not stale."""

from __future__ import annotations

import pytest

from cosim.compare.report import BLOCK_BEGIN, BLOCK_END, splice_markdown

SCEN = [f"s{n}" for n in range(1, 6)]


def _block(text):
    start, end = text.index(BLOCK_BEGIN), text.index(BLOCK_END)
    return text[start + len(BLOCK_BEGIN):end]


def _cells(block):
    """Table rows as lists of cells, with the wall-clock "plan s" column dropped."""
    lines = [line for line in block.splitlines() if line.startswith("| ")]
    head = [c.strip() for c in lines[0].strip("|").split("|")]
    keep = [i for i, h in enumerate(head) if h != "plan s"]
    assert len(keep) == len(head) - 1
    rows = [[c.strip() for c in line.strip("|").split("|")] for line in lines]
    return [[r[i] for i in keep] for r in rows]


@pytest.mark.slow
def test_readme_table_is_what_the_command_prints(run_cli, repo_root, tmp_path):
    readme = (repo_root / "README.md").read_text(encoding="utf-8")
    copy = tmp_path / "README.md"
    copy.write_text(readme, encoding="utf-8")
    code, _, err = run_cli("compare", *[repo_root / "scenarios" / f"{s}.yaml" for s in SCEN], "--fly",
                           "--variants", "thesis,improved", "--repeats", "1", "--markdown", copy)
    assert code == 0, err
    fresh = copy.read_text(encoding="utf-8")
    # Only the block changed, and in it only planning times may differ.
    assert fresh.replace(_block(fresh), "") == readme.replace(_block(readme), "")
    assert _cells(_block(fresh)) == _cells(_block(readme)), (
        "README table is stale: regenerate it with the command the README gives")
    notes = [line for line in _block(readme).splitlines() if line.startswith("- ")]
    assert notes == [line for line in _block(fresh).splitlines() if line.startswith("- ")]
    assert sorted({row[0] for row in _cells(_block(readme))[1:]}) == SCEN


def test_splice_replaces_only_the_block():
    text = f"before\n{BLOCK_BEGIN}\nold table\n{BLOCK_END}\nafter\n"
    out = splice_markdown(text, [])
    assert out is not None and out.startswith(f"before\n{BLOCK_BEGIN}\n") and out.endswith(f"{BLOCK_END}\nafter\n")
    assert "old table" not in out and "**Notes**" in out
    assert splice_markdown("no block here", []) is None
