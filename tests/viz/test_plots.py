"""Plots: labels that do not collide, a symbol legend, honest panels, incursions, cross-track."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib")

from shapely.geometry import Polygon, box  # noqa: E402

import cosim  # noqa: E402
from cosim.scenario.aircraft_path import examples_dir  # noqa: E402
from cosim.sim.track import Track  # noqa: E402
from cosim.viz.flight_plot import flight_figure, plot_flight  # noqa: E402
from cosim.viz.plan_plot import plan_figure  # noqa: E402
from cosim.viz.world import incursion_segments, pyplot  # noqa: E402


def _texts(ax) -> dict[str, object]:  # noqa: ANN001
    return {t.get_text(): t for t in ax.texts}


def _box(fig, text) -> Polygon:  # noqa: ANN001
    e = text.get_window_extent(fig.canvas.get_renderer())
    return box(e.x0, e.y0, e.x1, e.y1)


def _zone_px(ax, zone) -> Polygon:  # noqa: ANN001
    return Polygon(ax.transData.transform(np.asarray(zone.geometry().exterior.coords)))


def _overlaps(fig, ax, names) -> list[tuple[str, str]]:  # noqa: ANN001
    texts = _texts(ax)
    boxes = {n: _box(fig, texts[n]) for n in names}
    return [(a, b) for i, a in enumerate(names) for b in names[i + 1:] if boxes[a].intersection(boxes[b]).area > 0]


@pytest.fixture(scope="module")
def s4():
    return cosim.load_scenario(examples_dir() / "s4.yaml")


def test_s4_labels_clear_the_zone_and_each_other(s4) -> None:
    fig = plan_figure(s4, cosim.plan(s4, "decoupled"))
    for ax in fig.axes[:2]:
        texts = _texts(ax)
        zone = _zone_px(ax, s4.nfz[0])
        for uid in ("uav1", "uav2"):
            assert _box(fig, texts[uid]).intersection(zone).area == 0.0, uid
        names = ["uav1", "uav2", "nfz1", "targ1", "targ2"]
        assert _overlaps(fig, ax, names) == []
    pyplot().close(fig)


def test_m1_uav_labels_at_the_base_do_not_collide() -> None:
    m1 = cosim.load_scenario(examples_dir() / "m1.yaml")
    fig = plan_figure(m1, cosim.plan(m1, "decoupled"))
    ax = fig.axes[-1]
    assert _overlaps(fig, ax, [u.id for u in m1.uavs]) == []
    pyplot().close(fig)


def test_the_figure_has_a_symbol_legend(s4) -> None:
    fig = plan_figure(s4, cosim.plan(s4, "decoupled"))
    (legend,) = fig.legends
    entries = [t.get_text() for t in legend.get_texts()]
    assert any("UAV start" in e for e in entries) and "target" in entries and "no-fly zone" in entries
    assert any("inflated" in e for e in entries)  # the decoupled plan draws inflated zones
    pyplot().close(fig)


def test_the_combined_plan_left_panel_is_its_milp_view_not_an_empty_roadmap(s4) -> None:
    plan = cosim.plan(s4, "combined")
    fig = plan_figure(s4, plan)
    left = fig.axes[0]
    assert "roadmap" not in left.get_title() and "MILP" in left.get_title()
    purple = [ln for ln in left.lines if ln.get_color() == "tab:purple"]
    assert len(purple) == len(plan.details["zones_used"])
    pyplot().close(fig)


def test_compare_figures_label_zones_and_highlight_s1_s_incursion() -> None:
    from cosim.compare.run import compare_scenarios
    from cosim.viz.compare_plot import scenario_figure

    rows = compare_scenarios([examples_dir() / "s1.yaml"], fly=True, repeats=1)
    fig = scenario_figure("s1", rows)
    for ax in fig.axes[: len(rows)]:
        assert "nfz1" in _texts(ax)
    hits = [ax for ax in fig.axes[: len(rows)] if any(ln.get_color() == "red" and ln.get_linewidth() == 5
                                                      for ln in ax.lines)]
    flown_in = [r for r in rows if r.flown is not None and r.flown.nfz_incursions]
    assert flown_in and len(hits) == len(flown_in)
    assert any(t.get_text() == "flown inside a no-fly zone" for t in fig.legends[0].get_texts())
    pyplot().close(fig)


def test_incursion_segments_are_the_runs_inside_a_zone(s4) -> None:
    z = s4.nfz[0]  # circle at (19, 19), r 3
    x = np.linspace(10.0, 28.0, 19)
    xy = np.column_stack([x, np.full_like(x, 19.0)])
    (seg,) = incursion_segments(s4, xy)
    inside = [p for p in seg if z.signed_distance_m(tuple(p)) < 0]
    assert len(inside) == 5 and len(seg) == 7  # with a point either side, so the stretch is drawn whole
    assert incursion_segments(s4, xy + [0.0, 10.0]) == []


def test_flight_figure_plots_planned_flown_and_xtrack_per_uav(s4, tmp_path: Path) -> None:
    from dataclasses import replace

    result = cosim.fly(s4, "decoupled")
    fig = flight_figure(s4, result)
    world, xtrack = fig.axes[:2]
    labels = [ln.get_label() for ln in world.lines]
    for uid in result.uavs:
        assert f"{uid} planned" in labels and any(lab.startswith(f"{uid} flown") for lab in labels)
    series = [ln for ln in xtrack.lines if ln.get_label().startswith("uav")]
    assert len(series) == len(result.uavs)
    for ln, u in zip(series, result.uavs.values(), strict=True):
        assert np.array_equal(ln.get_xdata(), u.track.t_s)
        assert np.array_equal(ln.get_ydata(), u.track.column("xtrack_m"))
    pyplot().close(fig)
    # A UAV that never flew (empty track) is skipped, not an error; the PNG is written.
    empty = {k: replace(v, track=Track(np.zeros((0, 11)))) for k, v in result.uavs.items()}
    out = plot_flight(s4, replace(result, uavs=empty), tmp_path / "f.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
