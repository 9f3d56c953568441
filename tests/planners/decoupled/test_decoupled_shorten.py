"""The line-of-sight walk against a brute-force greedy walk (farthest clear node, one at a time)."""

from __future__ import annotations

import numpy as np
import pytest

from cosim.planners.decoupled.obstacles import build_obstacles
from cosim.planners.decoupled.shorten import shorten_many, split_polyline
from cosim.scenario.model import CircleZone, PolygonZone, Threat


def _brute(pts: np.ndarray, obst, radii: np.ndarray) -> tuple[list[int], bool]:
    """From each node, the farthest node whose line is clear; the next node where none is."""
    moves, pos, clear = [0], 0, True
    while pos < len(pts) - 1:
        far = range(len(pts) - 1, pos, -1)
        hit = obst.los.blocked(np.repeat(pts[pos:pos + 1], len(far), axis=0), pts[list(far)],
                               np.repeat(radii[None, :], len(far), axis=0))
        free = [k for k, h in zip(far, hit, strict=True) if not h]
        if free:
            pos = free[0]
        else:
            pos, clear = pos + 1, False
        moves.append(pos)
    return moves, clear


@pytest.mark.parametrize("polygon", [False, True])
@pytest.mark.parametrize("seed", range(4))
def test_walk_is_the_greedy_farthest_visible_node(seed, polygon):
    rng = np.random.default_rng(seed)
    zones = [CircleZone(f"z{k}", (float(x), float(y)), float(r))
             for k, (x, y, r) in enumerate(zip(rng.uniform(10, 90, 8), rng.uniform(10, 90, 8), rng.uniform(3, 9, 8),
                                               strict=True))]
    if polygon:
        zones.append(PolygonZone("p", ((40.0, 40.0), (60.0, 42.0), (50.0, 60.0), (52.0, 48.0))))
    threats = (Threat("t1", (float(rng.uniform(20, 80)), float(rng.uniform(20, 80))), 6.0, 0.5),)
    obst = build_obstacles(tuple(zones), threats, 1.15, np.zeros((0, 2)), [])
    # Random walks over the field: lines through zones, runs blocked by one circle and by two.
    raws = [np.vstack([[0.0, 0.0], np.cumsum(rng.normal(12, 10, (int(rng.integers(2, 9)), 2)), axis=0)])
            for _ in range(40)]
    got = shorten_many(raws, obst, 10)
    n_unclear = 0
    for raw, (pts, clear, ranges) in zip(raws, got, strict=True):
        full = split_polyline(raw, 10)
        moves, ok = _brute(full, obst, obst.los_radii(ranges))
        assert np.array_equal(pts, full[moves])
        assert clear == ok
        n_unclear += not ok
    assert 0 < n_unclear < len(raws)


def test_repeated_segments_are_tested_once_with_each_paths_own_radii():
    """The walk's segment tests give what ZoneSet.blocked_pairs gives for every segment,
    repeats included: the same two points with another path's radii (a threat range shrunk)
    are another test."""
    from cosim.planners.decoupled.shorten import _Nodes, _SegmentTests

    rng = np.random.default_rng(3)
    zones = tuple(CircleZone(f"z{k}", (float(x), float(y)), 6.0)
                  for k, (x, y) in enumerate(rng.uniform(20, 80, (6, 2))))
    obst = build_obstacles(zones, (Threat("t1", (50.0, 50.0), 10.0, 0.5),), 1.15, np.zeros((0, 2)), [])
    # Paths that repeat others' first vertices (as one source's paths do), so that equal
    # nodes have other codes.
    head = rng.uniform(0, 100, (4, 2))
    polys = [np.vstack([head[:int(rng.integers(1, 5))], rng.uniform(0, 100, (int(rng.integers(1, 4)), 2))])
             for _ in range(6)]
    nodes = _Nodes(polys, 4)
    codes = np.concatenate([b + np.arange(n) for b, n in zip((nodes.vbase * 4).tolist(), nodes.lens.tolist(),
                                                              strict=True)])
    pts = nodes.points(codes)
    radii = np.array([obst.los_radii(obst.threat_range_m), obst.los_radii(0.3 * obst.threat_range_m)])
    start, end = rng.choice(codes, 400), rng.choice(codes, 400)
    rows = rng.integers(0, 2, 400)
    hit, seg, circ = _SegmentTests(nodes, radii, obst).blocked_pairs(start, end, rows)
    a, b = nodes.points(start), nodes.points(end)
    want_hit, want_seg, want_circ = obst.los.blocked_pairs(a, b, radii, rows=rows)
    assert np.array_equal(hit, want_hit)
    assert (sorted(zip(seg.tolist(), circ.tolist(), strict=True))
            == sorted(zip(want_seg.tolist(), want_circ.tolist(), strict=True)))
    # Equal nodes under other codes, repeats with either radii, and a hit that only the
    # full threat range makes.
    assert len({tuple(q) for q in pts}) < len(codes)
    key = {(tuple(a[q]), tuple(b[q]), r) for q, r in enumerate(rows.tolist())}
    assert len(key) < len(start)
    same = [(q, w) for q in range(400) for w in range(q) if tuple(a[q]) == tuple(a[w])
            and tuple(b[q]) == tuple(b[w]) and rows[q] != rows[w] and hit[q] != hit[w]]
    assert same


def test_nodes_are_the_split_points_with_repeats_dropped():
    """A polyline's nodes: each edge's parts, a repeated vertex dropped, the ends kept."""
    raw = np.array([[0.0, 0.0], [0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [4.0, 2.0]])
    pts = split_polyline(raw, 4)
    assert np.array_equal(pts, [[0, 0], [1, 0], [2, 0], [3, 0], [4, 0], [4, 0.5], [4, 1], [4, 1.5], [4, 2]])
    assert np.array_equal(split_polyline(raw[:1], 4), raw[:1])
    assert np.array_equal(split_polyline(raw[:2], 4), raw[:1])
