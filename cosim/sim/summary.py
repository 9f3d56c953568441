"""The human summary of a run: a table per UAV, then the events."""

from __future__ import annotations

from cosim.sim.result import FlightResult


def _m(x: float | None, width: int, unit: str = "m") -> str:
    return f"{'-':>{width}}" if x is None else f"{x:>{width - len(unit)}.2f}{unit}"


def _phases(result: FlightResult) -> list[str]:
    """Capture and tracking (and, for plans with time steps, the time error) per UAV."""
    timed = any(u.metrics.time_error_max_m is not None for u in result.uavs.values())
    head = (f"{'uav':<8}{'capture':>9}{'capt max':>10}{'trk max':>9}{'trk rms':>9}"
            + (f"{'time max':>10}{'time mean':>10}" if timed else ""))
    lines = [head]
    for uid, u in result.uavs.items():
        m = u.metrics
        row = (f"{uid:<8}{_m(m.capture_s, 9, 's')}{_m(m.xtrack_capture_max_m, 10)}"
               f"{_m(m.xtrack_track_max_m, 9)}{_m(m.xtrack_track_rms_m, 9)}")
        if timed:
            row += f"{_m(m.time_error_max_m, 10)}{_m(m.time_error_mean_m, 10)}"
        lines.append(row)
    return lines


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
    lines.extend(_phases(result))
    if result.separation is not None:
        sep = result.separation
        lines.append(f"separation: {sep.min_m:.2f} m min, {sep.pair[0]}-{sep.pair[1]} at "
                     f"t = {sep.t_s:.2f} s")
    lines.append("")
    lines.append("targets (closest approach of the flown track):")
    for uid, u in result.uavs.items():
        for tid, tp in u.metrics.targets.items():
            late = ("" if tp.arrival_error_s is None
                    else f", {tp.arrival_error_s:+.2f} s against the plan")
            lines.append(f"  {uid} -> {tid}: {tp.miss_m:.2f} m at t = {tp.time_s:.2f} s{late}")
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
