"""The battlefield as every figure draws it: one style, labels that do not collide, a legend.

:func:`draw_world` draws the field, the no-fly zones (true filled, inflated dashed), the
threat ranges, the targets, the UAV starts and the base, and returns a :class:`Labels` that
holds their names. Call :meth:`Labels.place` after everything else is drawn and the axes'
limits are set: each label then goes to the first of a ring of positions around its point
whose box overlaps no other label, no marker and no zone; the figures of s4 (uav2 beside
nfz1) and m1 (four UAVs at the base) are the cases that needed it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Sequence

import numpy as np

from cosim.errors import CosimError
from cosim.scenario.model import Scenario

UAV_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:pink",
               "tab:olive", "tab:cyan")
ZONE_COLOUR = "0.35"
THREAT_COLOUR = "tab:red"
TARGET_COLOUR = "darkgreen"
INCURSION_COLOUR = "red"

#: Label offsets tried, in points: rings of 8 directions, nearest first.
_RADII_PT = (5.0, 12.0, 22.0, 34.0)
_DIRECTIONS = ((1, 1), (1, -1), (-1, 1), (-1, -1), (1, 0), (-1, 0), (0, 1), (0, -1))
#: Clear space kept round a label, pixels.
_LABEL_PAD_PX = 2.0
#: Half size of the box a marker occupies, pixels.
_MARKER_HALF_PX = 5.0


def pyplot() -> Any:  # noqa: ANN401 - matplotlib.pyplot
    """matplotlib's pyplot on the Agg backend (matplotlib is the ``plot`` extra)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise CosimError("plotting needs matplotlib (pip install 'cosim[plot]')") from None
    return plt


def save_figure(fig: Any, path_png: str | Path, dpi: int = 110) -> Path:  # noqa: ANN401
    """Save ``fig`` as a PNG and close it; returns the file."""
    out = Path(path_png)
    fig.savefig(out, dpi=dpi)
    pyplot().close(fig)
    return out


@dataclass
class Labels:
    """Names to place beside their points once the axes are final (see :meth:`place`)."""

    ax: Any
    items: list[tuple[str, tuple[float, float], dict[str, Any]]] = field(default_factory=list)
    points: list[tuple[float, float]] = field(default_factory=list)
    zones: list[np.ndarray] = field(default_factory=list)

    def add(self, text: str, xy: Sequence[float], **style: Any) -> None:
        self.items.append((text, (float(xy[0]), float(xy[1])), style))
        self.points.append((float(xy[0]), float(xy[1])))

    def place(self) -> list[Any]:
        """Place every label; returns the annotations."""
        from shapely.geometry import Polygon, box

        ax = self.ax
        ax.apply_aspect()
        renderer = ax.figure.canvas.get_renderer()
        to_px = ax.transData.transform
        blocked = [Polygon(to_px(z)) for z in self.zones if len(z) >= 3]
        markers = [box(x - _MARKER_HALF_PX, y - _MARKER_HALF_PX, x + _MARKER_HALF_PX, y + _MARKER_HALF_PX)
                   for x, y in to_px(np.asarray(self.points, dtype=float).reshape(-1, 2))]
        placed: list[Any] = []
        out = []
        for text, xy, style in self.items:
            ann = ax.annotate(text, xy, textcoords="offset points", xytext=(0, 0), **style)
            best, best_cost = None, float("inf")
            for r in _RADII_PT:
                for dx, dy in _DIRECTIONS:
                    ann.xyann = (dx * r, dy * r)
                    ann.set_ha("left" if dx > 0 else "right" if dx < 0 else "center")
                    ann.set_va("bottom" if dy > 0 else "top" if dy < 0 else "center")
                    e = ann.get_window_extent(renderer)
                    b = box(e.x0 - _LABEL_PAD_PX, e.y0 - _LABEL_PAD_PX, e.x1 + _LABEL_PAD_PX, e.y1 + _LABEL_PAD_PX)
                    cost = sum(b.intersection(o).area for o in (*placed, *markers, *blocked))
                    if cost < best_cost:
                        best, best_cost = (ann.xyann, ann.get_ha(), ann.get_va(), b), cost
                    if cost == 0.0:
                        break
                if best_cost == 0.0:
                    break
            assert best is not None
            ann.xyann, ha, va, b = best
            ann.set_ha(ha)
            ann.set_va(va)
            placed.append(b)
            out.append(ann)
        return out


def _ring(geom: Any) -> np.ndarray:  # noqa: ANN401 - a shapely polygon
    return np.asarray(geom.exterior.coords, dtype=float)


def draw_world(ax: Any, scenario: Scenario, *, inflate: float | None = None,
               uav_starts: bool = True) -> Labels:
    """Draw ``scenario``'s objects on ``ax``; returns their labels, to :meth:`Labels.place` last.

    Parameters
    ----------
    ax : matplotlib Axes
    scenario : Scenario
    inflate : float, optional
        Also draw the planner's inflated zones and threat ranges (dashed, dotted).
    uav_starts : bool
        Draw each UAV's start and initial velocity.
    """
    from matplotlib.patches import Rectangle

    bf = scenario.battlefield
    labels = Labels(ax)
    ax.add_patch(Rectangle((bf.xmin_m, bf.ymin_m), bf.width_m, bf.height_m, fill=False, ec="k", lw=1.0))
    for z in scenario.nfz:
        true = _ring(z.geometry(1.0))
        ax.fill(true[:, 0], true[:, 1], color=ZONE_COLOUR, alpha=0.8, lw=0, zorder=2)
        if inflate is not None and inflate != 1.0:
            infl = _ring(z.geometry(inflate))
            ax.plot(infl[:, 0], infl[:, 1], color=ZONE_COLOUR, lw=0.8, ls="--")
        labels.zones.append(true)
        labels.add(z.id, z.site_m, fontsize=7, color="0.15")
    for t in scenario.threats:
        th = _ring(t.geometry(1.0))
        ax.fill(th[:, 0], th[:, 1], color=THREAT_COLOUR, alpha=0.12, lw=0)
        ax.plot(th[:, 0], th[:, 1], color=THREAT_COLOUR, lw=0.6)
        if inflate is not None and inflate != 1.0:
            ti = _ring(t.geometry(inflate))
            ax.plot(ti[:, 0], ti[:, 1], color=THREAT_COLOUR, lw=0.6, ls=":")
        ax.plot(*t.position_m, "*", color=THREAT_COLOUR, ms=8, zorder=5)
        labels.add(f"{t.id} ({t.pok:.0%})", t.position_m, fontsize=7, color=THREAT_COLOUR)
    for tg in scenario.targets:
        ax.plot(*tg.position_m, "s", color=TARGET_COLOUR, ms=7, mfc="none", mew=1.5, zorder=5)
        labels.add(tg.id, tg.position_m, fontsize=7, color=TARGET_COLOUR)
    if uav_starts:
        for u in scenario.uavs:
            ax.plot(*u.position_m, "k^", ms=7, zorder=6)
            v = np.asarray(u.velocity_mps) / max(u.speed_mps, 1e-9) * 0.06 * bf.diagonal_m
            ax.arrow(u.position_m[0], u.position_m[1], v[0], v[1], width=0.002 * bf.diagonal_m,
                     color="k", length_includes_head=True, zorder=6)
            labels.add(u.id, u.position_m, fontsize=7)
            labels.points.append((u.position_m[0] + float(v[0]), u.position_m[1] + float(v[1])))  # arrow tip
    ax.plot(*scenario.home_m, "kP", ms=7, zorder=6)
    labels.points.append((float(scenario.home_m[0]), float(scenario.home_m[1])))
    return labels


def set_field_limits(ax: Any, scenario: Scenario, pad_frac: float = 0.12) -> None:  # noqa: ANN401
    """Equal axes over the battlefield with a margin, labelled in metres."""
    bf = scenario.battlefield
    pad = pad_frac * max(bf.width_m, bf.height_m)
    ax.set_xlim(bf.xmin_m - pad, bf.xmax_m + pad)
    ax.set_ylim(bf.ymin_m - pad, bf.ymax_m + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x east (m)")
    ax.set_ylabel("y north (m)")


def symbol_handles(*, inflated: bool = False, incursion: bool = False) -> list[Any]:
    """Legend entries for the world's symbols (one legend for every figure)."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles = [
        Line2D([], [], marker="^", color="k", ls="none", label="UAV start (arrow: initial velocity)"),
        Line2D([], [], marker="s", color=TARGET_COLOUR, mfc="none", mew=1.5, ls="none", label="target"),
        Line2D([], [], marker="*", color=THREAT_COLOUR, ls="none", ms=8, label="threat (shaded: range, POK)"),
        Patch(color=ZONE_COLOUR, alpha=0.8, label="no-fly zone"),
        Line2D([], [], marker="P", color="k", ls="none", label="base / home"),
    ]
    if inflated:
        handles += [Line2D([], [], color=ZONE_COLOUR, ls="--", label="zone inflated for planning"),
                    Line2D([], [], color=THREAT_COLOUR, ls=":", label="threat range inflated")]
    if incursion:
        handles.append(Line2D([], [], color=INCURSION_COLOUR, lw=4, alpha=0.6, label="flown inside a no-fly zone"))
    return handles


def incursion_segments(scenario: Scenario, xy: np.ndarray) -> list[np.ndarray]:
    """Runs of consecutive track points inside a true no-fly zone."""
    inside = np.array([any(z.signed_distance_m((float(p[0]), float(p[1]))) < 0.0 for z in scenario.nfz)
                       for p in xy], dtype=bool)
    runs: list[np.ndarray] = []
    start = None
    for i, flag in enumerate([*inside, False]):
        if flag and start is None:
            start = i
        elif not flag and start is not None:
            runs.append(xy[max(start - 1, 0): i + 1])
            start = None
    return runs


def draw_incursions(ax: Any, scenario: Scenario, xy: np.ndarray) -> int:  # noqa: ANN401
    """Highlight where a flown track is inside a true no-fly zone; returns the number of runs."""
    runs = incursion_segments(scenario, xy)
    for seg in runs:
        ax.plot(seg[:, 0], seg[:, 1], color=INCURSION_COLOUR, lw=5, alpha=0.55, zorder=4,
                solid_capstyle="round")
    return len(runs)
