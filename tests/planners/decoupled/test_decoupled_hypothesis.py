"""Generated scenarios: a valid plan or NoPlanError with a reason, never another exception."""

from __future__ import annotations

import dataclasses

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cosim.errors import NoPlanError
from cosim.planners.decoupled import plan_decoupled
from cosim.scenario.model import (
    Battlefield,
    CircleZone,
    DecoupledOptions,
    PlannerOptions,
    PolygonZone,
    Scenario,
    Target,
    Threat,
    Uav,
)

coord = st.floats(0.0, 60.0, allow_nan=False)
point = st.tuples(coord, coord)


@st.composite
def zones(draw):
    out = []
    for k in range(draw(st.integers(0, 4))):
        if draw(st.booleans()):
            out.append(CircleZone(f"z{k}", draw(point), draw(st.floats(0.5, 12.0))))
        else:
            x, y = draw(point)
            w, h = draw(st.floats(1.0, 15.0)), draw(st.floats(1.0, 15.0))
            if draw(st.booleans()):
                verts = ((x, y), (x + w, y), (x + w, y + h), (x, y + h))
            else:
                verts = ((x, y), (x + w, y), (x + w / 2, y + h))
            out.append(PolygonZone(f"z{k}", verts))
    return tuple(out)


@st.composite
def scenarios(draw):
    nu = draw(st.integers(1, 4))
    nt = draw(st.integers(1, 4))
    vel = st.tuples(st.floats(-13.0, 13.0), st.floats(-13.0, 13.0)).filter(lambda v: np.hypot(*v) > 0.5)
    uavs = tuple(Uav(f"u{k}", draw(point), draw(vel)) for k in range(nu))
    targets = tuple(Target(f"t{k}", draw(point), draw(st.sampled_from([50.0, 100.0, 300.0])))
                    for k in range(nt))
    threats = tuple(Threat(f"h{k}", draw(point), draw(st.floats(1.0, 10.0)), draw(st.floats(0.0, 1.0)))
                    for k in range(draw(st.integers(0, 2))))
    opts = DecoupledOptions(
        allocation=draw(st.sampled_from(["one-per-uav", "multi"])),
        objective=draw(st.sampled_from(["min-sum", "min-max"])),
        max_tasks_per_uav=draw(st.integers(1, 3)),
        turn_in=draw(st.booleans()),
    )
    return Scenario(name="hyp", battlefield=Battlefield(0, 0, 60, 60), altitude_m=50, aircraft="mav85",
                    uavs=uavs, targets=targets, nfz=draw(zones()), threats=threats,
                    planner=dataclasses.replace(PlannerOptions(), decoupled=opts),
                    base_m=draw(st.one_of(st.none(), point)))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenarios())
def test_plan_or_no_plan(sc):
    try:
        plan = plan_decoupled(sc)
    except NoPlanError as exc:
        assert str(exc).strip()
        return
    assert list(plan.uavs) == [u.id for u in sc.uavs]
    visible = [t for up in plan.uavs.values() for t in up.targets]
    hidden = list(plan.details["hidden_targets"])
    assert set(visible) | set(hidden) == {t.id for t in sc.targets}
    if sc.planner.decoupled.allocation == "multi":
        assert sorted(visible) == sorted(t.id for t in sc.targets)
    for up in plan.uavs.values():
        pts = up.path.sample(0.1, 0.1)
        assert np.allclose(pts[0], sc.uav(up.uav_id).position_m)
        for z in sc.nfz:
            assert min(z.signed_distance_m(tuple(p)) for p in pts) >= -1e-6, (up.uav_id, z.id)
        assert np.isfinite(up.length_m)
