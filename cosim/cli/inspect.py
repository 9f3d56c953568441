"""``cosim inspect LOG.mcap``: print the summary of a recorded run.

The human output names the scenario, the planner, how the run ended, each UAV's flight
metrics (from the summary stored in the log), the topics with their message counts and the
simulated duration. ``--json`` prints the stored summary (the ``cosim fly --json`` object)
with one more key, ``"log"``: path, status, reason, duration, recovery and, per topic, the
schema and the message count.
"""

from __future__ import annotations

import argparse
from typing import Any

from cosim.cli._common import print_json
from cosim.errors import EXIT_OK


def add_parser(sub: argparse._SubParsersAction) -> argparse.ArgumentParser:
    p = sub.add_parser("inspect", help="print the summary of a recorded MCAP log",
                       description="Print the summary of a run recorded by 'cosim fly'.")
    p.add_argument("log", metavar="LOG.mcap", help="an MCAP log written by cosim")
    p.add_argument("--json", action="store_true",
                   help="print the stored summary plus the log's topics and counts as JSON")
    return p


def run(args: argparse.Namespace) -> int:
    from cosim.errors import InputError
    from cosim.record import read_log
    from cosim.record.topics import META_RUN

    log = read_log(args.log)
    if log.finished and META_RUN not in log.metadata:
        # A whole MCAP file that cosim did not write (its writer puts the run's metadata first):
        # not "an unfinished run", as it would be shown.
        raise InputError(args.log, "", f"an MCAP file, but not a cosim log (no '{META_RUN}' metadata)")
    if args.json:
        print_json(inspect_json(log))
    else:
        print(format_log(log))
    return EXIT_OK


def inspect_json(log: Any) -> dict[str, Any]:  # noqa: ANN401 - a RunLog
    """The stored summary with the ``"log"`` key added (see the module docstring)."""
    out: dict[str, Any] = dict(log.summary) if log.summary else {}
    out["log"] = {
        "path": str(log.path),
        "scenario": log.scenario_name,
        "status": log.status,
        "reason": log.reason,
        "finished": log.finished,
        "recovered": log.recovered,
        "start_s": log.start_s,
        "end_s": log.end_s,
        "duration_s": round(log.duration_s, 9),
        "messages": log.messages,
        "topics": {t: {"schema": i.schema, "encoding": i.encoding, "messages": i.messages}
                   for t, i in log.topics.items()},
        "attachments": list(log.attachments),
    }
    return out


def _num(v: Any, fmt: str, unit: str = "") -> str:
    return f"{v:{fmt}}{unit}" if isinstance(v, (int, float)) and not isinstance(v, bool) else "-"


def _printable(line: str) -> str:
    """``line`` with control characters escaped: nothing a log holds (an id with a newline
    written by an older cosim, a crafted file) can forge a line of the output."""
    return "".join(ch if ch.isprintable() else ascii(ch)[1:-1] for ch in line)


def _dict(v: Any) -> dict[str, Any]:  # noqa: ANN401 - a JSON value
    return v if isinstance(v, dict) else {}


def format_log(log: Any) -> str:  # noqa: ANN401 - a RunLog
    """The human summary of a log."""
    s = _dict(log.summary)
    plan, flight = _dict(s.get("plan")), _dict(s.get("flight"))
    lines = _head_lines(log, s, plan, flight)
    for uid, u in _dict(flight.get("uavs")).items():
        if isinstance(u, dict):
            lines.extend(_uav_lines(uid, u))
    if log.summary is None:
        lines.append("  (no summary stored: the run did not reach its end)")
    lines.append(f"  topics    {len(log.topics)}, {log.messages} messages")
    width = max((len(t) for t in log.topics), default=0)
    for t, info in log.topics.items():
        lines.append(f"    {t:<{width}}  {info.schema:<26} {info.messages:>8}")
    if log.recovered:
        lines.append("  note: the file has no footer (the writer was killed, or the file was cut); "
                     "what is shown was recovered by scanning its data section")
    return "\n".join(_printable(line) for line in lines)


def _head_lines(log: Any, s: dict[str, Any], plan: dict[str, Any],  # noqa: ANN401 - a RunLog
                flight: dict[str, Any]) -> list[str]:
    scenario = plan.get("scenario") or log.scenario_name or "?"
    status = log.status + (f" ({log.reason})" if log.reason else "")
    lines = [f"{log.path}: {status}"]
    if isinstance(s.get("error"), str) and s["error"] not in log.reason:
        lines.append(f"  error     {s['error']}")
    head = f"  scenario  {scenario}"
    if plan:
        head += (f", {plan.get('planner', '?')} planner, plan {plan.get('status', '?')}, "
                 f"mission cost {_num(plan.get('cost_m'), '.1f', ' m')}")
        if plan.get("objective") is not None:
            head += f", objective {_num(plan.get('objective'), '.4g')}"
    lines.append(head)
    span = "-" if log.start_s is None else f"{log.start_s:.3f} .. {log.end_s:.3f} s"
    lines.append(f"  duration  {log.duration_s:.2f} s simulated (t = {span}; "
                 f"t = 0 is 2026-01-01T00:00:00Z)")
    if flight:
        lines.append(f"  flight    sim {_num(flight.get('sim_s'), '.2f', ' s')}, "
                     f"wall {_num(flight.get('wall_s'), '.2f', ' s')}, "
                     f"rate {_num(flight.get('rate_hz'), 'g', ' Hz')}")
    return lines


def _uav_lines(uid: str, u: dict[str, Any]) -> list[str]:
    row = (f"  {uid:<9} {str(u.get('status', '?')):<9}"
           f" flown {_num(u.get('flown_m'), '.1f', ' m')}"
           f"  xtrack max {_num(u.get('xtrack_max_m'), '.2f', ' m')}"
           f" mean {_num(u.get('xtrack_mean_m'), '.2f', ' m')}"
           f"  nfz {_num(u.get('nfz_incursions'), 'd')} ({_num(u.get('nfz_time_s'), '.1f', ' s')},"
           f" depth {_num(u.get('nfz_depth_max_m'), '.2f', ' m')})"
           f"  threat {_num(u.get('threat_time_s'), '.1f', ' s')}"
           f"  p_kill {_num(u.get('p_kill'), '.3f')}")
    if u.get("reason"):
        row += f"  reason: {u['reason']}"
    lines = [row]
    rel = u.get("release")
    if isinstance(rel, dict) and rel.get("unavoidable_nfz"):
        lines.append(f"    release      no turn keeps it out of {rel['unavoidable_nfz']}: even the best "
                     f"({rel.get('best', '?')}) goes {_num(rel.get('depth_m'), '.2f', ' m')} inside")
    for tid, t in _dict(u.get("targets")).items():
        if isinstance(t, dict):
            lines.append(f"    {tid:<12} miss {_num(t.get('miss_m'), '.2f', ' m')}"
                         f" at {_num(t.get('time_s'), '.2f', ' s')}")
    return lines
