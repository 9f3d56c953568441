"""The flown track of one UAV, sampled at the guidance rate.

Appending copies the tick's state values into a flat list (no row is built), so the
per-step loop stays cheap; every metric is computed afterwards from the arrays
(:mod:`cosim.sim.metrics`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cosim.flight.vehicle import AircraftState

#: Columns of a track, in order; every one is SI (angles in radians, course clockwise from north).
COLUMNS = ("t_s", "x_m", "y_m", "altitude_m", "airspeed_mps", "course_rad", "course_cmd_rad",
           "bank_rad", "load_factor", "throttle", "xtrack_m")


#: Where a sample's time and bank sit in it (the state's fields come first).
_T = AircraftState._fields.index("t_s")
_BANK = AircraftState._fields.index("bank_rad")


class TrackRecorder:
    """Accumulates samples; :meth:`freeze` returns the immutable :class:`Track`.

    A sample's values go straight into one flat list of floats: the tick's
    :class:`AircraftState` fields, then the command's two values. No per-tick row or
    container is kept. An :class:`AircraftState` kept per sample (a named tuple, which the
    garbage collector never untracks as it does plain tuples of floats) made every sample a
    survivor of the young generation: a 20-UAV fleet flight ran 69 collections inside its
    loop, one of them a full one, where the flat list runs none (floats are not tracked).
    (``array('d').extend`` would hold 8 bytes a value instead of a pointer to the float, but
    takes about 1.5 us per sample against 0.15 us.)
    """

    __slots__ = ("_data",)

    #: Values per sample: the state's fields, then the course command and the cross-track.
    WIDTH = len(AircraftState._fields) + 2

    def __init__(self) -> None:
        self._data: list[float] = []

    def append(self, state: AircraftState, course_cmd_rad: float, xtrack_m: float) -> None:
        """One sample: the aircraft's state and the guidance's course command and cross-track."""
        data = self._data
        data.extend(state)
        data.append(course_cmd_rad)
        data.append(xtrack_m)

    def __len__(self) -> int:
        return len(self._data) // self.WIDTH

    def roll_rate_rps(self) -> float:
        """The bank's rate of change between the last two samples, rad/s (0 before two)."""
        data, w = self._data, self.WIDTH
        if len(data) < 2 * w:
            return 0.0
        dt = data[-w + _T] - data[-2 * w + _T]
        return (data[-w + _BANK] - data[-2 * w + _BANK]) / dt if dt > 0.0 else 0.0

    def freeze(self) -> "Track":
        rows = np.array(self._data, dtype=float).reshape(-1, self.WIDTH)
        fields = AircraftState._fields
        where = {"course_cmd_rad": len(fields), "xtrack_m": len(fields) + 1}
        a = np.empty((len(rows), len(COLUMNS)))
        for j, name in enumerate(COLUMNS):
            a[:, j] = rows[:, where[name] if name in where else fields.index(name)]
        a.setflags(write=False)
        return Track(a)


@dataclass(frozen=True)
class Track:
    """A flown track: one row per sample, columns :data:`COLUMNS`."""

    data: np.ndarray

    def __len__(self) -> int:
        return len(self.data)

    def column(self, name: str) -> np.ndarray:
        return self.data[:, COLUMNS.index(name)]

    @property
    def t_s(self) -> np.ndarray:
        return self.data[:, 0]

    @property
    def xy_m(self) -> np.ndarray:
        return self.data[:, 1:3]

    @classmethod
    def from_columns(cls, **cols: np.ndarray) -> "Track":
        """Build a track from named columns (missing ones are zero), e.g. in tests."""
        n = len(next(iter(cols.values())))
        a = np.zeros((n, len(COLUMNS)))
        for k, v in cols.items():
            a[:, COLUMNS.index(k)] = v
        a.setflags(write=False)
        return cls(a)
