"""The package's shape: no import cycles, and lower layers never import higher ones.

Every module of ``cosim/`` is parsed with :mod:`ast`; every import counts, at module level,
inside functions and under ``TYPE_CHECKING`` alike (a cycle hidden in a function is still a
cycle). The data flows scenario -> planners -> flight -> sim -> record, and the layers of
:data:`LAYERS` follow it.
"""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

PACKAGE = Path(__file__).resolve().parents[1] / "cosim"

#: The layers, lowest first. A module may import its own layer and the layers below it.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("cosim._version", "cosim.errors", "cosim.geo", "cosim.physics"),
    ("cosim.scenario",),
    ("cosim.planners",),
    ("cosim.flight",),
    ("cosim.sim",),
    ("cosim.record",),
    # Running a co-simulation wires the loop to its recorder, so it sits above both.
    ("cosim.sim.run",),
    ("cosim.compare", "cosim.sweep", "cosim.viz"),
    ("cosim.testing", "cosim.bench"),
    # The Python API (and the package's lazy re-export of it) sits where the CLI does.
    ("cosim", "cosim.api"),
    ("cosim.cli",),
)


def module_names(root: Path = PACKAGE) -> dict[str, Path]:
    """Dotted name -> file of every module of the package (packages by their ``__init__``)."""
    out = {}
    for path in sorted(root.rglob("*.py")):
        parts = list(path.relative_to(root.parent).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _resolve(name: str, modules: dict[str, Path]) -> str | None:
    """The module of the package an imported name lives in (``a.b.c`` -> ``a.b`` if ``c`` is
    a name in module ``a.b``), or ``None`` outside the package."""
    while name and name not in modules:
        name = name.rpartition(".")[0]
    return name or None


def imports_of(module: str, path: Path, modules: dict[str, Path]) -> set[str]:
    """The package's modules that ``module`` imports anywhere in its file."""
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    found: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                up = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                base = ".".join(up + ([base] if base else []))
            # ``from a import b``: b may be a module of a, or a name defined in a.
            targets = [f"{base}.{a.name}" for a in node.names]
        else:
            continue
        for t in targets:
            m = _resolve(t, modules)
            if m is not None and m != module:
                found.add(m)
    return found


def import_graph(root: Path = PACKAGE) -> dict[str, set[str]]:
    modules = module_names(root)
    return {m: imports_of(m, p, modules) for m, p in modules.items()}


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module, and self-imports."""
    names = sorted(graph)
    index = {m: i for i, m in enumerate(names)}
    edges = [(index[a], index[b]) for a in names for b in graph[a]]
    rows, cols = (list(x) for x in zip(*edges, strict=True)) if edges else ([], [])
    adj = csr_matrix((np.ones(len(edges)), (rows, cols)), shape=(len(names), len(names)))
    _, label = connected_components(adj, directed=True, connection="strong")
    comps: dict[int, list[str]] = {}
    for m, c in zip(names, label, strict=True):
        comps.setdefault(int(c), []).append(m)
    return sorted(c for c in comps.values() if len(c) > 1 or c[0] in graph[c[0]])


def layer_of(module: str) -> int:
    """Index in :data:`LAYERS` of the most specific prefix naming ``module``."""
    best, best_len = None, -1
    for i, names in enumerate(LAYERS):
        for n in names:
            if (module == n or module.startswith(n + ".")) and len(n) > best_len:
                best, best_len = i, len(n)
    if best is None:
        raise AssertionError(f"{module} is in no layer of LAYERS")
    return best


def layer_violations(graph: dict[str, set[str]]) -> list[str]:
    return sorted(f"{a} ({LAYERS[layer_of(a)][0]}) imports {b} ({LAYERS[layer_of(b)][0]})"
                  for a, bs in graph.items() for b in bs if layer_of(b) > layer_of(a))


def test_the_package_has_no_import_cycle():
    found = cycles(import_graph())
    assert not found, "import cycles: " + "; ".join(" <-> ".join(c) for c in found)


def test_lower_layers_never_import_higher_ones():
    assert layer_violations(import_graph()) == []


def test_every_module_is_in_a_layer():
    for m in module_names():
        layer_of(m)


# -- the checks themselves catch what they must -------------------------------------------
def _package(tmp_path: Path, files: dict[str, str]) -> Path:
    root = tmp_path / "cosim"
    for rel, text in {"__init__.py": "", **files}.items():
        p = root / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    return root


@pytest.mark.parametrize("where", ["module level", "in a function", "under TYPE_CHECKING", "relative"])
def test_a_cycle_is_found_wherever_the_import_hides(tmp_path, where):
    back = {
        "module level": "from cosim.sim.loop import CoSimulation\n",
        "in a function": "def f():\n    from cosim.sim import loop\n    return loop\n",
        "under TYPE_CHECKING": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n"
                               "    from cosim.sim.loop import CoSimulation\n",
        "relative": "from .loop import CoSimulation\n",
    }[where]
    root = _package(tmp_path, {"sim/__init__.py": "", "sim/loop.py": "from cosim.sim.mission import M\n",
                               "sim/mission.py": back})
    assert cycles(import_graph(root)) == [["cosim.sim.loop", "cosim.sim.mission"]]


def test_an_acyclic_package_has_no_cycle(tmp_path):
    root = _package(tmp_path, {"sim/__init__.py": "", "sim/loop.py": "from cosim.sim import mission\n",
                               "sim/mission.py": "import math\nfrom cosim.scenario.model import S\n",
                               "scenario/__init__.py": "", "scenario/model.py": "S = 1\n"})
    graph = import_graph(root)
    assert graph["cosim.sim.loop"] == {"cosim.sim.mission"}
    assert graph["cosim.sim.mission"] == {"cosim.scenario.model"}
    assert cycles(graph) == []


def test_an_upward_import_is_a_layer_violation():
    graph = {"cosim.scenario.model": {"cosim.flight.wind"}, "cosim.flight.wind": set(),
             "cosim.sim.run": {"cosim.record.writer"}, "cosim.record.writer": {"cosim.sim.sample"},
             "cosim.sim.sample": set()}
    assert layer_violations(graph) == [
        "cosim.scenario.model (cosim.scenario) imports cosim.flight.wind (cosim.flight)"]
