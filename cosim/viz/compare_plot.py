"""Figures of a comparison: per scenario, each planner's plan against what was flown
(like the thesis's Figures 8-21, with the flown tracks the thesis could not show), and a
summary chart of costs and deviations."""

from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np


def _mpl():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        from cosim.errors import InputError

        raise InputError("--plot", "", "needs matplotlib: pip install 'cosim[plot]'") from None
    return plt


def _draw_world(ax, scenario) -> None:  # noqa: ANN001
    from shapely.geometry import Polygon

    b = scenario.battlefield
    ax.add_patch(_rect(b))
    for z in scenario.nfz:
        poly: Polygon = z.geometry()
        x, y = poly.exterior.xy
        ax.fill(x, y, color="0.2", alpha=0.8, zorder=2)
    for t in scenario.threats:
        x, y = t.geometry().exterior.xy
        ax.plot(x, y, color="tab:red", lw=1, ls="--")
    for t in scenario.targets:
        ax.plot(*t.position_m, marker="x", color="darkgreen", ms=9, mew=2, zorder=5)
        ax.annotate(t.id, t.position_m, textcoords="offset points", xytext=(5, 4), color="darkgreen")
    pad = 0.08 * max(b.width_m, b.height_m)
    ax.set_xlim(b.xmin_m - pad, b.xmax_m + pad)
    ax.set_ylim(b.ymin_m - pad, b.ymax_m + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x east (m)")
    ax.set_ylabel("y north (m)")


def _rect(b):  # noqa: ANN001, ANN202
    from matplotlib.patches import Rectangle

    return Rectangle((b.xmin_m, b.ymin_m), b.width_m, b.height_m, fill=False, ec="0.5", lw=1)


def plot_comparison(rows: Sequence, out_dir: Path) -> list[Path]:  # noqa: ANN001
    """Write ``<scenario>.png`` per scenario and ``summary.png``; returns the files."""
    plt = _mpl()
    out_dir.mkdir(parents=True, exist_ok=True)
    files: list[Path] = []
    by: dict[str, list] = {}
    for r in rows:
        by.setdefault(r.scenario, []).append(r)
    colours = ["tab:blue", "tab:orange", "tab:purple", "tab:cyan", "tab:olive", "tab:brown"]
    for sc_name, rs in by.items():
        fig, axes = plt.subplots(1, len(rs), figsize=(6 * len(rs), 5.5), squeeze=False)
        for ax, r in zip(axes[0], rs):
            if r.plan is None:
                ax.set_title(f"{sc_name} {r.planner}: no plan")
                continue
            _draw_world(ax, r.scenario_record)
            for k, (uid, up) in enumerate(r.plan.uavs.items()):
                c = colours[k % len(colours)]
                wp = np.asarray(up.waypoints_m)
                ax.plot(wp[:, 0], wp[:, 1], color=c, lw=1.5, ls=":", marker="." if r.planner == "combined" else None,
                        label=f"{uid} planned")
                if r.flight is not None and uid in r.flight.uavs:
                    xy = r.flight.uavs[uid].track.xy_m
                    ax.plot(xy[:, 0], xy[:, 1], color=c, lw=1.2, label=f"{uid} flown")
            title = f"{sc_name}, {r.planner}: planned {r.cost_m:.1f} m"
            if r.flown is not None:
                title += f", flown {r.flown.flown_m:.1f} m, xtrack max {r.flown.xtrack_max_m:.1f} m"
            ax.set_title(title, fontsize=9)
            ax.legend(fontsize=7, loc="upper left")
        fig.tight_layout()
        f = out_dir / f"{sc_name}.png"
        fig.savefig(f, dpi=110)
        plt.close(fig)
        files.append(f)
    files.append(_summary(plt, rows, out_dir))
    return files


def _summary(plt, rows: Sequence, out_dir: Path) -> Path:  # noqa: ANN001
    scen = list(dict.fromkeys(r.scenario for r in rows))
    x = np.arange(len(scen))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.5))
    width = 0.2
    for k, (planner, attr, hatch) in enumerate([("decoupled", "thesis_cost_m", "//"), ("decoupled", "cost_m", ""),
                                                 ("combined", "thesis_cost_m", "//"), ("combined", "cost_m", "")]):
        vals = []
        for s in scen:
            r = next((r for r in rows if r.scenario == s and r.planner == planner), None)
            v = getattr(r, attr) if r is not None else None
            vals.append(np.nan if v is None else v)
        label = f"{planner} {'thesis' if attr.startswith('thesis') else 'cosim'}"
        a1.bar(x + (k - 1.5) * width, vals, width, label=label, hatch=hatch,
               color="tab:blue" if planner == "decoupled" else "tab:orange", alpha=0.6 if hatch else 1.0)
    a1.set_xticks(x, scen)
    a1.set_ylabel("mission cost (m)")
    a1.set_title("Table 3: planned mission cost")
    a1.legend(fontsize=8)
    for k, planner in enumerate(("decoupled", "combined")):
        vals = []
        for s in scen:
            r = next((r for r in rows if r.scenario == s and r.planner == planner), None)
            vals.append(np.nan if r is None or r.flown is None else r.flown.xtrack_max_m)
        a2.bar(x + (k - 0.5) * 0.35, vals, 0.35, label=planner)
    a2.set_xticks(x, scen)
    a2.set_ylabel("max cross-track error flown (m)")
    a2.set_title("Flown in JSBSim: deviation from the plan")
    a2.legend(fontsize=8)
    fig.tight_layout()
    f = out_dir / "summary.png"
    fig.savefig(f, dpi=110)
    plt.close(fig)
    return f
