"""The readers of plan.details (cosim.record.details): each form a planner may give is read
as finite points, and anything else is left out rather than raised on."""

from __future__ import annotations

import numpy as np
import pytest
from shapely.geometry import Polygon

from cosim.planners.path import Path
from cosim.record.details import candidate_lines, path_points, rings, roadmap_segments, step_points


def test_a_polyline_path_is_its_vertices_and_an_empty_one_nothing() -> None:
    p = Path.polyline([(0.0, 0.0), (3.0, 4.0), (3.0, 9.0)])
    assert path_points(p).tolist() == [[0.0, 0.0], [3.0, 4.0], [3.0, 9.0]]
    assert path_points(Path(())) is None
    assert path_points([(1, 2), (3, float("nan"))]) is None  # not finite: not drawn


def test_indexed_roadmap_splits_blocked_edges_and_drops_out_of_range_ones() -> None:
    roadmap = {"vertices": [(0, 0), (1, 0), (1, 1)], "edges": [(0, 1), (1, 2), (2, -1)],
               "edge_blocked": [False, True, False]}
    free, blocked = roadmap_segments(roadmap)
    assert free == [((0.0, 0.0), (1.0, 0.0))]
    assert blocked == [((1.0, 0.0), (1.0, 1.0))]


def test_roadmap_of_point_pairs_or_polylines() -> None:
    pairs = roadmap_segments({"edges": [[(0, 0), (2, 0)], [(2, 0), (2, 2)]]})
    assert pairs == ([((0.0, 0.0), (2.0, 0.0)), ((2.0, 0.0), (2.0, 2.0))], [])
    assert roadmap_segments([[(0, 0), (1, 1), (2, 0)]])[0] == [((0.0, 0.0), (1.0, 1.0)), ((1.0, 1.0), (2.0, 0.0))]


def test_a_candidate_record_is_drawn_by_its_first_known_key() -> None:
    record = {"raw": [(0, 0), (9, 9)], "filleted": [(0, 0), (1, 1), (2, 2)]}
    (line,) = candidate_lines([record])
    assert line.tolist() == [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]


def test_steps_by_uav_id_or_in_the_plans_uav_order() -> None:
    by_id = step_points({"uav2": [(1, 1)]}, ["uav1", "uav2"])
    assert list(by_id) == ["uav2"]
    in_order = step_points([[(0, 0), (1, 1)]], ["uav1", "uav2"])  # covers the first UAV only
    assert list(in_order) == ["uav1"] and in_order["uav1"].shape == (2, 2)


def test_rings_of_boxes_mappings_and_polygons() -> None:
    box, named, poly = (rings((0, 0, 2, 1)), rings({"xmin_m": 0, "ymin_m": 0, "xmax_m": 2, "ymax_m": 1}),
                        rings(Polygon([(0, 0), (2, 0), (2, 1), (0, 1)])))
    assert box[0].tolist() == named[0].tolist() == [[0, 0], [2, 0], [2, 1], [0, 1]]
    assert len(poly) == 1 and poly[0].shape == (5, 2)  # shapely closes the ring


@pytest.mark.parametrize("junk", [None, "text", 5, 3.0, {"a": None}, [float("nan")] * 4, np.zeros((0, 2))])
def test_what_is_not_recognised_is_left_out(junk: object) -> None:
    assert rings(junk) == []
    assert candidate_lines(junk) == []
    assert step_points(junk, ["uav1"]) == {}
    assert roadmap_segments(junk) == ([], [])


def test_shapes_of_the_wrong_size_are_left_out() -> None:
    assert roadmap_segments({"vertices": [(0, 0)], "edges": [(0, 7)]}) == ([], [])  # no vertex 7
    assert step_points([[1, 2, 3, 4]], ["uav1"]) == {}  # a row of four is no point
    assert rings([(0, 0), (1, 1)]) == []  # two points enclose nothing
