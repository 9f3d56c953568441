"""Fillet geometry of many polylines at once is each polyline's alone; the cleaning shortcut
is the loop's result."""

from __future__ import annotations

import numpy as np
import pytest

from cosim.planners.decoupled import fillet_geometry
from cosim.planners.decoupled.fillet_geometry import build_path, build_paths, clean_polyline, clean_polylines, corners
from cosim.planners.path import Arc


def _polylines(seed: int, n: int) -> list[np.ndarray]:
    """Random walks of 2-9 points, some with near-repeated, collinear and reversing points."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        p = np.cumsum(rng.uniform(-60, 60, (int(rng.integers(2, 10)), 2)), axis=0)
        if len(p) > 2 and rng.random() < 0.5:
            k = int(rng.integers(1, len(p) - 1))
            kind = int(rng.integers(0, 4))
            extra = [p[k] + 1e-10, (p[k] + p[k - 1]) / 2, p[k] + 2 * (p[k] - p[k - 1]), p[k - 1]][kind]
            p = np.insert(p, k, extra, axis=0)
        out.append(p)
    return out


def test_build_paths_is_build_path_of_each() -> None:
    """Mixed radii: full fillets, legs too short (shared tangent lengths), sharp corners."""
    rng = np.random.default_rng(3)
    polys = [clean_polyline(p) for p in _polylines(3, 400)]
    radii = [rng.choice([0.0, 5.0, 30.0, 300.0], max(len(p) - 2, 0)) for p in polys]
    together = build_paths(polys, radii)
    shared = 0
    for p, r, (path, arcs, used) in zip(polys, radii, together, strict=True):
        alone = build_path(p, r)
        assert path == alone[0] and arcs == alone[1] and np.array_equal(used, alone[2])
        if len(p) >= 3:
            assert np.array_equal(used, corners(p, r)[3])
            shared += int(np.any(used < r - 1e-6))
    assert shared > 10 and any(isinstance(a, Arc) for _, arcs, _ in together for a in arcs)


@pytest.mark.parametrize("seed", [4, 5])
def test_clean_polyline_shortcut_is_the_loop(seed: int, monkeypatch: pytest.MonkeyPatch) -> None:
    polys = _polylines(seed, 500)
    fast = clean_polylines(polys)
    assert all(np.array_equal(a, clean_polyline(p)) for a, p in zip(fast, polys, strict=True))
    monkeypatch.setattr(fillet_geometry, "_keep_all", lambda ps: np.zeros(len(ps), dtype=bool))
    slow = clean_polylines(polys)
    assert sum(len(a) < len(p) for a, p in zip(slow, polys, strict=True)) > 50
    for a, b in zip(fast, slow, strict=True):
        assert np.array_equal(a, b)


def _heading(seg, at_end: bool) -> float:
    if isinstance(seg, Arc):
        a = seg.start_angle_rad + (seg.sweep_rad if at_end else 0.0)
        return a + seg.direction * np.pi / 2
    return float(np.arctan2(seg.end_m[1] - seg.start_m[1], seg.end_m[0] - seg.start_m[0]))


def test_built_paths_are_continuous_and_tangent() -> None:
    """Every join of a filleted corner: the same point and the same heading (the tangent
    lengths fit on their legs, shared in proportion on a short one); never longer than the
    polyline; no radius above the one asked for."""
    rng = np.random.default_rng(6)
    polys = [clean_polyline(p) for p in _polylines(6, 400)]
    polys = [p for p in polys if len(p) >= 3]
    radii = [rng.choice([5.0, 30.0, 300.0], len(p) - 2) for p in polys]
    for p, r, (path, _, used) in zip(polys, radii, build_paths(polys, radii), strict=True):
        segs = path.segments
        for s0, s1 in zip(segs[:-1], segs[1:], strict=True):
            assert np.allclose(s0.end_m, s1.start_m, atol=1e-6)
            # A line's heading from its ends: not for the tiny ones (float noise).
            if (isinstance(s0, Arc) or isinstance(s1, Arc)) and min(s0.length_m, s1.length_m) > 1e-3:
                turn = (_heading(s1, False) - _heading(s0, True) + np.pi) % (2 * np.pi) - np.pi
                assert abs(turn) < 1e-6
        assert path.length_m <= float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum()) + 1e-9
        assert np.all(used <= r + 1e-9)
