"""Named planner settings compared head to head (``cosim compare --variants thesis,improved``).

A variant is data: a set of scenario overrides (the ``--set KEY=VALUE`` notation), applied
to every scenario before validation and before the user's own ``--set``. Adding a variant
is adding an entry here.
"""

from __future__ import annotations

from cosim.errors import InputError
from cosim.scenario.overrides import Override, parse_override

#: name -> (what it is, its overrides).
VARIANTS: dict[str, tuple[str, tuple[str, ...]]] = {
    "thesis": (
        "the thesis's settings: the start ignores the initial course, thesis MILP",
        ("planner.decoupled.turn_in=false",
         "planner.combined.formulation=thesis"),
    ),
    "improved": (
        "state-aware start (turn-in from the release course), improved MILP",
        ("planner.decoupled.turn_in=true",
         "planner.combined.formulation=improved"),
    ),
}

#: The variant whose settings reproduce the thesis's Tables 3 and 4 (``cosim compare``
#: without ``--variants``).
THESIS = "thesis"


def variant_overrides(name: str) -> tuple[Override, ...]:
    """The overrides of variant ``name``; their errors name ``--variants NAME``."""
    return tuple(parse_override(text, origin=f"--variants {name}") for text in VARIANTS[name][1])


def parse_variants(text: str) -> tuple[str, ...]:
    """argparse type of ``--variants``: comma-separated names of :data:`VARIANTS`, in order."""
    names = tuple(dict.fromkeys(n.strip() for n in text.split(",") if n.strip()))
    if not names:
        raise InputError("--variants", "", f"give one or more of {', '.join(VARIANTS)}")
    for n in names:
        if n not in VARIANTS:
            raise InputError("--variants", "", f"unknown variant '{n}'; known: {', '.join(VARIANTS)}")
    return names


__all__ = ["THESIS", "VARIANTS", "parse_variants", "variant_overrides"]
