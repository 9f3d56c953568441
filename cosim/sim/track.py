"""The flown track of one UAV, sampled at the guidance rate.

Appending keeps the tick's state record (no row is built) so the per-step loop stays cheap;
every metric is computed afterwards from the arrays (:mod:`cosim.sim.metrics`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cosim.flight.vehicle import AircraftState

#: Columns of a track, in order; every one is SI (angles in radians, course clockwise from north).
COLUMNS = ("t_s", "x_m", "y_m", "altitude_m", "airspeed_mps", "course_rad", "course_cmd_rad",
           "bank_rad", "load_factor", "throttle", "xtrack_m")


class TrackRecorder:
    """Accumulates samples; :meth:`freeze` returns the immutable :class:`Track`.

    A sample keeps the tick's :class:`AircraftState` itself (already built for guidance) and
    the command's two values, each in a list of floats (no container per sample, which the
    garbage collector would track): no per-tick row is assembled, the columns are cut out of
    the states once, at :meth:`freeze`.
    """

    __slots__ = ("_course_cmds", "_states", "_xtracks")

    def __init__(self) -> None:
        self._states: list[AircraftState] = []
        self._course_cmds: list[float] = []
        self._xtracks: list[float] = []

    def append(self, state: AircraftState, course_cmd_rad: float, xtrack_m: float) -> None:
        """One sample: the aircraft's state and the guidance's course command and cross-track."""
        self._states.append(state)
        self._course_cmds.append(course_cmd_rad)
        self._xtracks.append(xtrack_m)

    def __len__(self) -> int:
        return len(self._states)

    def freeze(self) -> "Track":
        states = np.asarray(self._states, dtype=float).reshape(-1, len(AircraftState._fields))
        cmds = {"course_cmd_rad": self._course_cmds, "xtrack_m": self._xtracks}
        a = np.empty((len(states), len(COLUMNS)))
        for j, name in enumerate(COLUMNS):
            if name in cmds:
                a[:, j] = cmds[name]
            else:
                a[:, j] = states[:, AircraftState._fields.index(name)]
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
