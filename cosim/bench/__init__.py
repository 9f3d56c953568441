"""``cosim bench``: every speed target, measured side by side in one process.

Each module here measures one part and returns a dict::

    {"name": str, "rows": [dict, ...], "targets": [{"what", "value", "limit", "ok"}, ...]}

Targets compare quantities measured in the same run (ratios where the machine's speed
would otherwise decide), never against a timed unit test.
"""

from __future__ import annotations

import importlib
from typing import Any, Sequence

#: benchmark name -> module
BENCHMARKS = {
    "decoupled": "cosim.bench.decoupled",
    "combined": "cosim.bench.combined",
    "flight": "cosim.bench.flight",
    "record": "cosim.bench.record",
    "cosim": "cosim.bench.cosim_loop",
    "sweep": "cosim.bench.sweep",
}


def run_benchmarks(*, quick: bool = False, only: Sequence[str] | None = None) -> list[dict[str, Any]]:
    """Run the benchmarks (all, or those named in ``only``) and the cross-checks between them."""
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
        results.append(r)
    by_key = {r["key"]: r for r in results}
    if "decoupled" in by_key and "combined" in by_key:
        results.append(_planner_ratio(by_key["decoupled"], by_key["combined"]))
    return results


def _planner_ratio(dec: dict, comb: dict) -> dict:
    """The thesis found the decoupled planner 7.8x slower; the target reverses that (< 1/4)."""
    import re
    import statistics

    thesis = re.compile(r"^(thesis )?s[1-5]$")
    d_times = [r["median_s"] for r in dec["rows"] if thesis.match(str(r.get("case", "")))]
    c_times = [r["solve_s"] for r in comb["rows"]
               if r.get("formulation") == "thesis" and thesis.match(str(r.get("case", ""))) and "solve_s" in r]
    d = statistics.median(d_times) if d_times else None
    c = statistics.median(c_times) if c_times else None
    ratio = d / c if d is not None and c else None
    return {"key": "planners", "name": "decoupled vs combined on s1-s5",
            "rows": [{"decoupled_median_s": d, "combined_median_s": c, "ratio": ratio}],
            "targets": [{"what": "decoupled / combined planning time on s1-s5", "value": ratio,
                         "limit": 0.25, "cmp": "<", "ok": ratio is not None and ratio < 0.25}]}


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
    if isinstance(v, float):
        return f"{v:.4g}"
    return str(v)
