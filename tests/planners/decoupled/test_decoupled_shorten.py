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
