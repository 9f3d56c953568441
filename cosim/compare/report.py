"""Text, Markdown and JSON forms of a comparison: the thesis's Tables 3 and 4 and the flights,
or the variants' head-to-head table."""

from __future__ import annotations

from typing import Any, Sequence

from cosim.compare.figures import FIGURES, shown
from cosim.compare.run import ComparisonRow
from cosim.compare.thesis import REPRODUCED_TOLERANCE_M
from cosim.compare.variants import VARIANTS


def _by(rows: Sequence[ComparisonRow]) -> dict[str, dict[str, ComparisonRow]]:
    out: dict[str, dict[str, ComparisonRow]] = {}
    for r in rows:
        out.setdefault(r.scenario, {})[r.planner] = r
    return out


def _f(v: float | None, nd: int = 1) -> str:
    return "-" if v is None else f"{v:.{nd}f}"


Table = tuple[str, list[str], list[list[str]]]


def variant_table(rows: Sequence[ComparisonRow]) -> Table:
    """One row per scenario, planner and variant, one column per figure."""
    head = ["scenario", "planner", "variant"] + [f.label for f in FIGURES] + ["status"]
    body = [[r.scenario, r.planner, r.variant]
            + [shown(f, (r.figures or {}).get(f.key)) for f in FIGURES] + [r.flight_status]
            for r in rows]
    return ("Thesis versus improved" if {r.variant for r in rows} == {"thesis", "improved"}
            else "Variants", head, body)


def variant_notes(rows: Sequence[ComparisonRow]) -> list[str]:
    out = [f"{name}: {v.what} ({', '.join(v.sets + tuple(f'{k} = the envelope’s {a}' for k, a in v.from_envelope))})"
           for name, v in VARIANTS.items() if any(r.variant == name for r in rows)]
    out.append("Cost: planned mission cost (Table 3's measure); plan s: the planner's median time (this "
               "machine, wall clock); flown m: summed over UAVs; xt: cross-track error from the planned path, "
               "m, while capturing it after release and while tracking it (max over UAVs); NFZ in and threat "
               "s: summed over UAVs; miss max: worst closest approach to a target; t-err: flown against "
               "planned position at each planned time step (plans with time steps); arrival err: worst "
               "|flown − planned| arrival time; sep min: closest approach of two flown UAVs. "
               "capture s \"never\": a UAV never settled on its path (its tracking figures are then "
               "left out); —: not reported by this flight or plan, or no UAV reached that phase.")
    out.extend(f"{r.scenario} {r.label}: {r.reason}" for r in rows if r.reason)
    return out


def tables(rows: Sequence[ComparisonRow]) -> list[Table]:
    """(title, header, rows) of each table."""
    if any(r.variant for r in rows):
        return [variant_table(rows)]
    by = _by(rows)
    t3, t4, t5 = [], [], []
    for sc, d in by.items():
        dec, com = d.get("decoupled"), d.get("combined")
        rng = com.cost_range_m if com else None
        t3.append([sc, _f(dec.thesis_cost_m if dec else None), _f(dec.cost_m if dec else None),
                   _f(com.thesis_cost_m if com else None), _f(com.cost_m if com else None),
                   f"{rng[0]:.1f}-{rng[1]:.1f}" if rng else "-",
                   _f(dec.thesis_cost_m - com.thesis_cost_m if dec and com and dec.thesis_cost_m is not None
                      and com.thesis_cost_m is not None else None),
                   _f(dec.cost_m - com.cost_m if dec and com and dec.cost_m is not None
                      and com.cost_m is not None else None),
                   "yes" if dec and dec.reproduced else "no" if dec and dec.reproduced is False else "-",
                   "yes" if com and com.reproduced else "no" if com and com.reproduced is False else "-"])
        ratio_thesis = (dec.thesis_time_s / com.thesis_time_s if dec and com and dec.thesis_time_s
                        and com.thesis_time_s else None)
        ratio = dec.solve_s / com.solve_s if dec and com and dec.solve_s and com.solve_s else None
        t4.append([sc, _f(dec.thesis_time_s if dec else None, 3), _f(dec.solve_s if dec else None, 4),
                   _f(com.thesis_time_s if com else None, 3), _f(com.solve_s if com else None, 4),
                   _f(ratio_thesis, 2), _f(ratio, 2)])
        for r in (dec, com):
            if r is not None and r.flown is not None:
                fl = r.flown
                bad = sorted({s for s in fl.statuses.values() if s != "done"})
                t5.append([sc, r.planner, _f(r.cost_m), _f(fl.flown_m), _f(fl.xtrack_max_m, 2), _f(fl.xtrack_mean_m, 2),
                           str(fl.nfz_incursions), _f(fl.nfz_depth_max_m, 2), _f(fl.threat_time_s, 2),
                           _f(fl.target_miss_max_m, 2), _f(fl.complete_s, 2), ", ".join(bad) or "done"])
    out = [
        ("Table 3: mission cost (m)",
         ["scenario", "partial thesis", "partial cosim", "combined thesis", "combined cosim",
          "combined range", "diff thesis", "diff cosim", "partial repr.", "combined repr."], t3),
        ("Table 4: planning time (s)",
         ["scenario", "partial thesis", "partial cosim", "combined thesis", "combined cosim",
          "ratio thesis", "ratio cosim"], t4),
    ]
    if t5:
        out.append(("Flown (JSBSim): what the thesis could not measure",
                    ["scenario", "planner", "planned m", "flown m", "xtrack max", "xtrack mean", "NFZ in",
                     "NFZ depth", "threat s", "miss max", "complete s", "status"], t5))
    return out


def notes(rows: Sequence[ComparisonRow]) -> list[str]:
    if any(r.variant for r in rows):
        return variant_notes(rows)
    dec = [r for r in rows if r.planner == "decoupled" and r.reproduced is not None]
    com = [r for r in rows if r.planner == "combined" and r.reproduced is not None]
    out = []
    if dec:
        ok = [r.scenario for r in dec if r.reproduced]
        out.append(f"Partial (decoupled) costs reproduced within {REPRODUCED_TOLERANCE_M} m of Table 3: "
                   f"{', '.join(ok) or 'none'} of {', '.join(r.scenario for r in dec)}. Scenarios 1, 2, 3 and 5 use "
                   "reconstructed UAV values (Appendix D is partly illegible; see each scenario file).")
    if com:
        ok = [r.scenario for r in com if r.reproduced]
        out.append(f"Combined costs consistent with Table 3 (thesis value within the range of equally optimal "
                   f"solutions, ±{REPRODUCED_TOLERANCE_M} m): {', '.join(ok) or 'none'}.")
        out.append("The combined MILP minimises the completion time in steps, not the path length: many solutions "
                   "share the optimal objective and their lengths differ. The thesis's combined costs are one "
                   "arbitrary pick among them; 'combined range' is the span of lengths of the equally optimal "
                   "solutions HiGHS returned under 12 random seeds (a lower bound on the true span).")
    out.append("Table 4's thesis times were measured on a Pentium 4 (MATLAB, student AMPL/CPLEX); only the "
               "ratio between the planners compares across machines.")
    for r in rows:
        if r.reason:
            out.append(f"{r.scenario} {r.planner}: {r.reason}")
    return out


def format_text(rows: Sequence[ComparisonRow]) -> str:
    parts = []
    for title, head, body in tables(rows):
        widths = [max(len(h), *(len(b[i]) for b in body)) if body else len(h) for i, h in enumerate(head)]
        parts.append(title)
        parts.append("  ".join(h.rjust(w) for h, w in zip(head, widths, strict=True)))
        parts.extend("  ".join(c.rjust(w) for c, w in zip(b, widths, strict=True)) for b in body)
        parts.append("")
    parts.extend(f"- {n}" for n in notes(rows))
    return "\n".join(parts)


def _markdown(rows: Sequence[ComparisonRow], heading: str) -> list[str]:
    parts: list[str] = []
    for title, head, body in tables(rows):
        parts += [heading.format(title), "", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        parts += ["| " + " | ".join(b) + " |" for b in body]
        parts.append("")
    return parts + [heading.format("Notes"), ""] + [f"- {n}" for n in notes(rows)] + [""]


def format_markdown(rows: Sequence[ComparisonRow]) -> str:
    return "\n".join(["# cosim comparison", ""] + _markdown(rows, "## {}"))


#: A Markdown file holding this pair of lines gets only the text between them replaced (e.g.
#: the README's table, so that it is the command's output, not typed in).
BLOCK_BEGIN, BLOCK_END = "<!-- cosim compare: begin -->", "<!-- cosim compare: end -->"


def splice_markdown(existing: str, rows: Sequence[ComparisonRow]) -> str | None:
    """``existing`` with the text between :data:`BLOCK_BEGIN` and :data:`BLOCK_END` replaced
    by the tables and notes; ``None`` when it has no such block."""
    start, end = existing.find(BLOCK_BEGIN), existing.find(BLOCK_END)
    if start < 0 or end < start:
        return None
    block = "\n".join(_markdown(rows, "**{}**"))
    return existing[:start + len(BLOCK_BEGIN)] + "\n\n" + block + "\n" + existing[end:]


def to_json(rows: Sequence[ComparisonRow]) -> dict[str, Any]:
    return {"rows": [r.to_json() for r in rows], "notes": notes(rows)}
