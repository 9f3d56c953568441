"""The fast model construction against the family-by-family construction it replaced.

:func:`build_thesis` fills a cached template in; :func:`build_thesis_reference` builds
every row family. Both must give the same model, bit for bit, also when the template was
made from another problem of the same shape (the data must all be overwritten). The
lazily broadcast :class:`Rows`/:class:`Columns` must give the arrays the explicit
broadcast-and-concatenate construction gave.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
from combined_cases import random_scenario

from cosim.planners.combined import thesis
from cosim.planners.combined.model import Columns, Milp, Rows
from cosim.planners.combined.problem import piece_groups, prepare
from cosim.scenario.load import load_scenario

SCENARIOS = Path(__file__).resolve().parents[3] / "scenarios"


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    """Equal dtype, shape and values, signed zeros and infinities included."""
    a, b = np.asarray(a), np.asarray(b)
    if a.dtype != b.dtype or a.shape != b.shape:
        return False
    if a.dtype.kind == "f":
        return bool(np.array_equal(a, b) and np.array_equal(np.signbit(a), np.signbit(b)))
    return bool(np.array_equal(a, b))


def assert_same_milp(x: Milp, y: Milp) -> None:
    for name in ("cost", "col_lo", "col_hi", "integrality", "is_binary", "row_lo", "row_hi"):
        assert _same(getattr(x, name), getattr(y, name)), name
    assert isinstance(x.a, sp.csr_matrix) and x.a.shape == y.a.shape
    for name in ("data", "indices", "indptr"):
        assert _same(getattr(x.a, name), getattr(y.a, name)), name
    assert x.blocks.keys() == y.blocks.keys()
    assert all(_same(x.blocks[k], y.blocks[k]) for k in x.blocks)
    assert dict(x.families) == dict(y.families)
    assert x.offset == y.offset and dict(x.info) == dict(y.info)


def _scenario(name: str):
    return load_scenario(SCENARIOS / f"{name}.yaml")


@pytest.mark.parametrize("name", ["s1", "s2", "s3", "s4", "s5"])
def test_fast_thesis_build_equals_reference(name: str) -> None:
    pb = prepare(_scenario(name))
    assert_same_milp(thesis.build_thesis(pb), thesis.build_thesis_reference(pb))


def test_template_from_another_problem_is_overwritten() -> None:
    # Same shapes and options, other positions, velocities, targets and zones.
    thesis._templates.clear()
    first = prepare(_scenario("s4"))
    thesis.build_thesis(first)
    sc = _scenario("s4")
    moved = dataclasses.replace(
        sc,
        uavs=tuple(dataclasses.replace(u, position_m=(u.position_m[0] + 1.5, u.position_m[1] - 0.7),
                                       velocity_mps=(u.velocity_mps[1], u.velocity_mps[0])) for u in sc.uavs),
        targets=tuple(dataclasses.replace(t, position_m=(t.position_m[0] - 2.0, t.position_m[1] + 1.0))
                      for t in sc.targets),
        nfz=tuple(dataclasses.replace(z, center_m=(z.center_m[0] + 1.0, z.center_m[1])) for z in sc.nfz))
    pb = prepare(moved)
    assert thesis._template_key(pb, piece_groups(pb.pieces)) == thesis._template_key(first, piece_groups(first.pieces))
    assert_same_milp(thesis.build_thesis(pb), thesis.build_thesis_reference(pb))


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("steps", [3, 6])
def test_fast_thesis_build_random(seed: int, steps: int) -> None:
    sc = random_scenario(seed, formulation="thesis", time_steps=steps, dt_s=3.0 / steps)
    pb = prepare(sc)
    assert_same_milp(thesis.build_thesis(pb), thesis.build_thesis_reference(pb))
    assert_same_milp(thesis.build_thesis(pb, tighten=False), thesis.build_thesis_reference(pb, tighten=False))


def test_fast_build_result_is_independent_of_the_template() -> None:
    pb = prepare(_scenario("s1"))
    m = thesis.build_thesis(pb)
    m.col_hi[:] = 0.0
    m.col_lo[:] = 0.0
    m.row_lo[:] = 0.0
    m.row_hi[:] = 0.0
    m.a.data[:] = 0.0
    # What every model of the shape shares cannot be written to.
    for shared in (m.cost, m.integrality, m.is_binary, m.a.indices, m.a.indptr, *m.blocks.values()):
        with pytest.raises(ValueError):
            shared[...] = 0
    assert_same_milp(thesis.build_thesis(pb), thesis.build_thesis_reference(pb))


def _explicit_rows(specs, ncols):
    """The construction Rows.matrix replaced: np.full/broadcast each family, concatenate."""
    cs, vs, los, his, lengths = [], [], [], [], []
    for cols, vals, lo, hi in specs:
        cols = np.asarray(cols)
        cols = cols[:, None] if cols.ndim == 1 else cols
        nr, nk = cols.shape
        cs.append(cols.ravel())
        vs.append(np.broadcast_to(np.asarray(vals, dtype=float), (nr, nk)).ravel())
        los.append(np.broadcast_to(np.asarray(lo, dtype=float), (nr,)).copy())
        his.append(np.broadcast_to(np.asarray(hi, dtype=float), (nr,)).copy())
        lengths += [nk] * nr
    indptr = np.zeros(len(lengths) + 1, dtype=np.int32)
    np.cumsum(lengths, out=indptr[1:])
    a = sp.csr_matrix((np.concatenate(vs), np.concatenate(cs).astype(np.int32), indptr), shape=(len(lengths), ncols))
    return a, np.concatenate(los), np.concatenate(his)


def test_rows_and_columns_equal_explicit_broadcast() -> None:
    rng = np.random.default_rng(3)
    cols = Columns()
    xlo, xcost = rng.normal(size=(3, 1)), rng.normal(size=4)
    x = cols.add("x", (3, 4), xlo, 5, cost=xcost)
    y = cols.add("y", (2,), -np.inf, np.array([1.0, 2.0]), integer=True, cost=1)
    z = cols.add("z", (), 0.0, 1.0, binary=True)
    lo, hi, integ, cost, binary = cols.arrays()
    assert _same(lo, np.r_[np.broadcast_to(xlo, (3, 4)).ravel(), -np.inf, -np.inf, 0.0])
    assert _same(hi, np.r_[np.full(12, 5.0), 1.0, 2.0, 1.0])
    assert _same(integ, np.r_[np.zeros(12, np.int32), np.ones(3, np.int32)].astype(np.int32))
    assert _same(binary, np.r_[np.zeros(14, bool), True])
    assert _same(cost, np.r_[np.broadcast_to(xcost, (3, 4)).ravel(), 1.0, 1.0, 0.0])
    specs = [(x.reshape(-1, 2), rng.normal(size=(6, 2)), rng.normal(size=6), np.inf),
             (np.r_[y, z], 1, -np.inf, 3),
             (x[:, :3], np.array([1.0, -1.0, 0.5]), 0, 0),
             (x[:0], 1.0, 0.0, 0.0)]
    rows = Rows()
    for i, spec in enumerate(specs):
        rows.add(f"f{i % 2}", *spec)
    a, rlo, rhi = rows.matrix(cols.n)
    b, blo, bhi = _explicit_rows([s for s in specs if np.asarray(s[0]).shape[0]], cols.n)
    for name in ("data", "indices", "indptr"):
        assert _same(getattr(a, name), getattr(b, name))
    assert _same(rlo, blo) and _same(rhi, bhi)
    assert rows.families == {"f0": (0, 12), "f1": (6, 9)}


def _step_boxes_one_at_a_time(p0_m, v0_mps, steps, pm, vbox_mps, fbox_n, field_lo_m, field_hi_m):
    """step_boxes as it was written before the bounds were stacked (one bound at a time)."""
    nv = p0_m.shape[0]
    k = pm.vel_per_force_mps_per_n * fbox_n
    t = np.arange(steps + 1)[None, :, None]
    vlo = np.maximum(v0_mps[:, None, :] - t * k, -vbox_mps)
    vhi = np.minimum(v0_mps[:, None, :] + t * k, vbox_mps)
    vlo[:, 0], vhi[:, 0] = v0_mps, v0_mps
    half = 0.5 * pm.dt_s
    dlo = half * (vlo[:, :-1] + vlo[:, 1:])
    dhi = half * (vhi[:, :-1] + vhi[:, 1:])
    plo = np.concatenate((np.zeros((nv, 1, 2)), np.cumsum(dlo, axis=1)), axis=1) + p0_m[:, None, :]
    phi = np.concatenate((np.zeros((nv, 1, 2)), np.cumsum(dhi, axis=1)), axis=1) + p0_m[:, None, :]
    plo = np.maximum(plo, field_lo_m)
    phi = np.minimum(phi, field_hi_m)
    plo[:, 0], phi[:, 0] = p0_m, p0_m
    return plo, phi, vlo, vhi


@pytest.mark.parametrize("seed", range(8))
def test_step_boxes_equal_one_bound_at_a_time(seed: int) -> None:
    from cosim.planners.combined.bounds import step_boxes
    from cosim.planners.combined.discretise import point_mass

    rng = np.random.default_rng(seed)
    nv, steps = int(rng.integers(1, 5)), int(rng.integers(1, 31))
    p0 = rng.uniform(-5.0, 45.0, (nv, 2))
    v0 = rng.uniform(-20.0, 20.0, (nv, 2))
    v0[0, 0] = 0.0
    pm = point_mass(float(rng.uniform(0.1, 1.0)), 1.7)
    args = (p0, v0, steps, pm, 13.41, float(rng.uniform(0.5, 3.0)), np.array([0.0, -2.0]), np.array([40.0, 50.0]))
    got = step_boxes(*args)
    want = _step_boxes_one_at_a_time(*args)
    for g, w in zip((got.pos_lo_m, got.pos_hi_m, got.vel_lo_mps, got.vel_hi_mps), want, strict=True):
        assert _same(g, w)


@pytest.mark.parametrize("seed", range(10))
def test_precheck_speed_test_equals_per_face_test(seed: int) -> None:
    """The one-product speed check raises exactly when the polygon-or-box test it replaced does."""
    from cosim.errors import NoPlanError
    from cosim.planners.combined.diagnose import precheck
    from cosim.planners.combined.rowlib import polygon_coefficients

    rng = np.random.default_rng(seed)
    sc = _scenario("s4")
    o = sc.planner.combined
    speed = o.vmax_mps * rng.uniform(0.9, 1.1)
    heading = rng.uniform(0.0, 2.0 * np.pi)
    v = (speed * np.cos(heading), speed * np.sin(heading))
    sc = dataclasses.replace(sc, uavs=(dataclasses.replace(sc.uavs[0], velocity_mps=v), *sc.uavs[1:]))
    pb = prepare(sc)
    coef = polygon_coefficients(o.polygon_sides)
    bad = np.any(pb.v0_mps @ coef.T > o.vmax_mps + 1e-9, axis=1) | np.any(np.abs(pb.v0_mps) > o.vmax_mps + 1e-9, axis=1)
    if bad.any():
        with pytest.raises(NoPlanError, match="initial speed"):
            precheck(pb, pb.visit_ub)
    else:
        precheck(pb, pb.visit_ub)
