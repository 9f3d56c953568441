"""What the loop records to: the recorder's side of the loop, as a protocol.

:class:`cosim.record.writer.Recorder` and :class:`cosim.record.null.NullRecorder` satisfy it;
the sim layer names it without importing the record layer.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Protocol

from cosim.planners.plan import Plan
from cosim.scenario.model import Scenario
from cosim.sim.sample import UavSample


class RecorderLike(Protocol):
    """What the loop records to (:class:`cosim.record.writer.Recorder` and its null twin)."""

    pose_rate_hz: float

    def scene(self, t_s: float, scenario: Scenario, *, target_states: Mapping[str, str] = ...,
              threat_states: Mapping[str, str] = ...) -> None: ...
    def plan(self, t_s: float, plan: Plan) -> None: ...
    def pose_due(self, tick: int, tick_hz: float) -> bool: ...
    def uav(self, t_s: float, uav_id: str, s: UavSample) -> None: ...
    def poses(self, t_s: float, samples: Iterable[tuple[str, UavSample]]) -> None: ...
    def event(self, t_s: float, text: str, *, level: str = ..., kind: str = ..., subject: str = ...) -> None: ...
