"""The online no-fly-zone check: the same answer as measuring every zone at every tick, with
far zones left unmeasured until the UAV may have reached them."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pytest

from cosim.scenario.model import CircleZone, PolygonZone
from cosim.sim.zones import ZoneWatch


@dataclass(frozen=True)
class _CountedCircle(CircleZone):
    """A circle zone that counts how often it is measured."""

    calls: ClassVar[list[str]] = []

    def signed_distance_m(self, p: tuple[float, float]) -> float:
        self.calls.append(self.id)
        return super().signed_distance_m(p)


def _zones() -> list:
    return [CircleZone("c", (30.0, 0.0), 5.0),
            PolygonZone("p", ((50.0, -4.0), (60.0, -4.0), (60.0, 4.0), (50.0, 4.0))),
            CircleZone("later", (70.0, 0.0), 3.0, appears_s=6.0)]


def _wandering_track(seed: int, n: int = 2000) -> np.ndarray:
    """Points along x weaving across the zones' axis, with noise and a few jumps (ticks of
    any length)."""
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.uniform(0.0, 0.08, n))
    y = 2.0 * np.sin(x / 3.0) + rng.normal(0.0, 0.05, n)
    jumps = rng.integers(0, n, 5)
    y[jumps] += rng.normal(0.0, 3.0, 5)
    return np.column_stack([x, y])


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_every_tick_agrees_with_measuring_every_zone(seed: int) -> None:
    zones = _zones()
    watch = ZoneWatch(zones)
    seen = set()
    for k, (x, y) in enumerate(_wandering_track(seed)):
        t = 0.005 * k
        want = [z for z in zones if z.appears_s <= t and z.signed_distance_m((x, y)) < 0.0]
        got = watch.check(t, float(x), float(y))
        assert [z.id for z in got] == [z.id for z in want], (k, x, y)
        assert watch.inside == frozenset(z.id for z in want)
        seen.update(z.id for z in want)
    assert seen == {"c", "p", "later"}  # the track enters every zone, the pop-up after it appeared


def test_a_far_zone_is_measured_again_only_when_it_may_have_been_reached() -> None:
    _CountedCircle.calls.clear()
    watch = ZoneWatch([_CountedCircle("far", (100.0, 0.0), 10.0)])
    assert watch.check(0.0, 0.0, 0.0) == [] and _CountedCircle.calls == ["far"]  # 90 m away
    x = 0.0
    for k in range(1, 1000):  # 0.1 m per tick: 89.9 m flown before the zone may be reached
        x = 0.1 * k
        watch.check(0.01 * k, x, 0.0)
        if len(_CountedCircle.calls) > 1:
            break
    assert x == pytest.approx(90.0, abs=0.15)


def test_distance_flown_counts_every_turn_not_the_straight_line() -> None:
    """Flying in circles far from a zone: the chords summed reach its distance first."""
    _CountedCircle.calls.clear()
    watch = ZoneWatch([_CountedCircle("far", (100.0, 0.0), 10.0)])
    r, n = 5.0, 0
    while len(_CountedCircle.calls) < 2:
        a = 0.05 * n
        watch.check(0.01 * n, r * math.cos(a) - r, r * math.sin(a))
        n += 1
    flown = r * 0.05 * (n - 1)
    assert 90.0 <= flown < 90.5  # measured again once 90 m are flown (chords a little short of arcs)


def test_no_zones() -> None:
    watch = ZoneWatch(())
    assert watch.check(0.0, 1.0, 2.0) == [] and watch.inside == frozenset()
