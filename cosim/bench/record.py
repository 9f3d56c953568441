"""Recorder benchmark: a synthetic 6-UAV, 120 s run at 20 Hz poses, recorded and not.

The same loop (scene every 10 s, a plan at 0 s and a replan at 60 s, an event every 5 s,
poses of every UAV at ``pose_rate_hz``) drives a :class:`~cosim.record.Recorder` and a
:class:`~cosim.record.NullRecorder`; the difference is the recorder's own cost. The loop
builds its samples identically in both, so that cost is what remains.
"""

from __future__ import annotations

import math
import statistics
import tempfile
import time
from pathlib import Path
from typing import Any

from cosim.planners.path import Path as PlanPath
from cosim.planners.plan import Plan, UavPlan
from cosim.record import NullRecorder, Recorder, UavSample, read_log
from cosim.scenario.model import Battlefield, CircleZone, Origin, Scenario, Target, Threat, Uav

N_UAVS = 6
RUN_S = 120.0
POSE_RATE_HZ = 20.0

#: Targets. Recording must stay far below real time (at least 50x faster), so that it
#: never decides the speed of a flight; and zstd chunks must at least halve the file against
#: uncompressed chunks of the same run, or compression is not worth its place.
MAX_RECORD_S_PER_SIM_S = 0.02
MAX_ZSTD_SIZE_RATIO = 0.5


class _Uncompressed(Recorder):
    """The same recorder with uncompressed chunks, for the size comparison only."""

    _compression = None


def _scenario() -> tuple[Scenario, str]:
    uavs = tuple(Uav(f"uav{i + 1}", (5.0 + 7.0 * i, 5.0), (0.0, 13.41)) for i in range(N_UAVS))
    targets = tuple(Target(f"targ{i + 1}", (5.0 + 7.0 * i, 45.0)) for i in range(N_UAVS))
    sc = Scenario(name="bench-record", battlefield=Battlefield(0.0, 0.0, 50.0, 50.0), altitude_m=50.0,
                  aircraft="mav85", uavs=uavs, targets=targets,
                  nfz=(CircleZone("nfz1", (25.0, 25.0), 4.0),),
                  threats=(Threat("thr1", (40.0, 30.0), 4.0, 0.3),),
                  origin=Origin(39.65, -79.95, 300.0))
    lines = ["name: bench-record", "battlefield: [0, 0, 50, 50]",
             "origin: {lat_deg: 39.65, lon_deg: -79.95, ground_m: 300}", "altitude_m: 50",
             "aircraft: mav85", "uavs:"]
    lines += [f"  - {{id: {u.id}, position: [{u.position_m[0]}, {u.position_m[1]}], velocity: [0, 13.41]}}"
              for u in uavs]
    lines += ["targets:"] + [f"  - {{id: {t.id}, position: [{t.position_m[0]}, {t.position_m[1]}]}}"
                             for t in targets]
    lines += ["nfz:", "  - {id: nfz1, center: [25, 25], radius_m: 4}",
              "threats:", "  - {id: thr1, position: [40, 30], range_m: 4, pok: 0.3}"]
    return sc, "\n".join(lines) + "\n"


def _plan(sc: Scenario) -> Plan:
    uavs = {}
    for u, t in zip(sc.uavs, sc.targets):
        p = PlanPath.polyline([u.position_m, (u.position_m[0] + 3.0, 25.0), t.position_m])
        uavs[u.id] = UavPlan(u.id, (t.id,), p, p.waypoints())
    return Plan(sc.name, "decoupled", "optimal", 0.0, uavs)


def _drive(rec: Recorder | NullRecorder, sc: Scenario, plan: Plan) -> int:
    """The sim loop's recording calls; returns the number of pose samples."""
    steps = int(RUN_S * POSE_RATE_HZ)
    scene_every = int(10.0 * POSE_RATE_HZ)
    event_every = int(5.0 * POSE_RATE_HZ)
    for i in range(steps):
        t = i / POSE_RATE_HZ
        if i % scene_every == 0:
            rec.scene(t, sc, target_states={"targ1": "classified"})
        if i == 0 or i == steps // 2:
            rec.plan(t, plan)
        if i % event_every == 0:
            rec.event(t, f"tick {i}", kind="bench")
        for k, u in enumerate(sc.uavs):
            h = 0.2 * t + k
            rec.uav(t, u.id, UavSample(u.position_m[0] + math.sin(h), u.position_m[1] + 0.3 * t, 50.0,
                                       0.1 * math.sin(t), 0.02, h, 13.4, math.degrees(h) % 360.0,
                                       math.degrees(h) % 360.0, 0.3 * math.sin(t), 0.6, 5.7))
    rec.close({"bench": True})
    return steps * len(sc.uavs)


def run(quick: bool = False) -> dict[str, Any]:
    """Time recording against not recording; report messages/s and MB written."""
    sc, text = _scenario()
    plan = _plan(sc)
    repeats = 1 if quick else 3
    rec_s, null_s = [], []
    poses = messages = size = 0
    with tempfile.TemporaryDirectory(prefix="cosim-bench-record-") as tmp:
        for r in range(repeats):
            t0 = time.perf_counter()
            poses = _drive(NullRecorder(pose_rate_hz=POSE_RATE_HZ), sc, plan)
            null_s.append(time.perf_counter() - t0)
            path = Path(tmp) / f"run{r}.mcap"
            t0 = time.perf_counter()
            _drive(Recorder(path, scenario=sc, scenario_text=text, pose_rate_hz=POSE_RATE_HZ), sc, plan)
            rec_s.append(time.perf_counter() - t0)
            size = path.stat().st_size
            messages = read_log(path).messages
        raw = Path(tmp) / "uncompressed.mcap"
        _drive(_Uncompressed(raw, scenario=sc, scenario_text=text, pose_rate_hz=POSE_RATE_HZ), sc, plan)
        raw_size = raw.stat().st_size
    rec_med, null_med = statistics.median(rec_s), statistics.median(null_s)
    cost_s = max(rec_med - null_med, 1e-9)
    row = {
        "case": f"{N_UAVS} UAVs, {RUN_S:g} s at {POSE_RATE_HZ:g} Hz",
        "repeats": repeats,
        "messages": messages,
        "mb": round(size / 1e6, 3),
        "mb_uncompressed": round(raw_size / 1e6, 3),
        "record_s": round(rec_med, 4),
        "null_s": round(null_med, 4),
        "messages_per_s": round(messages / cost_s),
        "us_per_pose": round(1e6 * cost_s / poses, 2),
        "bytes_per_pose": round(size / poses, 1),
    }
    per_sim_s = rec_med / RUN_S
    ratio = size / raw_size
    return {
        "name": "recorder",
        "rows": [row],
        "targets": [
            {"what": "recording time / simulated time (6 UAVs, 20 Hz poses)", "value": per_sim_s,
             "limit": MAX_RECORD_S_PER_SIM_S, "ok": per_sim_s < MAX_RECORD_S_PER_SIM_S},
            {"what": "log size, zstd / uncompressed chunks (same run)", "value": ratio,
             "limit": MAX_ZSTD_SIZE_RATIO, "ok": ratio < MAX_ZSTD_SIZE_RATIO},
        ],
    }
