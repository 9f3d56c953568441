"""Run one co-simulation with its recorder, so that every run leaves a finished log."""

from __future__ import annotations

import datetime as _dt
from dataclasses import replace
from pathlib import Path
from typing import Callable

from cosim.errors import CosimError, RunFailed, RunInterrupted
from cosim.planners.plan import Plan
from cosim.record.layout import layout_path
from cosim.record.writer import NullRecorder, Recorder
from cosim.scenario.model import Scenario
from cosim.sim.loop import CoSimulation
from cosim.sim.options import FlyOptions
from cosim.sim.result import FlightResult


def fly(scenario: Scenario, planner: str, *, options: FlyOptions | None = None,
        mcap_path: Path | None = None, scenario_text: str = "", plan: Plan | None = None,
        on_progress: Callable[[str], None] | None = None) -> FlightResult:
    """Plan and fly ``scenario``; record to ``mcap_path`` unless it is ``None``.

    With ``plan``, that plan is flown instead of planning (e.g. a plan being compared).

    The log is finished whatever happens: on Ctrl-C or SIGTERM (status ``interrupted``,
    :class:`RunInterrupted` raised), on an error (status ``failed``, the error re-raised),
    and on success (status ``complete``, the JSON summary stored in the file).
    """
    options = options or FlyOptions()
    recorder = (Recorder(mcap_path, scenario=scenario, scenario_text=scenario_text,
                         pose_rate_hz=options.pose_rate_hz) if mcap_path is not None else NullRecorder())
    sim = CoSimulation(scenario, planner, options=options, recorder=recorder, plan=plan)
    mcap = str(mcap_path) if mcap_path is not None else None
    try:
        result = sim.run()
    except KeyboardInterrupt:
        _finish(recorder, sim.t_s, _partial(sim, "interrupted", mcap), "interrupted",
                f"interrupted at t = {sim.t_s:.2f} s")
        where = f"; the log up to then is in {mcap}" if mcap else ""
        raise RunInterrupted(f"interrupted at t = {sim.t_s:.2f} s{where}") from None
    except BaseException as exc:
        partial = _partial(sim, "failed", mcap) or {}
        partial["error"] = f"{exc.__class__.__name__}: {exc}"
        _finish(recorder, sim.t_s, partial, "failed", f"run failed: {exc}")
        if isinstance(exc, CosimError) or not isinstance(exc, Exception):
            raise
        where = f" (the log up to then is in {mcap})" if mcap else ""
        raise RunFailed(f"the run failed at t = {sim.t_s:.2f} s: {exc.__class__.__name__}: {exc}{where}") from exc
    layout = str(layout_path(mcap_path)) if mcap_path is not None else None
    result = replace(result, mcap=mcap, layout=layout)
    _finish(recorder, sim.t_s, result.to_json(), "complete",
            "end of run: " + ", ".join(f"{k} {v.status}" for k, v in result.uavs.items()))
    return result


def log_path(out_dir: Path, scenario: str, planner: str) -> Path:
    """``DIR/<scenario>-<planner>-<UTC time>.mcap``, never an existing file."""
    stamp = _dt.datetime.now(_dt.timezone.utc).strftime("%Y%m%dT%H%M%SZ")
    path = out_dir / f"{scenario}-{planner}-{stamp}.mcap"
    k = 1
    while path.exists():
        path = out_dir / f"{scenario}-{planner}-{stamp}-{k}.mcap"
        k += 1
    return path


def _finish(recorder, t_s: float, summary: dict | None, status: str, text: str) -> None:  # noqa: ANN001
    """Log the end of the run and close the file, even if logging the end fails."""
    try:
        recorder.event(t_s, text, level="info" if status == "complete" else "warning", kind="end")
    finally:
        recorder.close(summary, status=status, reason="" if status == "complete" else text)


def _partial(sim: CoSimulation, status: str, mcap: str | None) -> dict | None:
    """The summary of a run cut short, or None when nothing was flown yet."""
    if sim.plan is None or not sim.agents:
        return {"status": status, "plan": sim.plan.to_json() if sim.plan is not None else None}
    try:
        return replace(sim.result(status=status), mcap=mcap).to_json()
    except Exception:  # noqa: BLE001 - a broken partial summary must not hide the original error
        return {"status": status}
