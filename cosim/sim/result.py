"""Result records of a co-simulation run and their contract JSON."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

from cosim.planners.plan import Plan
from cosim.sim.metrics import Separation, UavMetrics
from cosim.sim.release import Escape
from cosim.sim.track import Track

#: UAV end states (contract): done, timeout, lost (shot down or crashed), diverged.
UAV_STATUSES = ("done", "timeout", "lost", "diverged")


@dataclass(frozen=True)
class UavResult:
    uav_id: str
    status: str
    reason: str
    metrics: UavMetrics
    track: Track
    guidance_issues: tuple[str, ...] = ()
    #: The best escape from the release state; reported when no manoeuvre stays clear.
    release: Escape | None = None

    def to_json(self) -> dict[str, Any]:
        m = self.metrics.to_json()
        out: dict[str, Any] = {"status": self.status}
        if self.status != "done" or self.reason:
            out["reason"] = self.reason
        out.update(m)
        if self.guidance_issues:
            out["guidance_issues"] = list(self.guidance_issues)
        if self.release is not None and self.release.unavoidable:
            out["release"] = self.release.to_json()
        return out


@dataclass(frozen=True)
class Event:
    """Something that happened during a run (contract ``events``)."""

    time_s: float
    kind: str
    subject: str
    outcome: str

    def to_json(self) -> dict[str, Any]:
        return {"time_s": round(self.time_s, 3), "kind": self.kind, "subject": self.subject,
                "outcome": self.outcome}


@dataclass(frozen=True)
class Replan:
    time_s: float
    trigger: str
    planner: str
    solve_s: float
    status: str

    def to_json(self) -> dict[str, Any]:
        return {"time_s": round(self.time_s, 3), "trigger": self.trigger, "planner": self.planner,
                "solve_s": round(self.solve_s, 6), "status": self.status}


@dataclass(frozen=True)
class FlightResult:
    """A whole run: the first plan, every UAV's flight, the events and replans."""

    plan: Plan
    uavs: Mapping[str, UavResult]
    sim_s: float
    wall_s: float
    rate_hz: float
    status: str = "complete"
    mcap: str | None = None
    #: The Foxglove layout written beside the log (``LOG.layout.json``), if any.
    layout: str | None = None
    events: tuple[Event, ...] = ()
    replans: tuple[Replan, ...] = ()
    mission: Mapping[str, Any] = field(default_factory=dict)
    #: The closest approach of any two flown UAVs (``None`` with fewer than two).
    separation: Separation | None = None

    def to_json(self) -> dict[str, Any]:
        flight: dict[str, Any] = {
            "sim_s": round(self.sim_s, 3), "wall_s": round(self.wall_s, 3), "rate_hz": self.rate_hz,
            "status": self.status,
            "uavs": {k: v.to_json() for k, v in self.uavs.items()},
        }
        if self.separation is not None:
            flight.update(self.separation.to_json())
        out: dict[str, Any] = {"plan": self.plan.to_json(), "flight": flight, "mcap": self.mcap}
        if self.events or self.replans or self.mission:
            out["events"] = [e.to_json() for e in self.events]
            out["replans"] = [r.to_json() for r in self.replans]
            if self.mission:
                out["mission"] = dict(self.mission)
        return out
