"""The cosim pytest plugin (registered through the ``pytest11`` entry point).

It adds ``--scenarios DIR`` so that users point the flyability checks at their own
scenario folder.
"""

from __future__ import annotations

from pathlib import Path


def pytest_addoption(parser) -> None:  # noqa: ANN001 - pytest's own type
    group = parser.getgroup("cosim", "cosim flyability checks")
    group.addoption("--scenarios", action="store", default=None, metavar="DIR",
                    help="folder of scenario YAML files for the flyability checks "
                         "(default: the repository's scenarios/)")
    group.addoption("--update-golden", action="store_true", default=False,
                    help="rewrite the flyability golden files from this run instead of comparing")


def scenarios_dir(config) -> Path | None:  # noqa: ANN001
    value = config.getoption("--scenarios")
    return Path(value) if value else None
