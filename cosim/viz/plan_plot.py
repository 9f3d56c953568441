"""Plot a plan like the thesis's Figures 3-5 and 8: field, zones (true and inflated), threat
ranges, the Voronoi roadmap, every candidate path and the chosen ones.

matplotlib is the ``plot`` extra, so it is imported only when a plot is drawn. The plot reads
only the scenario and the plan (its ``details``): plotting never runs the planner.
"""

from __future__ import annotations

from pathlib import Path as FsPath
from typing import Any

import numpy as np

from cosim.errors import CosimError
from cosim.planners.plan import Plan
from cosim.scenario.model import CircleZone, Scenario

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink",
            "tab:olive", "tab:cyan")


def _pyplot() -> Any:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise CosimError("plotting needs matplotlib (pip install 'cosim[plot]')") from None
    return plt


def _draw_objects(ax: Any, scenario: Scenario, inflate: float) -> None:
    bf = scenario.battlefield
    ax.add_patch(_rect(bf))
    for z in scenario.nfz:
        true = np.asarray(z.geometry(1.0).exterior.coords)
        infl = np.asarray(z.geometry(inflate).exterior.coords)
        ax.fill(true[:, 0], true[:, 1], color="0.35", alpha=0.8, lw=0)
        ax.plot(infl[:, 0], infl[:, 1], color="0.35", lw=0.8, ls="--")
        c = z.center_m if isinstance(z, CircleZone) else z.site_m
        ax.annotate(z.id, c, fontsize=7, ha="center", va="center", color="white")
    for t in scenario.threats:
        th = np.asarray(t.geometry(1.0).exterior.coords)
        ti = np.asarray(t.geometry(inflate).exterior.coords)
        ax.fill(th[:, 0], th[:, 1], color="red", alpha=0.12, lw=0)
        ax.plot(ti[:, 0], ti[:, 1], color="red", lw=0.6, ls=":")
        ax.plot(*t.position_m, "r*", ms=8)
        ax.annotate(f"{t.id} ({t.pok:.0%})", t.position_m, fontsize=7, color="red",
                    xytext=(4, 4), textcoords="offset points")
    for u in scenario.uavs:
        ax.plot(*u.position_m, "k^", ms=7)
        v = np.asarray(u.velocity_mps) / max(u.speed_mps, 1e-9) * 0.06 * bf.diagonal_m
        ax.arrow(u.position_m[0], u.position_m[1], v[0], v[1], width=0.002 * bf.diagonal_m,
                 color="k", length_includes_head=True)
        ax.annotate(u.id, u.position_m, fontsize=7, xytext=(4, -10), textcoords="offset points")
    for t in scenario.targets:
        ax.plot(*t.position_m, "gs", ms=7, mfc="none", mew=1.5)
        ax.annotate(t.id, t.position_m, fontsize=7, color="green", xytext=(4, 4),
                    textcoords="offset points")
    ax.plot(*scenario.home_m, "kP", ms=7)


def _rect(bf: Any) -> Any:
    from matplotlib.patches import Rectangle

    return Rectangle((bf.xmin_m, bf.ymin_m), bf.width_m, bf.height_m, fill=False, ec="k", lw=1.0)


def _draw_roadmap(ax: Any, details: dict) -> None:
    rm = details.get("roadmap")
    if not rm:
        return
    nodes = np.asarray(rm["nodes"], dtype=float).reshape(-1, 2)
    for (i, j) in rm["graph_edges"]:
        ax.plot(nodes[[i, j], 0], nodes[[i, j], 1], color="0.75", lw=0.5, zorder=0)
    v = np.asarray(rm["vertices"], dtype=float).reshape(-1, 2)
    ax.plot(v[:, 0], v[:, 1], ".", color="0.6", ms=2, zorder=0)


def _draw_candidates(ax: Any, plan: Plan, details: dict) -> None:
    colour = {uid: _COLOURS[k % len(_COLOURS)] for k, uid in enumerate(plan.uavs)}
    for c in details.get("candidates", []):
        col = colour.get(c.get("from"), "tab:gray")
        if c.get("raw"):
            r = np.asarray(c["raw"], dtype=float)
            ax.plot(r[:, 0], r[:, 1], color=col, lw=0.6, alpha=0.45, ls="--")
        if c.get("filleted"):
            w = np.asarray(c["filleted"], dtype=float)
            ax.plot(w[:, 0], w[:, 1], color=col, lw=1.0, alpha=0.8)


def _draw_chosen(ax: Any, plan: Plan, details: dict) -> None:
    steps = details.get("steps")
    for k, (uid, up) in enumerate(plan.uavs.items()):
        col = _COLOURS[k % len(_COLOURS)]
        w = np.asarray(up.waypoints_m, dtype=float).reshape(-1, 2)
        label = f"{uid}: {', '.join(up.targets) or 'home'} ({up.length_m:.1f} m)"
        ax.plot(w[:, 0], w[:, 1], color=col, lw=1.8, label=label)
        pts = np.asarray(steps[uid], dtype=float).reshape(-1, 2) if steps and uid in steps else w
        ax.plot(pts[:, 0], pts[:, 1], "o", color=col, ms=2.5)
        if up.return_path is not None and up.targets:
            r = up.return_path.waypoints(1.0)
            ax.plot(r[:, 0], r[:, 1], color=col, lw=0.9, ls=":")


def plot_plan(scenario: Scenario, plan: Plan, path_png: str | FsPath) -> FsPath:
    """Draw ``plan`` over ``scenario`` and save it as a PNG.

    Two panels: the roadmap with every candidate path (the thesis's Figures 3-4), and the
    chosen paths with their time-step points or waypoints (Figures 5 and 8). Candidates and
    the roadmap come from ``plan.details`` where the planner left them.

    Parameters
    ----------
    scenario : Scenario
    plan : Plan
    path_png : str or pathlib.Path
        Output file.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    plt = _pyplot()
    inflate = scenario.planner.decoupled.inflate
    details = dict(plan.details)
    fig, axes = plt.subplots(1, 2, figsize=(12, 6), constrained_layout=True)
    titles = ("roadmap, roadmap paths (dashed) and flyable candidates", "chosen paths")
    for ax, title in zip(axes, titles):
        _draw_objects(ax, scenario, inflate)
        ax.set_title(f"{scenario.name} ({plan.planner}): {title}", fontsize=9)
        ax.set_aspect("equal")
        ax.set_xlabel("x east (m)")
        ax.set_ylabel("y north (m)")
        ax.grid(True, lw=0.3)
    _draw_roadmap(axes[0], details)
    _draw_candidates(axes[0], plan, details)
    _draw_chosen(axes[1], plan, details)
    many = len(plan.uavs) > 8
    axes[1].legend(fontsize=5 if many else 7, ncol=2 if many else 1, title=f"cost {plan.cost_m:.1f} m",
                   title_fontsize=8, loc="upper left" if many else "best",
                   bbox_to_anchor=(1.01, 1.0) if many else None)
    bf = scenario.battlefield
    pad = 0.15 * max(bf.width_m, bf.height_m)
    for ax in axes:
        ax.set_xlim(bf.xmin_m - pad, bf.xmax_m + pad)
        ax.set_ylim(bf.ymin_m - pad, bf.ymax_m + pad)
    out = FsPath(path_png)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
