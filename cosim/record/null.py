"""The recorder of a run that is not recorded (``cosim fly --no-record``)."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from types import TracebackType

from cosim.planners.plan import Plan
from cosim.record.logfile import check_rate, exit_status
from cosim.scenario.model import Scenario
from cosim.sim.sample import UavSample

_EMPTY: Mapping[str, str] = {}


class NullRecorder:
    """The same API as :class:`Recorder`, recording nothing (``cosim fly --no-record``)."""

    def __init__(self, path: Path | None = None, *, scenario: Scenario | None = None,
                 scenario_text: str = "", pose_rate_hz: float = 20.0) -> None:
        self.pose_rate_hz = check_rate(pose_rate_hz)
        self.path = None
        self._closed = False

    def __enter__(self) -> "NullRecorder":
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close(status=exit_status(exc_type))

    @property
    def closed(self) -> bool:
        return self._closed

    def scene(self, t_s: float, scenario: Scenario, *, target_states: Mapping[str, str] = _EMPTY,
              threat_states: Mapping[str, str] = _EMPTY) -> None:
        """Record nothing."""

    def plan(self, t_s: float, plan: Plan) -> None:
        """Record nothing."""

    def pose_due(self, tick: int, tick_hz: float) -> bool:
        """Never: nothing is recorded, so the loop builds no pose samples."""
        return False

    def uav(self, t_s: float, uav_id: str, s: UavSample) -> None:
        """Record nothing."""

    def poses(self, t_s: float, samples: Iterable[tuple[str, UavSample]]) -> None:
        """Record nothing."""

    def event(self, t_s: float, text: str, *, level: str = "info", kind: str = "",
              subject: str = "") -> None:
        """Record nothing."""

    def end(self, t_s: float, text: str, summary: Mapping[str, object] | None = None, *,
            status: str = "complete", reason: str = "") -> None:
        """Record nothing; close."""
        self.close(summary, status=status, reason=reason)

    def close(self, summary: Mapping[str, object] | None = None, *, status: str = "complete",
              reason: str = "") -> None:
        """Record nothing; idempotent."""
        self._closed = True
