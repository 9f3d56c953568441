"""The human summary of a run: a table per UAV, then the events."""

from __future__ import annotations

from cosim.sim.result import FlightResult


def format_result(result: FlightResult) -> str:
    p = result.plan
    lines = [
        f"{p.scenario}: {p.planner} plan {p.status}, cost {p.cost_m:.1f} m, solve {p.solve_s * 1e3:.1f} ms",
        f"flight: {result.sim_s:.1f} s simulated in {result.wall_s:.2f} s at {result.rate_hz:g} Hz "
        f"({result.sim_s / max(result.wall_s, 1e-9):.0f}x real time)",
        "",
        f"{'uav':<8}{'status':<10}{'planned':>9}{'flown':>9}{'xtrk max':>10}{'xtrk mean':>10}"
        f"{'nfz':>5}{'nfz s':>7}{'depth':>7}{'threat s':>9}{'p_kill':>8}{'bank max':>9}",
    ]
    for uid, u in result.uavs.items():
        m = u.metrics
        lines.append(
            f"{uid:<8}{u.status:<10}{m.planned_m:>8.1f}m{m.flown_m:>8.1f}m{m.xtrack_max_m:>9.2f}m"
            f"{m.xtrack_mean_m:>9.2f}m{m.nfz_incursions:>5d}{m.nfz_time_s:>7.2f}{m.nfz_depth_max_m:>6.2f}m"
            f"{m.threat_time_s:>9.2f}{m.p_kill:>8.3f}{m.bank_max_deg:>8.1f}°")
    lines.append("")
    lines.append("targets (closest approach of the flown track):")
    for uid, u in result.uavs.items():
        for tid, tp in u.metrics.targets.items():
            lines.append(f"  {uid} -> {tid}: {tp.miss_m:.2f} m at t = {tp.time_s:.2f} s")
    notes = [(uid, r) for uid, u in result.uavs.items() if u.reason for r in [u.reason]]
    issues = [(uid, i) for uid, u in result.uavs.items() for i in u.guidance_issues]
    released = [(uid, u.release) for uid, u in result.uavs.items()
                if u.release is not None and u.release.unavoidable]
    if notes or issues or released:
        lines.append("")
        lines.extend(f"  {uid}: {e.describe()}" for uid, e in released)
        lines.extend(f"  {uid}: {r}" for uid, r in notes)
        lines.extend(f"  {uid}: guidance: {i}" for uid, i in issues)
    if result.events and (result.replans or len(result.events) > 2):
        lines.append("")
        lines.append("events:")
        lines.extend(f"  t = {e.time_s:7.2f} s  {e.kind:<14} {e.subject:<8} {e.outcome}" for e in result.events)
    if result.mcap:
        lines.append("")
        layout = f"; layout: {result.layout}" if result.layout else ""
        lines.append(f"log: {result.mcap}  (open it in Foxglove{layout})")
    return "\n".join(lines)
