"""YAML parsing with PyYAML's C loader where the installed PyYAML has it.

The pure-Python loader costs about 40 ms per aircraft file (``autopilot.yaml``,
``envelope.yaml``); libyaml's ``CSafeLoader`` parses the same document to the same objects
about six times faster. Both are *safe* loaders: plain data only.
"""

from __future__ import annotations

from typing import Any

import yaml

#: The safe loader used: libyaml's when PyYAML was built with it.
SAFE_LOADER: type[yaml.SafeLoader] = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_yaml(text: str) -> Any:  # noqa: ANN401 - a YAML document is any plain data
    """Parse one YAML document of plain data (as ``yaml.safe_load``).

    Raises
    ------
    yaml.YAMLError
        If the text is not YAML.
    """
    return yaml.load(text, Loader=SAFE_LOADER)  # noqa: S506 - a safe loader, C or Python
