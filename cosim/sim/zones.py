"""The online no-fly-zone check of one UAV: which zones it is inside at each tick.

A zone is only measured when the UAV may have reached it. The signed distance to a zone
changes by at most the distance flown, and the distance flown since a measurement is at
least the straight line from there (the tick-to-tick chords summed here bound it from
above). So after a zone measured ``d`` metres away, the UAV is provably still outside it
until it has flown ``d``: the zones far from a UAV cost one comparison per tick instead of a
distance (a shapely call for a polygon).
"""

from __future__ import annotations

import math
from typing import Sequence

from cosim.scenario.model import Zone

#: Slack of the bound, metres: the chords' sum carries float rounding, far below this.
CLEARANCE_SLACK_M = 1e-6
#: No zone (shared, never mutated: hits are added by building a new list).
_NONE: list[Zone] = []


class ZoneWatch:
    """The no-fly zones of a run as one UAV meets them.

    Parameters
    ----------
    zones : sequence of Zone
        Every zone of the scenario, pop-ups included (each counts from its ``appears_s``).

    Attributes
    ----------
    inside : frozenset of str
        The ids of the zones the UAV was inside at the last :meth:`check`.
    """

    __slots__ = ("_zones", "_flown_m", "_x_m", "_y_m", "_recheck_m", "inside")

    def __init__(self, zones: Sequence[Zone]) -> None:
        self._zones = tuple(zones)
        #: Chords from tick to tick summed, metres (from the first position checked).
        self._flown_m = 0.0
        self._x_m: float | None = None
        self._y_m = 0.0
        #: Per zone: the distance flown before which the UAV cannot be inside it, metres.
        self._recheck_m = [-math.inf] * len(self._zones)
        self.inside: frozenset[str] = frozenset()

    def check(self, t_s: float, x_m: float, y_m: float) -> list[Zone]:
        """The zones (appeared by ``t_s``, s) that contain ``(x_m, y_m)``, in scenario order;
        :attr:`inside` becomes their ids."""
        if self._x_m is not None:
            self._flown_m += math.hypot(x_m - self._x_m, y_m - self._y_m)
        self._x_m, self._y_m = x_m, y_m
        flown = self._flown_m
        recheck = self._recheck_m
        hits = _NONE
        for k, z in enumerate(self._zones):
            if flown < recheck[k] or z.appears_s > t_s:
                continue
            d = z.signed_distance_m((x_m, y_m))
            if d < 0.0:
                hits = hits + [z]
            else:
                recheck[k] = flown + d - CLEARANCE_SLACK_M
        if hits or self.inside:
            self.inside = frozenset(z.id for z in hits)
        return hits
