"""The lock-step co-simulation loop.

One process, one JSBSim ``FGFDMExec`` per aircraft, all advanced together. Each guidance
tick reads like the block diagram::

    for every flying UAV:
        state   = aircraft.state()                       # JSBSim, SI units
        command = guidance.update(state)                 # path following -> course, speed
        track.append(state, command)                     # for the metrics
        recorder.uav(state, command)                     # MCAP, at the pose rate
        checks: no-fly zone, end of path, time limit     # status changes
        aircraft.step(command, n)                        # autopilot + flight model
    mission.tick(...)                                    # events -> replans

Everything measured is computed from the tracks after the run (:mod:`cosim.sim.metrics`).
"""

from __future__ import annotations

import math
import time
from typing import Protocol

from cosim.flight.guidance import PathFollower
from cosim.flight.vehicle import FlightDiverged, Vehicle
from cosim.planners import make_plan
from cosim.planners.path import Path
from cosim.planners.plan import Plan
from cosim.record.writer import UavSample
from cosim.scenario.model import Scenario
from cosim.sim.agent import UavAgent, course_deg
from cosim.sim.metrics import compute_metrics
from cosim.sim.options import FlyOptions
from cosim.sim.result import Event, FlightResult, Replan, UavResult


class RecorderLike(Protocol):
    pose_rate_hz: float

    def scene(self, t_s: float, scenario: Scenario, **kw: object) -> None: ...
    def plan(self, t_s: float, plan: Plan) -> None: ...
    def uav(self, t_s: float, uav_id: str, s: UavSample) -> None: ...
    def event(self, t_s: float, text: str, **kw: object) -> None: ...


class CoSimulation:
    """Plan a scenario, then fly every UAV in JSBSim through guidance and autopilot.

    Parameters
    ----------
    scenario : Scenario
    planner : str
        ``"decoupled"`` or ``"combined"``.
    options : FlyOptions
    recorder : Recorder or NullRecorder
    plan : Plan, optional
        Fly this plan instead of planning (e.g. a plan under test).
    """

    def __init__(self, scenario: Scenario, planner: str, *, options: FlyOptions | None = None,
                 recorder: RecorderLike, plan: Plan | None = None) -> None:
        self.scenario = scenario
        self.planner = planner
        self.options = options or FlyOptions()
        self.recorder = recorder
        self.plan: Plan | None = plan
        self.agents: dict[str, UavAgent] = {}
        self.events: list[Event] = []
        self.replans: list[Replan] = []
        self.t_s = 0.0
        self._wall0 = time.perf_counter()
        self._rate_hz = 0.0
        self._time_limit_s = 0.0

    # -- set-up ----------------------------------------------------------------------------
    def _make_plan(self) -> Plan:
        if self.plan is None:
            self.plan = make_plan(self.scenario, self.planner)
        return self.plan

    def _launch(self, plan: Plan) -> None:
        sc, opt = self.scenario, self.options
        for u in sc.uavs:
            vehicle = Vehicle(sc.aircraft_dir, origin=sc.origin, position_m=u.position_m,
                              altitude_m=sc.altitude_m, course_rad=u.course_rad,
                              airspeed_mps=None, rate_hz=opt.rate_hz, wind=opt.wind)
            env = vehicle.envelope
            up = plan.uavs.get(u.id)
            path = up.path if up is not None and up.targets else _straight_ahead(u.position_m, u.course_rad)
            follower = PathFollower(path, airspeed_mps=env.cruise_mps, min_turn_radius_m=env.min_turn_radius_m)
            agent = UavAgent(u.id, vehicle, follower, env.cruise_mps, sc.altitude_m)
            agent.paths.append((0.0, path))
            agent.targets = up.targets if up is not None else ()
            self.agents[u.id] = agent
        first = next(iter(self.agents.values()))
        self._rate_hz = 1.0 / first.vehicle.dt_s
        self._steps_per_tick = max(1, round(self._rate_hz / opt.guidance_hz))
        if opt.time_limit_s is not None:
            self._time_limit_s = opt.time_limit_s
        else:
            longest = max((a.paths[0][1].length_m for a in self.agents.values()), default=0.0)
            cruise = min(a.airspeed_cmd_mps for a in self.agents.values())
            self._time_limit_s = 2.0 * longest / cruise + 30.0

    # -- the loop --------------------------------------------------------------------------
    def run(self) -> FlightResult:
        """Plan and fly to the end; returns the result (also on a UAV loss or timeout)."""
        plan = self._make_plan()
        rec = self.recorder
        rec.scene(0.0, self.scenario)
        rec.plan(0.0, plan)
        self._event(0.0, "plan", plan.planner, f"{plan.status}, cost {plan.cost_m:.1f} m, "
                    f"solve {plan.solve_s * 1e3:.1f} ms")
        self._launch(plan)
        pose_dt = 1.0 / rec.pose_rate_hz if rec.pose_rate_hz > 0 else math.inf
        n = self._steps_per_tick
        while any(a.flying for a in self.agents.values()):
            for agent in self.agents.values():
                if agent.flying:
                    self._tick(agent, n, pose_dt)
            self.t_s = max((a.last_state.t_s for a in self.agents.values() if a.last_state), default=0.0)
        return self.result()

    def _tick(self, a: UavAgent, n: int, pose_dt: float) -> None:
        st = a.vehicle.state()
        t = st.t_s
        cmd = a.follower.update(t, st.x_m, st.y_m, st.course_rad, st.groundspeed_mps)
        a.last_state, a.last_cmd = st, cmd
        a.sample(st, cmd)
        if t >= a.next_pose_s:
            a.next_pose_s = t + pose_dt
            self.recorder.uav(t, a.uav_id, UavSample(
                x_m=st.x_m, y_m=st.y_m, altitude_m=st.altitude_m, roll_rad=st.bank_rad,
                pitch_rad=st.pitch_rad, heading_rad=st.heading_rad, airspeed_mps=st.airspeed_mps,
                course_deg=course_deg(st.course_rad), course_cmd_deg=course_deg(cmd.course_cmd_rad),
                xtrack_m=cmd.xtrack_m, throttle=st.throttle, bank_deg=math.degrees(st.bank_rad)))
        if self._check_zones(a, t):
            return
        if cmd.done:
            self._path_done(a, t)
            if not a.flying:
                return
        if t >= self._time_limit_s:
            a.end("timeout", f"time limit {self._time_limit_s:.1f} s reached before the end of the path", t)
            self._event(t, "timeout", a.uav_id, a.reason)
            return
        try:
            a.vehicle.step(cmd.course_cmd_rad, a.airspeed_cmd_mps, a.altitude_cmd_m, n=n)
        except FlightDiverged as exc:
            a.end("diverged", str(exc), t)
            self._event(t, "diverged", a.uav_id, str(exc))

    def _check_zones(self, a: UavAgent, t: float) -> bool:
        """Online no-fly-zone check; True when the UAV was lost."""
        st = a.last_state
        for z in self.scenario.nfz:
            if z.appears_s <= t and z.signed_distance_m((st.x_m, st.y_m)) < 0.0:
                if self.options.nfz_policy == "crash":
                    a.end("lost", f"crashed: entered no-fly zone {z.id} at t = {t:.2f} s", t)
                    self._event(t, "crash", a.uav_id, a.reason)
                    return True
                if z.id not in a.inside_zones:
                    a.inside_zones.add(z.id)
                    self._event(t, "incursion", a.uav_id, f"entered no-fly zone {z.id}")
            else:
                a.inside_zones.discard(z.id)
        return False

    def _path_done(self, a: UavAgent, t: float) -> None:
        opt = self.options
        if a.phase == "mission":
            self._event(t, "path-complete", a.uav_id, f"passed the end of its path ({', '.join(a.targets) or 'no target'})")
            a.mission_done_s = t
            if opt.after == "stop":
                a.end("done", "", t)
            elif opt.after == "loiter":
                a.follow(t, _orbit_path(a, t), (), phase="loiter")
                a.loiter_until_s = t + opt.loiter_s
            else:
                a.follow(t, self._home_path(a), (), phase="home")
        elif a.phase == "home":
            a.end("done", "", t)
            self._event(t, "home", a.uav_id, "returned to base")
        elif a.phase == "loiter" and t >= a.loiter_until_s:
            a.end("done", "", t)

    def _home_path(self, a: UavAgent) -> Path:
        from cosim.planners.decoupled import plan_home

        st = a.last_state
        return plan_home(self.scenario, (st.x_m, st.y_m), st.course_rad)

    # -- output ----------------------------------------------------------------------------
    def _event(self, t: float, kind: str, subject: str, outcome: str, level: str = "info") -> None:
        self.events.append(Event(t, kind, subject, outcome))
        self.recorder.event(t, f"{kind} {subject}: {outcome}", level=level, kind=kind, subject=subject)

    def result(self, status: str = "complete") -> FlightResult:
        """The result so far (callable after an interruption too)."""
        sc = self.scenario
        uavs = {}
        for uid, a in self.agents.items():
            track = a.track.freeze()
            targets = {tid: sc.target(tid).position_m for tid in _all_targets(self.plan, uid)}
            metrics = compute_metrics(track, sc, paths=a.paths, targets=targets,
                                      altitude_cmd_m=a.altitude_cmd_m,
                                      following_until_s=a.mission_done_s)
            status_ = a.status if a.status != "flying" else ("timeout" if status == "complete" else "interrupted")
            issues = tuple(f"{i.kind}: {i.detail}" for i in getattr(a.follower, "issues", ()))
            uavs[uid] = UavResult(uid, status_, a.reason, metrics, track, issues)
        return FlightResult(plan=self.plan, uavs=uavs, sim_s=self.t_s,
                            wall_s=time.perf_counter() - self._wall0, rate_hz=round(self._rate_hz, 3),
                            status=status, events=tuple(self.events), replans=tuple(self.replans))


def _all_targets(plan: Plan | None, uid: str) -> tuple[str, ...]:
    if plan is None or uid not in plan.uavs:
        return ()
    return tuple(dict.fromkeys(plan.uavs[uid].targets))


def _straight_ahead(p: tuple[float, float], course_rad: float, length_m: float = 50.0) -> Path:
    return Path.polyline([p, (p[0] + length_m * math.sin(course_rad), p[1] + length_m * math.cos(course_rad))])


def _orbit_path(a: UavAgent, t: float) -> Path:
    from cosim.planners.path import Arc

    st = a.last_state
    r = a.follower.min_turn_radius_m * 1.2
    # Orbit to the right of the current course, through the current position.
    cx = st.x_m + r * math.cos(st.course_rad)
    cy = st.y_m - r * math.sin(st.course_rad)
    start = math.atan2(st.y_m - cy, st.x_m - cx)
    return Path((Arc((cx, cy), r, start, -2 * math.pi * 20),))


__all__ = ["CoSimulation"]
