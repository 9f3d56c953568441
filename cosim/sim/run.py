"""Run one co-simulation with its recorder, so that every run leaves a finished log."""

from __future__ import annotations

import contextlib
import datetime as _dt
import signal
import threading
from dataclasses import replace
from pathlib import Path
from typing import Callable, Iterator

from cosim.errors import CosimError, LogExistsError, NoPlanError, RecordError, RunFailed, RunInterrupted
from cosim.planners.plan import Plan
from cosim.record.layout import layout_path
from cosim.record.live import LiveView
from cosim.record.null import NullRecorder
from cosim.record.writer import Recorder
from cosim.scenario.limits import safe_component
from cosim.scenario.model import Scenario
from cosim.sim.inputs import check_fly_inputs
from cosim.sim.loop import CoSimulation
from cosim.sim.options import FlyOptions
from cosim.sim.result import FlightResult

#: Names tried in one folder before giving up (``NAME.mcap``, ``NAME-1.mcap``, ...).
MAX_LOG_NAME_TRIES = 1000


def fly(scenario: Scenario, planner: str, *, options: FlyOptions | None = None,
        mcap_path: Path | None = None, log_dir: Path | None = None, scenario_text: str = "",
        plan: Plan | None = None, on_progress: Callable[[str], None] | None = None,
        on_warning: Callable[[str], None] | None = None, live: LiveView | None = None) -> FlightResult:
    """Plan and fly ``scenario``; record to ``mcap_path``, or to a new file in ``log_dir``.

    With ``log_dir``, the log is ``log_dir/<scenario>-<planner>-<UTC time>.mcap`` (the names
    made safe file-name components), created exclusively: a name another run took is skipped
    for the next (``-1``, ``-2``...). ``mcap_path`` is that exact file, which must not exist.
    Without either, nothing is recorded. With ``plan``, that plan is flown instead of
    planning (e.g. a plan being compared). ``on_progress`` is told of progress and
    ``on_warning`` of the warnings of :func:`cosim.sim.inputs.check_fly_inputs` (which are
    in the log's ``/events`` too). With ``live`` (and a log), every message also goes to that
    Foxglove WebSocket server, paced by it.

    The log is finished whatever happens: on Ctrl-C or SIGTERM (status ``interrupted``,
    :class:`RunInterrupted` raised), on an error (status ``failed``, the error re-raised),
    and on success (status ``complete``, the JSON summary stored in the file). While it is
    finished, further SIGINT/SIGTERM are ignored, so a second Ctrl-C cannot cut it short.

    Raises
    ------
    InputError
        Options or initial speeds outside their limits (:mod:`cosim.sim.inputs`); no log is
        created then.
    """
    options = options or FlyOptions()
    if mcap_path is not None and log_dir is not None:
        raise CosimError("fly: give mcap_path or log_dir, not both")
    warnings = check_fly_inputs(scenario, options)
    recorder = _open_recorder(scenario, planner, options, mcap_path, log_dir, scenario_text, live)
    mcap = str(recorder.path) if recorder.path is not None else None
    sim: CoSimulation | None = None
    try:
        for text in warnings:
            if on_warning is not None:
                on_warning(text)
            recorder.event(0.0, text, level="warning", kind="release")
        sim = CoSimulation(scenario, planner, options=options, recorder=recorder, plan=plan,
                           on_progress=on_progress)
        result = sim.run()
    except KeyboardInterrupt:
        t_s = sim.t_s if sim is not None else 0.0
        with _signals_ignored():
            _finish(recorder, t_s, _partial(sim, "interrupted", mcap), "interrupted",
                    f"interrupted at t = {t_s:.2f} s")
        where = f"; the log up to then is in {mcap}" if mcap else ""
        raise RunInterrupted(f"interrupted at t = {t_s:.2f} s{where}") from None
    except BaseException as exc:
        t_s = sim.t_s if sim is not None else 0.0
        partial = _partial(sim, "failed", mcap) or {}
        partial["error"] = f"{exc.__class__.__name__}: {exc}"
        with _signals_ignored():
            _finish(recorder, t_s, partial, "failed", f"run failed: {exc}")
        if isinstance(exc, NoPlanError) and mcap:  # the log holds the failure: say where, as below
            raise NoPlanError(f"{exc}; the log is in {mcap}") from exc
        if isinstance(exc, CosimError) or not isinstance(exc, Exception):
            raise
        where = f" (the log up to then is in {mcap})" if mcap else ""
        raise RunFailed(f"the run failed at t = {t_s:.2f} s: {exc.__class__.__name__}: {exc}{where}") from exc
    layout = str(layout_path(recorder.path)) if recorder.path is not None else None
    result = replace(result, mcap=mcap, layout=layout)
    with _signals_ignored():
        _finish(recorder, sim.t_s, result.to_json(), "complete",
                "end of run: " + ", ".join(f"{k} {v.status}" for k, v in result.uavs.items()))
    return result


def every_uav_diverged(result: FlightResult) -> str | None:
    """The message for a flight in which every UAV's flight model diverged, else ``None``."""
    if result.uavs and all(u.status == "diverged" for u in result.uavs.values()):
        first = next(iter(result.uavs.values()))
        return (f"every UAV diverged (the flight model left its envelope; {first.uav_id}: "
                f"{first.reason}); the results are not a flight")
    return None


def log_names(out_dir: Path, scenario: str, planner: str) -> Iterator[Path]:
    """Candidate log files ``DIR/<scenario>-<planner>-<UTC time>[-k].mcap``, in order.

    The scenario and planner names are made single safe file-name components
    (:func:`cosim.scenario.limits.safe_component`), so no name can point outside ``out_dir``.
    """
    stem = f"{safe_component(scenario)}-{safe_component(planner, default='planner')}-{_utc_stamp()}"
    yield out_dir / f"{stem}.mcap"
    for k in range(1, MAX_LOG_NAME_TRIES):
        yield out_dir / f"{stem}-{k}.mcap"


def _utc_stamp() -> str:
    """The wall-clock UTC second of a log's name (the only wall-clock time in a log)."""
    return _dt.datetime.now(_dt.timezone.utc).strftime("%Y%m%dT%H%M%SZ")


def log_path(out_dir: Path, scenario: str, planner: str) -> Path:
    """The first of :func:`log_names` that does not exist now (another run may take it
    before it is created: :func:`fly` with ``log_dir`` creates it exclusively instead)."""
    for path in log_names(out_dir, scenario, planner):
        if not path.exists():
            return path
    raise RecordError(f"{out_dir}: {MAX_LOG_NAME_TRIES} logs of this run's name exist already")


def _open_recorder(scenario: Scenario, planner: str, options: FlyOptions, mcap_path: Path | None,
                   log_dir: Path | None, scenario_text: str,
                   live: LiveView | None = None) -> Recorder | NullRecorder:
    def make(path: Path) -> Recorder:
        return Recorder(path, scenario=scenario, scenario_text=scenario_text,
                        pose_rate_hz=options.pose_rate_hz, live=live)

    if mcap_path is not None:
        return make(Path(mcap_path))
    if log_dir is None:
        return NullRecorder(pose_rate_hz=options.pose_rate_hz)
    for path in log_names(Path(log_dir), scenario.name, planner):
        try:
            return make(path)
        except LogExistsError:
            continue  # a concurrent run (or an earlier one this second) has this name
    raise RecordError(f"{log_dir}: {MAX_LOG_NAME_TRIES} logs of this run's name exist already")


@contextlib.contextmanager
def _signals_ignored() -> Iterator[None]:
    """Ignore SIGINT and SIGTERM while a log is finished (a second Ctrl-C within
    milliseconds of the first must not abort storing the end event and the summary)."""
    if threading.current_thread() is not threading.main_thread():
        yield  # signals are delivered to the main thread only; nothing to hold off here
        return
    held = (signal.SIGINT, signal.SIGTERM)
    saved = {s: signal.getsignal(s) for s in held}
    for s in held:
        signal.signal(s, signal.SIG_IGN)
    try:
        yield
    finally:
        for s, handler in saved.items():
            signal.signal(s, handler if handler is not None else signal.SIG_DFL)


def _finish(recorder: Recorder | NullRecorder, t_s: float, summary: dict | None, status: str,
            text: str) -> None:
    """Log the end of the run and close the file (the recorder never refuses the end)."""
    recorder.end(t_s, text, summary, status=status, reason="" if status == "complete" else text)


def _partial(sim: CoSimulation | None, status: str, mcap: str | None) -> dict | None:
    """The summary of a run cut short, or None when nothing was flown yet."""
    if sim is None or sim.plan is None or not sim.agents:
        plan = sim.plan if sim is not None else None
        return {"status": status, "plan": plan.to_json() if plan is not None else None}
    try:
        return replace(sim.result(status=status), mcap=mcap).to_json()
    except Exception:  # noqa: BLE001 - a broken partial summary must not hide the original error
        return {"status": status}
