"""Decoding a MILP solution: waypoints and times match the path's vertices one to one."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from cosim.flight.schedule import leg_speeds_mps, planned_time_s
from cosim.planners.combined import decode


def _plans(monkeypatch, pos: np.ndarray, visits: list[list[tuple[int, str]]]):
    n = pos.shape[1]
    vel = np.zeros_like(pos)
    monkeypatch.setattr(decode, "trajectories", lambda milp, pb, x: (pos, vel, np.zeros_like(pos)))
    monkeypatch.setattr(decode, "visits", lambda milp, pb, x: visits)
    pb = SimpleNamespace(uav_ids=[f"uav{k + 1}" for k in range(pos.shape[0])], steps=n - 1,
                         options=SimpleNamespace(dt_s=0.5))
    plans, _ = decode.uav_plans(None, pb, np.zeros(0))  # type: ignore[arg-type]
    return plans


def test_a_step_that_stays_put_is_no_leg_and_its_wait_is_in_the_next_legs_time(monkeypatch):
    # m1 with the combined planner failed at 156.8 s ("9 times for 6 legs"): a replan whose
    # UAV waited three steps at one point gave a path without those zero-length legs but a
    # time per step.
    pts = [(0, 0), (5, 0), (5, 0), (5, 0), (10, 0), (10, 5)]
    up = _plans(monkeypatch, np.array([pts], dtype=float), [[(5, "t1")]])["uav1"]
    assert len(up.path.segments) == 3
    assert len(up.waypoints_m) == len(up.times_s) == len(up.velocities_mps) == 4
    assert up.times_s.tolist() == [0.0, 0.5, 2.0, 2.5]
    # The leg after the wait is flown over the wait too; the target is where and when planned.
    assert leg_speeds_mps(up.path, up.times_s).tolist() == pytest.approx([10.0, 10.0 / 3.0, 10.0])
    assert up.target_s_m == (15.0,)
    assert planned_time_s(up.path, up.times_s, 15.0) == pytest.approx(2.5)


def test_a_uav_that_never_moves_keeps_its_first_and_last_step(monkeypatch):
    up = _plans(monkeypatch, np.zeros((1, 4, 2)), [[]])["uav1"]
    assert len(up.path.segments) == 1 and up.times_s.tolist() == [0.0, 1.5]
    assert leg_speeds_mps(up.path, up.times_s).tolist() == [0.0]


def test_moving_plans_keep_every_step(monkeypatch):
    pts = [(0, 0), (3, 4), (6, 8)]
    up = _plans(monkeypatch, np.array([pts], dtype=float), [[(2, "t1")]])["uav1"]
    assert up.waypoints_m.tolist() == [[0, 0], [3, 4], [6, 8]] and up.times_s.tolist() == [0.0, 0.5, 1.0]
