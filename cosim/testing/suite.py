"""The flyability suite as shipped in the package, for scenario folders outside the repository.

``python -m pytest --pyargs cosim.testing.suite --scenarios DIR`` flies every scenario of
``DIR`` with both planners and compares with ``DIR/golden/`` (``--update-golden`` writes it).
The repository's own suite is ``tests/flyability``.
"""

from __future__ import annotations


def test_flyability(flyability_case) -> None:  # noqa: ANN001 - the plugin's fixture
    flyability_case.verify()
