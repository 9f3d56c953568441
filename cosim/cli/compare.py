"""``cosim compare SCENARIO... [--fly] [--variants thesis,improved]``: both planners, side by side with
the thesis's tables, or head to head under named variants."""

from __future__ import annotations

import argparse
from pathlib import Path

from cosim.cli._common import add_set_option, positive_int, print_json, progress, require_plotting, writable_folder
from cosim.errors import EXIT_OK, InputError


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
    p.add_argument("--force", action="store_true", help="overwrite the figures --plot finds in DIR")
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


def _markdown_target(text: str) -> Path:
    """The ``--markdown`` file, checked before any work: its folder exists, and an existing file
    holds the block to replace (a file without one is the user's and is never written over)."""
    from cosim.compare.report import BLOCK_BEGIN, BLOCK_END

    md = Path(text)
    if not md.parent.is_dir():
        raise InputError("--markdown", "", f"{md.parent}: no such folder")
    if md.is_dir():
        raise InputError("--markdown", "", f"{md}: is a folder")
    if md.exists():
        try:
            old = md.read_text(encoding="utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise InputError("--markdown", "", f"{md}: cannot be read ({exc})") from None
        if not _has_block(old):
            raise InputError("--markdown", "", f"{md}: exists and holds no '{BLOCK_BEGIN}' ... '{BLOCK_END}' "
                                               "block to replace; name a new file or add the two lines")
    return md


def _plot_folder(args: argparse.Namespace) -> Path:
    """The ``--plot`` folder, checked before any work: the figures it would write over (one
    per scenario, by name, and ``summary.png``) only with ``--force``, as ``plan --plot``."""
    from cosim.scenario import load_scenario

    folder = writable_folder(args.plot, "--plot")
    names = [f"{load_scenario(p, overrides=args.overrides).name}.png" for p in args.scenarios] + ["summary.png"]
    taken = sorted({n for n in names if (folder / n).exists()})
    if taken and not args.force:
        raise InputError("--plot", "", f"{folder}: already holds {', '.join(taken)}; give --force to overwrite "
                                       "them, or another folder")
    return folder


def _has_block(text: str) -> bool:
    from cosim.compare.report import BLOCK_BEGIN, BLOCK_END

    start = text.find(BLOCK_BEGIN)
    return start >= 0 and text.find(BLOCK_END) > start


def _write_markdown(md: Path, rows: list) -> None:
    """Replace the block in ``md`` (read again: it may have been edited during the run), or
    write a new file."""
    from cosim.compare.report import format_markdown, splice_markdown

    try:
        if md.exists():
            text = splice_markdown(md.read_text(encoding="utf-8"), rows)
            if text is None:
                raise InputError("--markdown", "", f"{md}: its block was removed during the run; not written")
        else:
            text = format_markdown(rows)
        md.write_text(text, encoding="utf-8")
    except OSError as exc:
        raise InputError("--markdown", "", f"{md}: cannot be written ({exc.strerror or exc})") from None


def run(args: argparse.Namespace) -> int:
    from cosim.compare import compare_scenarios
    from cosim.compare.report import format_text, to_json

    # Every output is checked before the (long) comparison runs.
    md = _markdown_target(args.markdown) if args.markdown else None
    if args.plot:
        require_plotting()
    plots = _plot_folder(args) if args.plot else None
    out_dir = writable_folder(args.out, "--out") if args.out else None
    rows = compare_scenarios(args.scenarios, fly=args.fly, repeats=args.repeats, nfz_policy=args.nfz_policy,
                             out_dir=out_dir, on_progress=None if args.json else progress,
                             variants=args.variants or (), overrides=args.overrides)
    if md is not None:
        _write_markdown(md, rows)
    if plots is not None:
        from cosim.viz.compare_plot import plot_comparison

        plot_comparison(rows, plots)
    if args.json:
        print_json(to_json(rows))
    else:
        print(format_text(rows))
    return EXIT_OK
