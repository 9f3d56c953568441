"""``cosim compare SCENARIO... [--fly] [--variants thesis,improved]``: both planners, side by side with
the thesis's tables, or head to head under named variants."""

from __future__ import annotations

import argparse
from pathlib import Path

from cosim.cli._common import add_set_option, positive_int, print_json, progress
from cosim.errors import EXIT_OK


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("compare", help="compare both planners on scenarios, with the thesis's tables",
                       description="Run both planners on each scenario and print the thesis's Table 3 "
                                   "(mission cost) and Table 4 (planning time) beside the published values; "
                                   "with --fly, also what the aircraft actually flew. With --variants, each "
                                   "planner under each named variant instead, in one table.")
    p.add_argument("scenarios", metavar="SCENARIO", nargs="+", help="scenario YAML files")
    p.add_argument("--fly", action="store_true", help="fly every plan in JSBSim and measure it")
    p.add_argument("--json", action="store_true", help="print the comparison as JSON")
    p.add_argument("--markdown", metavar="FILE",
                   help="write the tables as Markdown (into a file holding a '<!-- cosim compare: begin -->' "
                        "... end block, only that block is replaced)")
    p.add_argument("--plot", metavar="DIR", help="write per-scenario figures and a summary chart")
    p.add_argument("--repeats", type=positive_int, default=5, help="planning repeats for the timing median")
    p.add_argument("--nfz-policy", choices=("crash", "fly-through"), default="fly-through",
                   help="flights fly through zones (default) so incursions are measured whole")
    p.add_argument("--out", metavar="DIR", help="record each flight's MCAP log in DIR")
    p.add_argument("--variants", metavar="NAMES", type=_variants,
                   help="comma-separated variants compared head to head instead of the thesis's tables: "
                        + "; ".join(f"{k}: {v.what}" for k, v in _known().items()))
    add_set_option(p)
    return p


def _known() -> dict:
    from cosim.compare.variants import VARIANTS

    return VARIANTS


def _variants(text: str) -> tuple[str, ...]:
    from cosim.compare.variants import parse_variants

    return parse_variants(text)


def run(args: argparse.Namespace) -> int:
    from cosim.compare import compare_scenarios
    from cosim.compare.report import format_markdown, format_text, splice_markdown, to_json

    rows = compare_scenarios(args.scenarios, fly=args.fly, repeats=args.repeats, nfz_policy=args.nfz_policy,
                             out_dir=Path(args.out) if args.out else None,
                             on_progress=None if args.json else progress, variants=args.variants or (),
                             overrides=args.overrides)
    if args.markdown:
        md = Path(args.markdown)
        old = md.read_text(encoding="utf-8") if md.is_file() else ""
        md.write_text(splice_markdown(old, rows) or format_markdown(rows), encoding="utf-8")
    if args.plot:
        from cosim.viz.compare_plot import plot_comparison

        plot_comparison(rows, Path(args.plot))
    if args.json:
        print_json(to_json(rows))
    else:
        print(format_text(rows))
    return EXIT_OK
