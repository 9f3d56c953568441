"""The batched :meth:`Path.sample` (lines by their ends) against the segment-by-segment
reference it replaces: the same points to the last bit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cosim.planners import path as path_mod
from cosim.planners.path import Arc, Line, Path, Segment


def _random_path(rng: np.random.Generator, n: int, first_arc: bool) -> Path:
    segs: list[Segment] = []
    for i in range(n):
        arc = (i == 0 and first_arc) or (i > 0 and rng.random() < 0.5)
        if arc:
            sweep = float(rng.choice([rng.uniform(-2 * math.pi, 2 * math.pi), 0.0, -0.0, 1e-320]))
            segs.append(Arc((float(rng.uniform(-500, 500)), float(rng.uniform(-500, 500))),
                            float(rng.uniform(0.01, 80)), float(rng.uniform(-4, 4)), sweep))
        else:
            a = (float(rng.uniform(-500, 500)), float(rng.uniform(-500, 500)))
            b = a if rng.random() < 0.1 else (float(rng.uniform(-500, 500)), float(rng.uniform(-500, 500)))
            segs.append(Line(a, b))
    return Path(tuple(segs))


@pytest.mark.parametrize("step", [1.0, 0.25, 0.1, 7.0])
def test_batched_sample_is_the_reference(step: float) -> None:
    rng = np.random.default_rng(11)
    for t in range(300):
        p = _random_path(rng, int(rng.integers(1, 12)), first_arc=bool(t % 2))
        fast = p.sample(line_step_m=None, arc_step_m=step)
        ref = path_mod._sample_reference(p.segments, None, step)
        assert fast.shape == ref.shape and fast.dtype == ref.dtype
        assert fast.tobytes() == ref.tobytes()  # bit for bit, signed zeros included
        assert p.waypoints(step).tobytes() == ref.tobytes()


def test_batched_sample_of_integer_and_single_segment_paths() -> None:
    for p in (Path((Line((0, 0), (3, 4)),)), Path((Arc((1, 2), 3, 0, 1.0),)),
              Path((Line((0, 0), (0, 0)),)), Path.polyline([(0.0, 0.0), (1.0, 1.0), (2.0, 0.5)])):
        ref = path_mod._sample_reference(p.segments, None, 1.0)
        assert p.sample(line_step_m=None).tobytes() == ref.tobytes()
    assert Path(()).sample(line_step_m=None).shape == (0, 2)


@pytest.mark.parametrize("step", [1.0, 0.25, 1e-3, None])
def test_arc_sample_is_numpy_linspace(step: float | None) -> None:
    """Arc.sample's angles by linspace's own arithmetic: the same points as np.linspace's,
    to the last bit (sweeps of every sign, zero, and one whose step underflows)."""
    rng = np.random.default_rng(21)
    for _ in range(400):
        sweep = float(rng.choice([rng.uniform(-2 * math.pi, 2 * math.pi), 0.0, -0.0, 1e-320, -5e-324]))
        arc = Arc((float(rng.uniform(-500, 500)), float(rng.uniform(-500, 500))), float(rng.uniform(0.01, 80)),
                  float(rng.uniform(-4, 4)), sweep)
        n = max(1, math.ceil(arc.length_m / (1.0 if step is None else step)))
        a = arc.start_angle_rad + np.linspace(0.0, arc.sweep_rad, n + 1)
        ref = np.column_stack((arc.center_m[0] + arc.radius_m * np.cos(a), arc.center_m[1] + arc.radius_m * np.sin(a)))
        got = arc.sample(step)
        assert got.shape == ref.shape and np.array_equal(got, ref)
