"""Missions: what happens in the world while the aircraft fly.

:class:`StaticMission` is the thesis's comparison (Chapter 4): plan once with what is known
at t = 0, fly, stop. :class:`DynamicMission` is the thesis's Simulink simulation (Chapter 2.2
and Appendix B): targets are classified, misidentified, attacked and assessed; threats fire;
UAVs are lost; pop-up targets, threats and zones appear; every event replans; UAVs with
nothing to do return to base. All random draws come from one seeded generator, in the order
the events happen, so a seed reproduces a mission exactly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np

from cosim.scenario.model import Scenario, Target, Threat, Uav

if TYPE_CHECKING:
    from cosim.sim.loop import CoSimulation

#: Target states, in life-cycle order. "misidentified" and "destroyed" are final.
TARGET_STATES = ("unclassified", "classified", "attacked", "assessed", "destroyed", "misidentified")
FINAL_TARGET_STATES = ("destroyed", "misidentified")


@dataclass
class TargetStatus:
    target: Target
    state: str
    known: bool
    #: UAVs inside the sensor radius now: a pass counts once, on entry.
    inside: set[str] = field(default_factory=set)
    attacks: int = 0

    @property
    def active(self) -> bool:
        return self.known and self.state not in FINAL_TARGET_STATES


@dataclass
class ThreatStatus:
    threat: Threat
    known: bool
    active: bool = True
    #: UAVs inside the range now, and those it has fired at.
    inside: set[str] = field(default_factory=set)
    fired_at: set[str] = field(default_factory=set)


class StaticMission:
    """Plan once with the objects known at t = 0; nothing happens during the flight."""

    dynamic = False

    def __init__(self, scenario: Scenario, seed: int = 0) -> None:
        self.scenario = scenario

    def known_world(self) -> Scenario:
        sc = self.scenario
        return replace(sc, targets=tuple(t for t in sc.targets if t.appears_s <= 0.0),
                       threats=tuple(t for t in sc.threats if t.appears_s <= 0.0),
                       nfz=tuple(z for z in sc.nfz if z.appears_s <= 0.0))

    def tick(self, sim: "CoSimulation", t_s: float) -> None:
        """Nothing happens in the thesis's comparison."""

    def on_lost(self, sim: "CoSimulation", uav_id: str, t_s: float) -> None:
        """A loss ends that UAV's flight; the others fly on with their plans."""

    def finished(self, sim: "CoSimulation") -> bool:
        return not any(a.flying for a in sim.agents.values())

    def has_work(self) -> bool:
        """Whether a known target still needs a visit."""
        return False

    def summary(self) -> dict:
        return {}

    def target_states(self) -> dict[str, str]:
        return {t.id: t.state for t in self.scenario.targets if t.appears_s <= 0.0}

    def threat_states(self) -> dict[str, str]:
        return {t.id: "active" for t in self.scenario.threats if t.appears_s <= 0.0}


class DynamicMission(StaticMission):
    """The thesis's dynamic mission; see the module docstring."""

    dynamic = True

    def __init__(self, scenario: Scenario, seed: int = 0) -> None:
        super().__init__(scenario, seed)
        self.options = scenario.mission
        self.rng = np.random.default_rng(seed)
        self.targets = {t.id: TargetStatus(t, t.state, known=t.appears_s <= 0.0) for t in scenario.targets}
        self.threats = {t.id: ThreatStatus(t, known=t.appears_s <= 0.0) for t in scenario.threats}
        self.zones_known = {z.id: z.appears_s <= 0.0 for z in scenario.nfz}
        self.ended_s: float | None = None
        self.end_reason = ""

    # -- what the planners see -------------------------------------------------------------
    def known_world(self) -> Scenario:
        sc = self.scenario
        # What has appeared is simply known now: planners see no pop-up times.
        return replace(
            sc,
            targets=tuple(replace(s.target, appears_s=0.0, state=s.state) for s in self.targets.values() if s.active),
            threats=tuple(replace(s.threat, appears_s=0.0) for s in self.threats.values() if s.known and s.active),
            nfz=tuple(replace(z, appears_s=0.0) for z in sc.nfz if self.zones_known[z.id]),
        )

    def snapshot(self, sim: "CoSimulation") -> Scenario:
        """The known world with every flying UAV at its current position and velocity (and,
        with ``replan_turn_in``, decoupled paths that start from its course)."""
        uavs = []
        for a in sim.agents.values():
            if a.flying and a.last_state is not None:
                st = a.last_state
                v = (st.vx_mps, st.vy_mps)
                if math.hypot(*v) < 1e-3:
                    v = (math.sin(st.course_rad), math.cos(st.course_rad))
                uavs.append(Uav(a.uav_id, (st.x_m, st.y_m), v))
        world = replace(self.known_world(), uavs=tuple(uavs))
        if self.options.replan_turn_in and not world.planner.decoupled.turn_in:
            world = replace(world, planner=replace(world.planner, decoupled=replace(
                world.planner.decoupled, turn_in=True)))
        return world

    # -- events ----------------------------------------------------------------------------
    def tick(self, sim: "CoSimulation", t_s: float) -> None:
        triggers: list[str] = []
        triggers += self._popups(sim, t_s)
        triggers += self._threats(sim, t_s)
        triggers += self._targets(sim, t_s)
        if triggers and not self.finished(sim):
            sim.replan(t_s, "; ".join(triggers))
        self._check_end(sim, t_s)

    def on_lost(self, sim: "CoSimulation", uav_id: str, t_s: float) -> None:
        if any(a.flying for a in sim.agents.values()):
            sim.replan(t_s, f"{uav_id} lost")
        self._check_end(sim, t_s)

    def _popups(self, sim: "CoSimulation", t: float) -> list[str]:
        out = []
        for s in self.targets.values():
            if not s.known and s.target.appears_s <= t:
                s.known = True
                out.append(f"pop-up target {s.target.id}")
                sim.event(t, "popup-target", s.target.id, f"appeared at {_xy(s.target.position_m)}")
        for s in self.threats.values():
            if not s.known and s.threat.appears_s <= t:
                s.known = True
                out.append(f"pop-up threat {s.threat.id}")
                sim.event(t, "popup-threat", s.threat.id,
                          f"appeared at {_xy(s.threat.position_m)}, range {s.threat.range_m:g} m, POK {s.threat.pok:g}")
        for z in self.scenario.nfz:
            if not self.zones_known[z.id] and z.appears_s <= t:
                self.zones_known[z.id] = True
                out.append(f"pop-up no-fly zone {z.id}")
                sim.event(t, "popup-zone", z.id, "appeared")
                sim.check_escapes(t, z.id)
        return out

    def _threats(self, sim: "CoSimulation", t: float) -> list[str]:
        out = []
        for s in self.threats.values():
            if not (s.known and s.active):
                continue
            thr = s.threat
            for a in sim.agents.values():
                if not a.flying or a.last_state is None:
                    continue
                st = a.last_state
                inside = math.hypot(st.x_m - thr.position_m[0], st.y_m - thr.position_m[1]) < thr.range_m
                if not inside:
                    s.inside.discard(a.uav_id)
                    continue
                if a.uav_id in s.inside:
                    continue
                s.inside.add(a.uav_id)
                if a.uav_id in s.fired_at:
                    continue
                s.fired_at.add(a.uav_id)
                hit = float(self.rng.random()) < thr.pok
                if hit:
                    a.end("lost", f"shot down by {thr.id} (POK {thr.pok:g}) at t = {t:.2f} s", t)
                    sim.event(t, "shot-down", a.uav_id, f"{thr.id} fired and hit (POK {thr.pok:g})", level="warning")
                    out.append(f"{a.uav_id} shot down by {thr.id}")
                else:
                    sim.event(t, "threat-fired", thr.id, f"fired at {a.uav_id} and missed (POK {thr.pok:g})")
                    out.append(f"{thr.id} fired")
                if self.options.threats_fire == "once":
                    s.active = False
                    sim.event(t, "threat-inactive", thr.id, "fired; no longer active")
                    break
        return out

    def _targets(self, sim: "CoSimulation", t: float) -> list[str]:
        out = []
        r = self.options.sensor_radius_m
        for s in self.targets.values():
            if not s.active:
                continue
            p = s.target.position_m
            for a in sim.agents.values():
                if not a.flying or a.last_state is None:
                    continue
                st = a.last_state
                if math.hypot(st.x_m - p[0], st.y_m - p[1]) >= r:
                    s.inside.discard(a.uav_id)
                    continue
                if a.uav_id in s.inside:
                    continue
                s.inside.add(a.uav_id)
                out.append(self._visit(sim, s, a.uav_id, t))
                break  # one state change per target per tick
        return out

    def _visit(self, sim: "CoSimulation", s: TargetStatus, uav_id: str, t: float) -> str:
        tid = s.target.id
        if s.state == "unclassified":
            if float(self.rng.random()) < self.options.p_misidentify:
                s.state = "misidentified"
                sim.event(t, "misidentified", tid, f"classified by {uav_id}: misidentified, dismissed")
            else:
                s.state = "classified"
                sim.event(t, "classified", tid, f"classified by {uav_id}: a real target")
        elif s.state == "classified":
            s.state = "attacked"
            s.attacks += 1
            sim.event(t, "attacked", tid, f"attacked by {uav_id} (attack {s.attacks})")
        elif s.state == "attacked":
            if float(self.rng.random()) < self.options.p_survive_attack:
                s.state = "classified"
                sim.event(t, "assessed", tid, f"assessed by {uav_id}: survived the attack, attack again")
            else:
                s.state = "destroyed"
                sim.event(t, "destroyed", tid, f"assessed by {uav_id}: destroyed, removed")
        return f"{tid} {s.state} by {uav_id}"

    def _check_end(self, sim: "CoSimulation", t: float) -> None:
        if self.ended_s is not None:
            return
        flying = [a for a in sim.agents.values() if a.flying]
        if not flying:
            if any(a.status == "timeout" for a in sim.agents.values()):
                self._end(sim, t, f"mission time limit {self.options.time_limit_s:g} s")
            else:
                self._end(sim, t, "no UAV left")
        elif not any(s.active or not s.known for s in self.targets.values()) and all(
                a.phase in ("home-loiter",) for a in flying):
            for a in flying:
                a.end("done", "", t)
            self._end(sim, t, "every target destroyed or dismissed; every UAV home")

    def _end(self, sim: "CoSimulation", t: float, reason: str) -> None:
        self.ended_s, self.end_reason = t, reason
        sim.event(t, "mission-end", "mission", reason)

    def finished(self, sim: "CoSimulation") -> bool:
        return self.ended_s is not None or not any(a.flying for a in sim.agents.values())

    def has_work(self) -> bool:
        return any(s.active for s in self.targets.values())

    # -- reporting -------------------------------------------------------------------------
    def target_states(self) -> dict[str, str]:
        return {k: (s.state if s.known else "popup-pending") for k, s in self.targets.items()}

    def threat_states(self) -> dict[str, str]:
        return {k: ("popup-pending" if not s.known else "active" if s.active else "inactive")
                for k, s in self.threats.items()}

    def summary(self) -> dict:
        states = self.target_states()
        return {
            "end": self.end_reason or "time limit",
            "end_s": None if self.ended_s is None else round(self.ended_s, 3),
            "targets": states,
            "targets_destroyed": sorted(k for k, v in states.items() if v == "destroyed"),
            "targets_dismissed": sorted(k for k, v in states.items() if v == "misidentified"),
            "threats": self.threat_states(),
        }


def _xy(p: tuple[float, float]) -> str:
    return f"({p[0]:g}, {p[1]:g})"


def make_mission(scenario: Scenario, seed: int = 0) -> StaticMission:
    return DynamicMission(scenario, seed) if scenario.mission.dynamic else StaticMission(scenario, seed)
