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
