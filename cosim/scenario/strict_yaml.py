"""Strict YAML reading for scenario files: no duplicate keys, no file too large to parse.

PyYAML keeps the last of two equal keys and drops the first without a word (two ``uavs:``
blocks lose a fleet). The loader here refuses them, naming the key and both lines, and reads
``1e-3`` as the number YAML 1.2 says it is. It is
built on PyYAML's C loader (``CSafeLoader``, libyaml) where PyYAML has it, which parses
about ten times faster than the pure-Python ``SafeLoader``.
"""

from __future__ import annotations

import re
from typing import Any

import yaml

from cosim.scenario.limits import MAX_FILE_BYTES

#: The C loader, or the Python one where PyYAML was built without libyaml.
_Base: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


class DuplicateKeyError(yaml.YAMLError):
    """A mapping with the same key twice.

    Attributes
    ----------
    key : str
        The repeated key.
    first_line, second_line : int
        The 1-based lines of the two occurrences.
    """

    def __init__(self, key: str, first_line: int, second_line: int) -> None:
        self.key, self.first_line, self.second_line = key, first_line, second_line
        super().__init__(f"duplicate key {key!r} at lines {first_line} and {second_line}")


class StrictSafeLoader(_Base):
    """PyYAML's safe loader that refuses duplicate keys in any mapping."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue  # '<<' merges another mapping; its keys may be overridden on purpose
            key = self.construct_object(key_node, deep=True)
            line = key_node.start_mark.line + 1
            try:
                first = seen.get(key)
            except TypeError:
                continue  # an unhashable key: the base constructor reports it
            if first is not None:
                raise DuplicateKeyError(str(key), first, line)
            seen[key] = line
        return super().construct_mapping(node, deep=deep)


# PyYAML resolves YAML 1.1, whose floats need a dot and a signed exponent: ``1e-3``, ``1e3``
# and ``2.5e3`` were strings, so ``epsilon: 1e-3`` was refused as "a string". YAML 1.2 (and
# every other YAML reader a user checks with) reads them as numbers; so does this loader.
# Appended after PyYAML's own resolvers, it sees only what they leave a string.
_EXPONENT_FLOAT = re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$")
StrictSafeLoader.add_implicit_resolver("tag:yaml.org,2002:float", _EXPONENT_FLOAT, list("-+0123456789."))


def problem(exc: yaml.YAMLError) -> str:
    """One line for a YAML error: what is wrong and where (PyYAML's own text spans lines and
    names a ``<unicode string>`` rather than the file)."""
    if isinstance(exc, DuplicateKeyError):
        return str(exc)
    mark = getattr(exc, "problem_mark", None)
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    what = getattr(exc, "problem", None)
    return f"not valid YAML{where}" + (f" ({what})" if what else "")


def too_large(size_bytes: int) -> str | None:
    """The error message for a scenario of ``size_bytes``, or ``None`` when it may be read."""
    if size_bytes > MAX_FILE_BYTES:
        return (f"is {size_bytes / 2**20:.1f} MiB; scenario files are limited to "
                f"{MAX_FILE_BYTES // 2**20} MiB")
    return None


def load(text: str) -> Any:  # noqa: ANN401 - whatever the YAML document holds
    """Parse one YAML document strictly (see :class:`StrictSafeLoader`)."""
    return yaml.load(text, Loader=StrictSafeLoader)  # noqa: S506 - a SafeLoader subclass


__all__ = ["DuplicateKeyError", "StrictSafeLoader", "load", "problem", "too_large"]
