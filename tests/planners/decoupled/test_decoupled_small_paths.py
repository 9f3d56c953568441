"""The plain-Python small-snapshot paths of the decoupled planner against the vectorised
versions they stand in for (bit for bit)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from cosim.planners.decoupled import (
    context,
    costs,
    fillet_geometry,
    fillets,
    obstacles,
    path_samples,
    paths,
    roadmap,
    shorten,
    tangent_step,
    terminals,
    tighten,
)
from cosim.planners.decoupled.fillet_geometry import STRAIGHT_RAD
from cosim.planners.decoupled.obstacles import build_obstacles
from cosim.planners.path import Arc, Line, Path, Segment
from cosim.scenario.model import CircleZone, Threat


def _obstacles():
    zones = (CircleZone("z1", (20.0, 20.0), 6.0), CircleZone("z2", (42.0, 30.0), 4.0))
    threats = (Threat("t1", (30.0, 8.0), 5.0, 0.5),)
    return build_obstacles(zones, threats, 1.15, np.array([[0.0, 0.0], [50.0, 50.0]]), ["u", "t"])


def test_near_rows_are_the_near_circle_filter():
    rng = np.random.default_rng(21)
    obst = _obstacles()
    centres = obst.los.centres_m.tolist()
    for m in (1, 3, 8, 40):
        a, v, b = (rng.uniform(5, 45, (m, 2)) for _ in range(3))
        a[0] = b[0] if m > 1 else a[0]  # a zero-length chord
        radii = rng.uniform(0.6, 1.2, (m, len(centres))) * obst.los.radii_m
        near = tighten.near_circles(obst, radii, a, v, b)
        rows = tangent_step.near_rows(centres, radii.tolist(), a.tolist(), v.tolist(), b.tolist())
        assert rows == [list(np.flatnonzero(r)) for r in near]


def test_tightening_is_the_vectorised_one(monkeypatch):
    """The grid search of tighten_many: the Python near-circle filter against the numpy one,
    and the legs tested circle by circle against all at once."""
    rng = np.random.default_rng(8)
    obst = _obstacles()
    polys = [np.vstack([[2.0, 2.0], rng.uniform(5, 45, (int(k), 2)), [48.0, 48.0]])
             for k in rng.integers(1, 5, 30)]
    radii = [obst.los_radii(obst.threat_range_m * f) for f in rng.uniform(0.5, 1.0, 30)]
    got = tighten.tighten_many(polys, obst, radii, tangents=False)
    with monkeypatch.context() as m:
        m.setattr(tighten, "PYTHON_NEAR", 0)     # the numpy near-circle filter
        assert all(np.array_equal(g, r) for g, r in zip(got, tighten.tighten_many(polys, obst, radii, tangents=False)))
    monkeypatch.setattr(tighten, "NEAR_WORK", -1)
    ref = tighten.tighten_many(polys, obst, radii, tangents=False)
    assert all(np.array_equal(g, r) for g, r in zip(got, ref))
    assert any(len(g) != len(p) or not np.array_equal(g, p) for g, p in zip(got, polys))


def _roadmap_like_paths(rng, k):
    paths = [np.vstack([[1.0, 1.0], rng.uniform(3, 47, (int(n), 2)), [49.0, 49.0]]) for n in rng.integers(0, 6, k)]
    paths.append(np.array([[10.0, 10.0]]))        # a one-point path
    paths.append(np.array([[3.0, 3.0], [3.0, 3.0], [30.0, 3.0]]))  # a repeated node
    return paths


def test_prepared_paths_are_split_and_ranged_path_by_path():
    rng = np.random.default_rng(31)
    obst = _obstacles()
    raws = _roadmap_like_paths(rng, 20)
    for parts in (1, 10):
        pts, ranges = shorten.prepared_paths(raws, obst, parts)
        for raw, p, r in zip(raws, pts, ranges):
            q = shorten.split_polyline(raw, parts)
            keep = np.ones(len(q), dtype=bool)
            keep[1:] = np.any(np.abs(np.diff(q, axis=0)) > 1e-12, axis=1)
            assert np.array_equal(p, q[keep])
            assert np.array_equal(r, shorten.los_threat_ranges(raw, obst))
    assert (ranges < obst.threat_range_m).any()


def test_small_walk_is_the_grouped_walk():
    rng = np.random.default_rng(32)
    obst = _obstacles()
    pts, ranges = shorten.prepared_paths(_roadmap_like_paths(rng, 12), obst, 10)
    radii = np.array([obst.los_radii(r) for r in ranges])
    small, clear_s = shorten._walk_small(np.vstack(pts), [len(q) for q in pts], radii, obst)
    grouped, clear_g = shorten._walk_grouped(pts, radii, obst)
    assert [list(s) for s in small] == [g.tolist() for g in grouped]
    assert clear_s == clear_g and not all(clear_s)


# The numpy construction of the fillets as it was, the reference for fillet_geometry.
def _corners_ref(p: np.ndarray, radii: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Turn angle, side, tangent length and radius at each interior vertex of ``p``."""
    seg = np.diff(p, axis=0)
    L = np.linalg.norm(seg, axis=1)
    u = seg / L[:, None]
    u1, u2 = u[:-1], u[1:]
    cross = u1[:, 0] * u2[:, 1] - u1[:, 1] * u2[:, 0]
    theta = np.arctan2(np.abs(cross), np.einsum("ij,ij->i", u1, u2))
    side = np.where(cross >= 0, 1.0, -1.0)
    with np.errstate(over="ignore"):
        half_tan = np.tan(np.minimum(theta, math.pi - 1e-9) / 2.0)
    want = radii * half_tan
    # Share each leg between the tangent lengths of the corners at its two ends: corner c
    # ends leg c and starts leg c + 1; the first and last legs serve one corner each.
    n = len(theta)
    from_end = np.full(n, np.inf)     # limit from the leg the corner ends (leg c)
    from_start = np.full(n, np.inf)   # limit from the leg the corner starts (leg c + 1)
    from_end[0] = L[0]
    from_start[n - 1] = L[n]
    if n > 1:
        k = np.arange(1, n)
        tot = want[:-1] + want[1:]
        over = tot > L[k]
        with np.errstate(divide="ignore", invalid="ignore"):
            from_end[1:] = np.where(over, L[k] * want[1:] / tot, np.inf)
            from_start[:-1] = np.where(over, L[k] * want[:-1] / tot, np.inf)
    allow = np.minimum(from_end, from_start)
    d = np.minimum(want, allow)
    r = np.where(half_tan > 0, d / np.where(half_tan > 0, half_tan, 1.0), 0.0)
    return theta, side, d, r


def _build_path_ref(points_m: np.ndarray, radii: np.ndarray) -> tuple[Path, list[Arc | None], np.ndarray]:
    """Lines and fillet arcs through ``points_m`` with the requested radius at each corner.

    Returns the path, the arc at each interior vertex (``None`` where it stays a corner) and
    the radii actually used (smaller where the legs are too short).
    """
    p = np.asarray(points_m, dtype=float)
    if len(p) < 3:
        return Path.polyline(p), [], np.zeros(0)
    theta, side, d, r = _corners_ref(p, np.asarray(radii, dtype=float))
    segs: list[Segment] = []
    arcs: list[Arc | None] = []
    cur = tuple(p[0])
    for j in range(1, len(p) - 1):
        if theta[j - 1] < STRAIGHT_RAD or r[j - 1] < 1e-9:
            arcs.append(None)
            nxt = tuple(p[j])
            if np.hypot(nxt[0] - cur[0], nxt[1] - cur[1]) > 1e-12:
                segs.append(Line(cur, nxt))  # type: ignore[arg-type]
            cur = nxt
            continue
        u_in = (p[j] - p[j - 1]) / np.linalg.norm(p[j] - p[j - 1])
        u_out = (p[j + 1] - p[j]) / np.linalg.norm(p[j + 1] - p[j])
        t1 = p[j] - d[j - 1] * u_in
        t2 = p[j] + d[j - 1] * u_out
        normal = side[j - 1] * np.array([-u_in[1], u_in[0]])
        c = t1 + r[j - 1] * normal
        arc = Arc((float(c[0]), float(c[1])), float(r[j - 1]),
                  math.atan2(t1[1] - c[1], t1[0] - c[0]), float(side[j - 1] * theta[j - 1]))
        if np.hypot(t1[0] - cur[0], t1[1] - cur[1]) > 1e-12:
            segs.append(Line(cur, (float(t1[0]), float(t1[1]))))
        segs.append(arc)
        arcs.append(arc)
        cur = (float(t2[0]), float(t2[1]))
    end = tuple(p[-1])
    if np.hypot(end[0] - cur[0], end[1] - cur[1]) > 1e-12 or not segs:
        segs.append(Line(cur, end))  # type: ignore[arg-type]
    return Path(tuple(segs)), arcs, r


def _random_corners(rng, n_paths):
    out = []
    for _ in range(n_paths):
        p = rng.uniform(0, 50, (int(rng.integers(3, 8)), 2))
        kind = rng.random()
        if kind < 0.2:
            p[2] = p[1] + (p[1] - p[0]) * rng.uniform(0.1, 2)     # a straight corner
        elif kind < 0.3:
            p[1] = p[0] + (p[1] - p[0]) * 1e-3                      # a very short leg
        out.append(p)
    return out


def test_build_path_is_the_numpy_construction():
    rng = np.random.default_rng(41)
    for p in _random_corners(rng, 400):
        radii = rng.uniform(0.0, 12.0, len(p) - 2)
        radii[rng.random(len(radii)) < 0.2] = 0.0                   # sharp corners
        got, ref = fillet_geometry.build_path(p, radii), _build_path_ref(p, radii)
        assert got[0] == ref[0] and got[1] == ref[1]
        assert got[2].tobytes() == ref[2].tobytes()


def test_arc_samples_are_each_arcs_sample():
    rng = np.random.default_rng(42)
    arcs = [Arc((float(x), float(y)), float(r), float(s), float(w))
            for x, y, r, s, w in zip(rng.uniform(0, 50, 60), rng.uniform(0, 50, 60), rng.uniform(1e-3, 9, 60),
                                     rng.uniform(-3, 3, 60), rng.uniform(-3, 3, 60))]
    arcs += [Arc((1.0, 2.0), 3.0, 0.5, 1e-320), Arc((1.0, 2.0), 3.0, 0.5, 0.0)]  # tiny and zero steps
    steps = [min(0.25, max(a.length_m / 4, 1e-3)) for a in arcs]
    pts, counts = path_samples.arc_samples(arcs, steps)
    ref = [a.sample(s) for a, s in zip(arcs, steps)]
    assert counts == [len(q) for q in ref]
    assert pts.tobytes() == np.vstack(ref).tobytes()


def _mixed_paths(rng, obst, n):
    """Filleted paths (lines and arcs), a one-line path and a single point."""
    paths = [fillets.fillet(rng.uniform(0, 50, (int(rng.integers(2, 6)), 2)), 2.0, obst)[0] for _ in range(n)]
    return paths + [Path.polyline([(1.0, 1.0), (9.0, 4.0)]), Path.polyline([(3.0, 3.0)])]


def test_sampled_paths_are_path_sample():
    rng = np.random.default_rng(51)
    paths = _mixed_paths(rng, _obstacles(), 30)
    for step in (0.25, 1.0):
        pts, counts = path_samples.sample_paths(paths, step)
        ref = [p.sample(line_step_m=None, arc_step_m=step) for p in paths]
        assert counts == [len(q) for q in ref]
        assert pts.tobytes() == np.vstack(ref).tobytes()
    wps = path_samples.waypoints_of(paths + paths[:2])
    assert all(wps[p].tobytes() == p.waypoints(1.0).tobytes() for p in paths)


def test_check_with_legs_is_check_and_blocked_legs():
    rng = np.random.default_rng(52)
    for obst in (_obstacles(), _obstacles_with_polygon()):
        polys = [rng.uniform(0, 50, (int(rng.integers(2, 6)), 2)) for _ in range(30)]
        paths = [fillets.fillet(q, 2.0, obst)[0] for q in polys]
        bad, costs = context._check_and_cost(paths, obst, 100.0, polys)
        ref_bad, ref_costs = context._check_and_cost(paths, obst, 100.0)
        for r, q in enumerate(polys):
            ref_bad[r] |= obst.inflated.blocked(q[:-1], q[1:]).any()
        assert np.array_equal(bad, ref_bad) and np.array_equal(costs, ref_costs)
        assert bad.any() and not bad.all()


def _obstacles_with_polygon():
    from cosim.scenario.model import PolygonZone
    zones = (CircleZone("z1", (20.0, 20.0), 6.0), PolygonZone("p1", ((5.0, 35.0), (15.0, 35.0), (15.0, 45.0))))
    threats = (Threat("t1", (30.0, 8.0), 5.0, 0.5), Threat("t2", (40.0, 40.0), 6.0, 0.2))
    return build_obstacles(zones, threats, 1.15, np.array([[0.0, 0.0], [50.0, 50.0]]), ["u", "t"])


@pytest.mark.parametrize("direct_pairs", [4096, 40, 1])
def test_joined_terminals_are_connect_and_edge_costs(direct_pairs, monkeypatch):
    """One zone test for roadmap edges and connections against connect and edge_costs."""
    monkeypatch.setattr(costs, "DIRECT_PAIRS", direct_pairs)
    monkeypatch.setattr(obstacles, "DIRECT_PAIRS", direct_pairs)
    rng = np.random.default_rng(53)
    for obst in (_obstacles(), _obstacles_with_polygon()):
        v = rng.uniform(0, 50, (25, 2))
        edges = rng.integers(0, 25, (40, 2))
        pts = rng.uniform(0, 50, (6, 2))
        pairs, cost, (rcost, rnfz) = terminals.join_terminals(v, edges, pts, obst, 3, 100.0)
        ref_pairs = roadmap.connect(v, pts, obst, 3)
        ref_cost, _, _ = costs.edge_costs(pts[ref_pairs[:, 0]], v[ref_pairs[:, 1]], obst, 100.0)
        ref_rcost, _, ref_rnfz = costs.edge_costs(v[edges[:, 0]], v[edges[:, 1]], obst, 100.0)
        assert np.array_equal(pairs, ref_pairs) and np.array_equal(cost, ref_cost)
        assert np.array_equal(rcost, ref_rcost) and np.array_equal(rnfz, ref_rnfz)
        free_len = np.linalg.norm(v[edges[:, 1]] - v[edges[:, 0]], axis=1)
        assert rnfz.any() and ((rcost > free_len + 1.0) & ~rnfz).any()  # zones and threats hit
        again, cost2, known = terminals.join_terminals(v, edges, pts[:2], obst, 3, 100.0, (rcost, rnfz))
        assert known[0] is rcost and np.array_equal(again, ref_pairs[ref_pairs[:, 0] < 2])
        assert np.array_equal(cost2, ref_cost[:len(again)])


def test_both_way_matrix_is_csgraphs_undirected_search():
    """Dijkstra on Graph.matrix (directed) against csgraph's undirected search on the upper
    triangle, on graphs with repeated edges, self-loops and many equal costs."""
    from scipy.sparse import csgraph, csr_matrix
    rng = np.random.default_rng(61)
    for t in range(400):
        n = int(rng.integers(2, 30))
        edges = rng.integers(0, n, (int(rng.integers(1, 4 * n)), 2))
        cost = rng.integers(1, 4, len(edges)).astype(float) if t % 2 else rng.uniform(0, 10, len(edges))
        g = paths.Graph(nodes_m=np.zeros((n, 2)), edges=edges, cost=cost)
        m = g.matrix()
        upper = csr_matrix((m.data, m.indices, m.indptr), shape=m.shape)
        upper = csr_matrix(np.triu(upper.toarray()))
        src = rng.choice(n, size=min(n, 3), replace=False)
        ref = csgraph.dijkstra(upper, directed=False, indices=src, return_predecessors=True)
        got = csgraph.dijkstra(m, directed=True, indices=src, return_predecessors=True)
        assert np.array_equal(ref[0], got[0]) and np.array_equal(ref[1], got[1])


def test_small_roadmap_bookkeeping_is_numpys(monkeypatch):
    rng = np.random.default_rng(71)
    x = np.round(rng.uniform(-3, 3, (600, 2)), 0)
    x[::7] = -0.0
    ref_u, ref_inv = np.unique(x, axis=0, return_inverse=True)
    for small in (0, 10_000):
        monkeypatch.setattr(roadmap, "SMALL_ROWS", small)
        u, inv = roadmap.unique_rows(x, return_inverse=True)
        assert np.array_equal(u, ref_u) and np.array_equal(inv, ref_inv.reshape(-1))
    zones = tuple(CircleZone(f"z{k}", tuple(rng.uniform(10, 90, 2)), float(rng.uniform(1, 5))) for k in range(12))
    threats = (Threat("t1", (30.0, 8.0), 5.0, 0.5),)
    for n_zones in (1, 4, 12):
        maps = []
        for small in (0, 10_000):
            monkeypatch.setattr(roadmap, "SMALL_ROWS", small)
            maps.append(roadmap.build_roadmap(zones[:n_zones], threats, np.array([[0.0, 0.0], [99.0, 99.0]])))
        assert all(np.array_equal(getattr(maps[0], f), getattr(maps[1], f)) for f in ("sites_m", "vertices_m", "edges"))
        assert maps[0].edges.dtype == maps[1].edges.dtype


def test_batched_fillets_are_each_paths():
    rng = np.random.default_rng(81)
    polys = _random_corners(rng, 60) + [np.array([[0.0, 0.0], [1.0, 1.0]]), np.array([[2.0, 2.0], [2.0, 2.0], [3.0, 5.0]])]
    cleaned = fillets.clean_polylines(polys)
    assert all(c.tobytes() == fillets._clean_polyline_loop(p).tobytes() for c, p in zip(cleaned, polys))
    radii = [rng.uniform(0.0, 9.0, max(len(p) - 2, 0)) for p in cleaned]
    many = fillet_geometry.build_paths(cleaned, radii)
    for (path, arcs, used), p, r in zip(many, cleaned, radii):
        ref = _build_path_ref(p, r) if len(p) >= 3 else fillet_geometry.build_path(p, r)
        assert path == ref[0] and arcs == ref[1] and used.tobytes() == ref[2].tobytes()


@pytest.mark.parametrize("direct_pairs", [4096, 8])
def test_fillet_and_check_is_fillet_many_then_check(direct_pairs, monkeypatch):
    """The batched arc test and check (with the resolved paths checked again) against
    fillet_many followed by check_and_cost; random corners often enter a zone."""
    from cosim.planners.decoupled import checks
    for mod in (checks, fillets, obstacles):
        monkeypatch.setattr(mod, "DIRECT_PAIRS", direct_pairs)
    rng = np.random.default_rng(91)
    resolved = 0
    for obst in (_obstacles(), _obstacles_with_polygon()):
        for n in (1, 5, 25):
            polys = [rng.uniform(0, 50, (int(rng.integers(2, 6)), 2)) for _ in range(n)]
            leads = [None if rng.random() < 0.7 else Arc((float(q[0, 0]) + 3.0, float(q[0, 1])), 3.0, np.pi, -0.5)
                     for q in polys]
            got = checks.fillet_and_check(polys, leads, 2.0, obst, 100.0)
            ref = fillets.fillet_many(polys, 2.0, obst)
            paths = [p if lead is None else Path((lead,) + p.segments) for lead, (p, _, _) in zip(leads, ref)]
            bad, cost = checks.check_and_cost(paths, obst, 100.0, [q for _, _, q in ref])
            for (gp, gn, gq, gb, gc), p, (_, rn, rq), b, c in zip(got, paths, ref, bad, cost):
                assert gp == p and gn == rn and gq.tobytes() == rq.tobytes() and gb == b and gc == c
            resolved += sum("would enter" in x for _, ns, _ in ref for x in ns)
    assert resolved
    assert checks.fillet_and_check([], [], 2.0, _obstacles(), 100.0) == []


def test_kept_arc_answers_and_batched_detours_change_nothing(monkeypatch):
    """fillet with the resolution's arc answers kept and its detour steps batched against
    fillet with neither (a limit that turns both off but keeps every test direct)."""
    rng = np.random.default_rng(101)
    obst = _obstacles()
    polys = [rng.uniform(0, 50, (int(rng.integers(3, 6)), 2)) for _ in range(400)]
    fast = [fillets.fillet(p, 8.0, obst) for p in polys]
    monkeypatch.setattr(fillets, "DIRECT_PAIRS", 20)
    slow = [fillets.fillet(p, 8.0, obst) for p in polys]
    for (pa, na, qa), (pb, nb, qb) in zip(fast, slow):
        assert pa == pb and na == nb and qa.tobytes() == qb.tobytes()
    notes = [n for _, ns, _ in fast for n in ns]
    assert any("detour" in n for n in notes) and any("reduced" in n for n in notes)
