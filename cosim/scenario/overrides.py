"""Dotted overrides of a scenario's keys (``--set KEY=VALUE``), applied before validation.

An override names a place in the raw scenario mapping with the same notation the loader's
errors use (``planner.decoupled.turn_in``, ``uavs[0].position``) and gives its value as YAML
(``60``, ``true``, ``visibility``, ``[1, 2]``, ``{id: z9, center: [5, 5], radius_m: 2}``).
Overrides are applied to the mapping read from the file, so the result is validated exactly
as if the file had said it; an error in a value that an override wrote names the override
(``--set planner.decoupled.foo: unknown key``) instead of the file.
"""

from __future__ import annotations

import copy
import re
from dataclasses import dataclass
from typing import Any, Sequence, Union

import yaml

from cosim.errors import ScenarioError
from cosim.scenario import strict_yaml

#: One step of a path: a mapping key or a list index.
Step = Union[str, int]

_NAME = r"[A-Za-z_][A-Za-z0-9_]*(?:\[\d+\])*"
_PATH = re.compile(rf"{_NAME}(?:\.{_NAME})*")
_STEP = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)|\[(\d+)\]")


@dataclass(frozen=True)
class Override:
    """One ``KEY=VALUE`` override.

    Attributes
    ----------
    text : str
        As the user wrote it, ``KEY=VALUE``.
    path : tuple of str or int
        Mapping keys and list indices from the top of the scenario.
    value : object
        The value, parsed as YAML.
    origin : str
        Where it came from, for errors: ``"--set"``, or e.g. ``"--variants improved"``.
    """

    text: str
    path: tuple[Step, ...]
    value: Any
    origin: str = "--set"


def format_path(path: Sequence[Step]) -> str:
    """``("uavs", 0, "position")`` -> ``"uavs[0].position"`` (the loader's field notation)."""
    out = ""
    for step in path:
        if isinstance(step, int):
            out += f"[{step}]"
        else:
            out += f".{step}" if out else step
    return out


def _parse_path(key: str, origin: str, text: str) -> tuple[Step, ...]:
    if not _PATH.fullmatch(key):
        raise ScenarioError(origin, "", f"{text!r}: KEY must be dotted scenario keys with [N] list indices, "
                                        "e.g. planner.decoupled.turn_in or uavs[0].position")
    return tuple(name if name else int(index) for name, index in _STEP.findall(key))


def parse_override(text: str, origin: str = "--set") -> Override:
    """Parse ``KEY=VALUE``; the value is YAML (a scalar or a flow list/mapping).

    Raises
    ------
    ScenarioError
        No ``=``, a malformed key, or a value that is not YAML.
    """
    key, eq, raw = text.partition("=")
    key = key.strip()
    if not eq or not key:
        raise ScenarioError(origin, "", f"{text!r}: must be KEY=VALUE, e.g. planner.decoupled.turn_in=true")
    path = _parse_path(key, origin, text)
    try:
        value = strict_yaml.load(raw) if raw.strip() else None
    except yaml.YAMLError:  # DuplicateKeyError too
        raise ScenarioError(_source(origin, format_path(path)), "",
                            f"value {raw!r} is not valid YAML (quote strings with ':' or '#')") from None
    return Override(text, path, value, origin)


def as_overrides(items: Sequence[Override | str]) -> tuple[Override, ...]:
    """Overrides from parsed records or ``KEY=VALUE`` strings (taken as ``--set``)."""
    return tuple(o if isinstance(o, Override) else parse_override(o) for o in items)


def _source(origin: str, field: str) -> str:
    # "--set planner.decoupled.foo: unknown key" reads as the flag the user typed.
    return f"{origin} {field}" if field else origin


def _kind(v: Any) -> str:
    if isinstance(v, dict):
        return "a mapping"
    return "a list" if isinstance(v, list) else f"{type(v).__name__} {v!r}"


@dataclass(frozen=True)
class Written:
    """The part of the mapping one override wrote: errors at or below it (or above it, where
    the override changed what is being checked) are that override's."""

    path: tuple[Step, ...]
    origin: str


def _descend(node: Any, step: Step, nxt: Step | None, o: Override, at: tuple[Step, ...]) -> tuple[Any, bool]:
    """The child of ``node`` at ``step`` (created when missing: a mapping or a list for
    the next step, or nothing for the last), and whether it was created."""
    where = _source(o.origin, format_path(at + (step,)))
    if isinstance(step, int):
        if not isinstance(node, list):
            raise ScenarioError(where, "", f"{format_path(at)} is {_kind(node)}, not a list")
        if step > len(node):
            raise ScenarioError(where, "", f"index {step} is past the end of {format_path(at)} "
                                           f"({len(node)} items; [{len(node)}] appends one)")
        if step == len(node):
            node.append(None if nxt is None else [] if isinstance(nxt, int) else {})
            return node[step], True
        return node[step], False
    if not isinstance(node, dict):
        raise ScenarioError(where, "", f"{format_path(at) or 'the scenario'} is {_kind(node)}, not a mapping")
    if step not in node or (node[step] is None and nxt is not None):
        node[step] = None if nxt is None else [] if isinstance(nxt, int) else {}
        return node[step], True
    return node[step], False


def apply_overrides(data: dict, overrides: Sequence[Override]) -> tuple[dict, tuple[Written, ...]]:
    """A copy of the raw scenario mapping ``data`` with ``overrides`` applied in order.

    Missing mappings on the way are created (``planner.decoupled.turn_in=true`` on a file
    without ``planner:``); a list index may be one past the end, which appends.

    Returns
    -------
    data : dict
        The new mapping (``data`` itself is not changed).
    written : tuple of Written
        Per override, the shallowest part it created or replaced, for error attribution.

    Raises
    ------
    ScenarioError
        A path that goes through a value that is not a mapping or list, or an index past the end.
    """
    out = copy.deepcopy(data)
    written: list[Written] = []
    for o in overrides:
        node: Any = out
        created_at: tuple[Step, ...] | None = None
        for i, step in enumerate(o.path[:-1]):
            node, created = _descend(node, step, o.path[i + 1], o, o.path[:i])
            if created and created_at is None:
                created_at = o.path[:i + 1]
        last = o.path[-1]
        parent = o.path[:-1]
        _descend(node, last, None, o, parent)
        node[last] = copy.deepcopy(o.value)
        written.append(Written(created_at or o.path, o.origin))
    return out, tuple(written)


def _steps(field: str) -> tuple[Step, ...] | None:
    try:
        return _parse_path(field, "", field)
    except ScenarioError:
        return None


def attribute(exc: ScenarioError, written: Sequence[Written]) -> ScenarioError:
    """``exc`` re-attributed to the override that wrote its field, else ``exc`` itself.

    A field at or below what an override wrote is the override's; so is a field above it
    (e.g. ``battlefield`` after ``--set battlefield[2]=-5``), except the whole scenario.
    The last override wins, as it does when applying them.
    """
    if not written or not exc.field:
        return exc
    field = _steps(exc.field)
    if field is None:
        return exc
    for w in reversed(written):
        n = min(len(field), len(w.path))
        if field[:n] == w.path[:n]:
            new = ScenarioError(_source(w.origin, exc.field), "", exc.message)
            new.field = exc.field
            return new
    return exc


def effective_text(text: str, source: str, overrides: Sequence[Override]) -> str:
    """The scenario as flown: ``text`` itself without overrides, else the overridden
    mapping as YAML under a comment naming the file and the overrides (stored in logs,
    so that a log still explains itself)."""
    if not overrides:
        return text
    data, _ = apply_overrides(strict_yaml.load(text), overrides)
    head = [f"# {source} with overrides:"] + [f"#   {o.origin} {o.text}" for o in overrides]
    return "\n".join(head) + "\n" + yaml.safe_dump(data, sort_keys=False, default_flow_style=None)


__all__ = ["Override", "Written", "apply_overrides", "as_overrides", "attribute", "effective_text",
           "format_path", "parse_override"]
