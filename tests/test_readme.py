"""The README's scenario example is a valid scenario (users copy it)."""

from __future__ import annotations

import re

from cosim.scenario.load import parse_scenario


def test_readme_scenario_example_loads(repo_root):
    text = (repo_root / "README.md").read_text(encoding="utf-8")
    blocks = [b for b in re.findall(r"```yaml\n(.*?)```", text, re.S) if "battlefield:" in b]
    assert len(blocks) == 1
    sc = parse_scenario(blocks[0], source="README.md")
    assert [u.id for u in sc.uavs] == ["uav1"] and {z.id for z in sc.nfz} == {"nfz1", "ridge"}
    assert sc.wind is not None and sc.wind.turbulence == "light" and len(sc.wind.gusts) == 1


def test_readme_python_example_runs_and_names_real_attributes(repo_root, tmp_path, monkeypatch):
    """The "From Python" block runs as written (in a folder holding s4.yaml, as after
    ``cosim examples``), and a comment listing what a value holds names its attributes."""
    text = (repo_root / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert len(blocks) == 1
    (tmp_path / "s4.yaml").write_text((repo_root / "scenarios" / "s4.yaml").read_text())
    monkeypatch.chdir(tmp_path)
    names: dict[str, object] = {}
    exec(compile(blocks[0], "README.md", "exec"), names)  # noqa: S102 - the README's own example
    listed = 0
    for line in blocks[0].splitlines():
        code, _, comment = line.partition("#")
        var = re.match(r"\s*(\w+)\s*=", code)
        items = [x.strip().lstrip(".") for x in comment.split(",")]
        if var and len(items) > 1 and all(x.isidentifier() for x in items):  # "# .status, .summary, ..."
            listed += 1
            for attr in items:
                assert hasattr(names[var.group(1)], attr), (line, attr)
    assert listed >= 1
