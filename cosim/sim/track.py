"""The flown track of one UAV, sampled at the guidance rate.

Appending is plain list work so the per-step loop stays cheap; every metric is computed
afterwards from the arrays (:mod:`cosim.sim.metrics`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Columns of a track, in order; every one is SI (angles in radians, course clockwise from north).
COLUMNS = ("t_s", "x_m", "y_m", "altitude_m", "airspeed_mps", "course_rad", "course_cmd_rad",
           "bank_rad", "load_factor", "throttle", "xtrack_m")


class TrackRecorder:
    """Accumulates samples; :meth:`freeze` returns the immutable :class:`Track`."""

    __slots__ = ("_rows",)

    def __init__(self) -> None:
        self._rows: list[tuple[float, ...]] = []

    def append(self, t_s: float, x_m: float, y_m: float, altitude_m: float, airspeed_mps: float,
               course_rad: float, course_cmd_rad: float, bank_rad: float, load_factor: float,
               throttle: float, xtrack_m: float) -> None:
        self._rows.append((t_s, x_m, y_m, altitude_m, airspeed_mps, course_rad, course_cmd_rad,
                           bank_rad, load_factor, throttle, xtrack_m))

    def __len__(self) -> int:
        return len(self._rows)

    def freeze(self) -> "Track":
        a = np.asarray(self._rows, dtype=float).reshape(-1, len(COLUMNS))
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
