"""The flyability regression suite: every scenario, both planners, against golden files.

Each case plans a scenario, checks every plan before it flies (curvature, speeds, zones,
targets against the aircraft's measured envelope), flies it in JSBSim and compares what was
measured with ``golden/<scenario>-<planner>.json``. The cases come from the cosim pytest
plugin (:mod:`cosim.testing.plugin`): ``--scenarios DIR`` flies another folder, and
``python -m pytest tests/flyability --update-golden`` regenerates the golden files.
"""

from __future__ import annotations

from pathlib import Path

#: Golden files of the repository's scenarios (read by the plugin).
FLYABILITY_GOLDEN_DIR = Path(__file__).parent / "golden"


def test_flyability(flyability_case) -> None:  # noqa: ANN001 - the plugin's fixture
    flyability_case.verify()
