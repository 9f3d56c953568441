"""``cosim bench``: every speed target, measured side by side in one process.

Each module here measures one part and returns a dict::

    {"name": str, "rows": [dict, ...], "targets": [{"what", "value", "limit", "ok"}, ...]}

Targets compare quantities measured in the same run (ratios where the machine's speed
would otherwise decide), never against a timed unit test.
"""

from __future__ import annotations

import importlib
import math
from typing import Any, Sequence

#: benchmark name -> module
BENCHMARKS = {
    "decoupled": "cosim.bench.decoupled",
    "combined": "cosim.bench.combined",
    "planners": "cosim.bench.planners",
    "flight": "cosim.bench.flight",
    "guidance": "cosim.bench.guidance",
    "record": "cosim.bench.record",
    "cosim": "cosim.bench.cosim_loop",
    "sweep": "cosim.bench.sweep",
}


def run_benchmarks(*, quick: bool = False, only: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """Run the benchmarks (all, or those named in ``only``), in :data:`BENCHMARKS` order."""
    from cosim.errors import InputError

    names = list(BENCHMARKS) if not only else list(only)
    for n in names:
        if n not in BENCHMARKS:
            raise InputError("--only", "", f"unknown benchmark '{n}'; known: {', '.join(BENCHMARKS)}")
    results = []
    for n in names:
        mod = importlib.import_module(BENCHMARKS[n])
        r = mod.run(quick=quick)
        r.setdefault("key", n)
        results.append(_finite(r))
    return results


def _finite(obj: Any) -> Any:
    """``obj`` with every non-finite float as None: a target not reached in a run (an
    unsolved case's time) has no value, and JSON has no infinity."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_finite(v) for v in obj]
    return obj


def format_results(results: list[dict[str, Any]]) -> str:
    lines = []
    for r in results:
        lines.append(f"== {r['name']}")
        for row in r.get("rows", []):
            lines.append("   " + ", ".join(f"{k}={_fmt(v)}" for k, v in row.items()))
        for t in r.get("targets", []):
            mark = "ok  " if t.get("ok") else "MISS"
            cmp = t.get("cmp", "limit")
            lines.append(f"   [{mark}] {t['what']}: {_fmt(t.get('value'))} ({cmp} {_fmt(t.get('limit'))})")
    return "\n".join(lines)


def _fmt(v: Any) -> str:
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)
