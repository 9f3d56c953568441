"""Named planner settings compared head to head (``cosim compare --variants thesis,improved``).

A variant is data: a set of scenario overrides (the ``--set KEY=VALUE`` notation), applied
to every scenario before validation and before the user's own ``--set``, plus keys whose
values come from the scenario's aircraft (its measured ``envelope.yaml``), so that one
variant fits every airframe. Adding a variant is adding an entry here.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from cosim.errors import InputError
from cosim.flight.envelope import load_envelope
from cosim.scenario.overrides import Override, parse_override


@dataclass(frozen=True)
class Variant:
    """One named set of settings.

    Attributes
    ----------
    what : str
        What it is, in a few words.
    sets : tuple of str
        ``KEY=VALUE`` overrides.
    from_envelope : tuple of (str, str)
        (scenario key, :class:`~cosim.flight.envelope.Envelope` attribute): the key is set to
        that value of the scenario's aircraft.
    """

    what: str
    sets: tuple[str, ...]
    from_envelope: tuple[tuple[str, str], ...] = ()


VARIANTS: dict[str, Variant] = {
    "thesis": Variant(
        "the thesis's settings: Voronoi roadmap, the start ignores the initial course, thesis MILP",
        ("planner.decoupled.roadmap=voronoi",
         "planner.decoupled.turn_in=false",
         "planner.combined.formulation=thesis"),
    ),
    "improved": Variant(
        "exact shortest paths (visibility graph), state-aware start (turn-in from the release "
        "course), improved MILP limited to the aircraft's tightest turn and slowest speed",
        ("planner.decoupled.roadmap=visibility",
         "planner.decoupled.turn_in=true",
         "planner.combined.formulation=improved"),
        (("planner.combined.turn_radius_m", "min_turn_radius_m"),
         ("planner.combined.vmin_mps", "min_speed_mps")),
    ),
}

#: The variant whose settings reproduce the thesis's Tables 3 and 4 (``cosim compare``
#: without ``--variants``).
THESIS = "thesis"


def variant_sets(name: str, aircraft_dir: Path | None = None) -> tuple[str, ...]:
    """The ``KEY=VALUE`` overrides of variant ``name``; with ``aircraft_dir``, those taken
    from its envelope too (without, they are left out: e.g. to find the aircraft first)."""
    v = VARIANTS[name]
    if aircraft_dir is None or not v.from_envelope:
        return v.sets
    env = load_envelope(aircraft_dir)
    return v.sets + tuple(f"{key}={float(getattr(env, attr))!r}" for key, attr in v.from_envelope)


def variant_overrides(name: str, aircraft_dir: Path | None = None) -> tuple[Override, ...]:
    """:func:`variant_sets` parsed; their errors name ``--variants NAME``."""
    return tuple(parse_override(text, origin=f"--variants {name}") for text in variant_sets(name, aircraft_dir))


def parse_variants(text: str) -> tuple[str, ...]:
    """argparse type of ``--variants``: comma-separated names of :data:`VARIANTS`, in order."""
    names = tuple(dict.fromkeys(n.strip() for n in text.split(",") if n.strip()))
    if not names:
        raise InputError("--variants", "", f"give one or more of {', '.join(VARIANTS)}")
    for n in names:
        if n not in VARIANTS:
            raise InputError("--variants", "", f"unknown variant '{n}'; known: {', '.join(VARIANTS)}")
    return names


__all__ = ["THESIS", "VARIANTS", "Variant", "parse_variants", "variant_overrides", "variant_sets"]
