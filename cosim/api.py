"""The Python API: load a scenario, plan it, fly it, read its log.

These are the functions the ``cosim`` command runs, for notebooks and scripts::

    import cosim
    sc = cosim.load_scenario("s4.yaml")
    plan = cosim.plan(sc, "combined", time_steps=4)
    result = cosim.fly(sc, "decoupled", record="logs/", seed=1)
    result.uavs["uav1"].track.xy_m          # the flown path, numpy (n, 2), metres
    log = cosim.read_log(result.mcap)

Every function takes keyword options by name and rejects a name it does not know with an
:class:`~cosim.errors.InputError` that lists the known ones. Heavy modules (JSBSim, HiGHS,
the planners) are imported on first use, so ``import cosim`` stays cheap.
"""

from __future__ import annotations

import dataclasses
import weakref
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Sequence, Union

from cosim.errors import InputError

if TYPE_CHECKING:
    from cosim.planners.plan import Plan
    from cosim.record.live import LiveView
    from cosim.record.reader import RunLog
    from cosim.scenario.model import Scenario
    from cosim.scenario.overrides import Override
    from cosim.sim.result import FlightResult

#: A scenario as the API takes it: a loaded record, a file path or the YAML text itself.
ScenarioLike = Union["Scenario", str, Path]

#: The YAML text of every scenario loaded here, so that a log can store what was flown.
_TEXTS: weakref.WeakKeyDictionary[Any, str] = weakref.WeakKeyDictionary()


def load_scenario(path_or_text: str | Path, overrides: Sequence[str | Override] = ()) -> Scenario:
    """Load and validate a scenario.

    Parameters
    ----------
    path_or_text : str or Path
        A scenario file, or the scenario's YAML text itself (a string holding a line
        break). Aircraft of a text scenario are searched from the current folder, then
        ``COSIM_AIRCRAFT_PATH``, then the installed ones.
    overrides : sequence of str
        ``KEY=VALUE`` overrides of scenario keys, applied before validation as the command
        line's ``--set`` (e.g. ``"planner.decoupled.turn_in=false"``, ``"uavs[0].position=[1, 2]"``).

    Returns
    -------
    Scenario
        The frozen scenario record every later stage takes.

    Raises
    ------
    ScenarioError
        The file cannot be read, or a field is invalid (``FILE: FIELD: what is wrong``).
    """
    from cosim.scenario import parse_scenario
    from cosim.scenario.load import load_scenario_and_text
    from cosim.scenario.overrides import as_overrides, effective_text

    if isinstance(overrides, str):  # its characters would be read as overrides, "a", "l", ...
        raise InputError("cosim.load_scenario", "overrides", f"must be a list of KEY=VALUE strings, got the string "
                                                             f"{overrides!r} (give [{overrides!r}])")
    sets = as_overrides(overrides)
    if isinstance(path_or_text, str) and "\n" in path_or_text:
        text, source = path_or_text, "<text>"
        scenario = parse_scenario(text, source=source, base_dir=Path.cwd(), overrides=sets)
    elif isinstance(path_or_text, (str, Path)):
        scenario, text = load_scenario_and_text(path_or_text, overrides=sets)
        source = str(path_or_text)
    else:
        raise InputError("cosim.load_scenario", "path_or_text",
                         f"must be a path or YAML text, got {type(path_or_text).__name__}")
    # What a log stores: the scenario as flown, overrides applied.
    _TEXTS[scenario] = effective_text(text, source, sets)
    return scenario


def _scenario(value: ScenarioLike, caller: str) -> Scenario:
    from cosim.scenario.model import Scenario

    if isinstance(value, Scenario):
        return value
    if isinstance(value, (str, Path)):
        return load_scenario(value)
    raise InputError(caller, "scenario", f"must be a Scenario, a path or YAML text, got {type(value).__name__}")


def _planner_name(planner: str, caller: str) -> str:
    from cosim.planners import PLANNERS

    if planner not in PLANNERS:
        raise InputError(caller, "planner", f"unknown planner {planner!r}; known: {', '.join(PLANNERS)}")
    return planner


def with_planner_options(scenario: Scenario, planner: str, overrides: dict[str, Any],
                         caller: str = "cosim.plan") -> Scenario:
    """``scenario`` with its ``planner.<planner>`` options replaced by ``overrides``.

    Each value is checked as the scenario file's would be; an unknown name raises
    :class:`~cosim.errors.InputError` listing the known ones.
    """
    from cosim.scenario.load import override_options

    if not overrides:
        return scenario
    current = getattr(scenario.planner, planner)
    new = override_options(current, overrides, field=f"planner.{planner}", source=caller)
    return dataclasses.replace(scenario, planner=dataclasses.replace(scenario.planner, **{planner: new}))


def plan(scenario: ScenarioLike, planner: str, **overrides: Any) -> Plan:
    """Plan a scenario.

    Parameters
    ----------
    scenario : Scenario, str or Path
        A loaded scenario, a file, or YAML text (see :func:`load_scenario`).
    planner : str
        ``"decoupled"`` or ``"combined"``.
    **overrides
        Options of that planner, replacing the scenario's ``planner.<planner>`` values
        (e.g. ``min_turn_radius_m=8.0`` for the decoupled planner, ``time_steps=4`` for
        the combined one).

    Returns
    -------
    Plan
        The plan record: per UAV its targets, path (``.path``) and sampled waypoints
        (numpy ``(n, 2)`` array, metres); ``.cost_m``, ``.solve_s``, ``.status``;
        ``.to_json()`` is the ``cosim plan --json`` object.

    Raises
    ------
    InputError
        An unknown planner or option, a bad option value, or an initial speed above the
        aircraft's fastest steady flight (which :func:`fly` refuses too).
    NoPlanError
        The planner found no plan (infeasible, no path, solver limit).
    """
    from cosim.planners import make_plan
    from cosim.sim.inputs import check_initial_speeds

    name = _planner_name(planner, "cosim.plan")
    sc = with_planner_options(_scenario(scenario, "cosim.plan"), name, overrides, "cosim.plan")
    check_initial_speeds(sc)
    return make_plan(sc, name)


def _fly_options(options: dict[str, Any]) -> Any:  # noqa: ANN401 - a FlyOptions
    from cosim.sim.options import FlyOptions

    known = [f.name for f in dataclasses.fields(FlyOptions)]
    for key in options:
        if key not in known:
            raise InputError("cosim.fly", key, f"unknown option; known: {', '.join(known)}, planner_options")
    try:
        return FlyOptions(**options)
    except (TypeError, ValueError) as exc:
        raise InputError("cosim.fly", "", str(exc)) from None


def _record_target(record: str | Path | None) -> tuple[Path | None, Path | None]:
    """``(mcap_path, log_dir)`` for :func:`cosim.sim.run.fly`: a ``.mcap`` file, or a folder
    in which the run's log is created exclusively under the next free name."""
    if record is None:
        return None, None
    if not isinstance(record, (str, Path)):
        raise InputError("cosim.fly", "record", f"must be a folder or a .mcap file, got {type(record).__name__}")
    path = Path(record)
    if path.is_dir() or str(record).endswith(("/", "\\")):
        try:
            path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError("cosim.fly", "record", f"cannot create {path}: {exc.strerror}") from None
        return None, path
    if path.suffix != ".mcap":
        raise InputError("cosim.fly", "record", f"must be a folder or a .mcap file, got {str(record)!r}")
    return path, None


def _scenario_text(scenario: Scenario) -> str:
    text = _TEXTS.get(scenario)
    if text is None and scenario.source is not None and Path(scenario.source).is_file():
        text = Path(scenario.source).read_text(encoding="utf-8")
    return text or ""


def fly(scenario: ScenarioLike, planner: str, *, record: str | Path | None = None,
        plan: Plan | None = None, planner_options: dict[str, Any] | None = None,
        on_progress: Callable[[str], None] | None = None,
        on_warning: Callable[[str], None] | None = None, live: LiveView | None = None,
        **options: Any) -> FlightResult:
    """Plan a scenario and fly every UAV in JSBSim, through guidance and autopilot.

    Parameters
    ----------
    scenario : Scenario, str or Path
        A loaded scenario, a file, or YAML text (see :func:`load_scenario`).
    planner : str
        ``"decoupled"`` or ``"combined"``.
    record : str or Path, optional
        Where to write the MCAP log: a ``.mcap`` file (never overwritten), or a folder
        (existing, or named with a trailing ``/``) that gets
        ``<scenario>-<planner>-<UTC time>.mcap``. ``None`` (the default) records nothing.
    plan : Plan, optional
        Fly this plan instead of planning: one that ``planner`` made of this scenario (its
        name, planner and UAVs must match).
    planner_options : dict, optional
        Overrides of the planner's options, as :func:`plan` takes them.
    on_progress : callable(str), optional
        Called with a line of progress text as the run goes (the command prints it on stderr).
    on_warning : callable(str), optional
        Called with each warning about the run's inputs (e.g. an initial speed that is not
        the aircraft's cruise); they are in the log's ``/events`` too.
    live : cosim.record.live.LiveView, optional
        A Foxglove WebSocket server to serve the run to while it flies (needs ``record``).
    **options
        The run's options (:class:`cosim.sim.options.FlyOptions`): ``seed`` (int),
        ``rate_hz`` (JSBSim steps per second), ``guidance_hz``, ``pose_rate_hz`` (recorded
        poses per second), ``time_limit_s``, ``nfz_policy`` (``"crash"`` or
        ``"fly-through"``), ``after`` (``"stop"``, ``"loiter"``, ``"return"``),
        ``loiter_s``, ``wind`` (:class:`cosim.scenario.wind.Wind`), ``gains``, ``guidance``
        (``"l1"``, the default, or ``"vector-field"``).

    Returns
    -------
    FlightResult
        ``.plan``; ``.uavs[id]`` with ``.status``, ``.metrics`` (cross-track, incursions,
        target misses...) and ``.track`` (numpy array, columns
        :data:`cosim.sim.track.COLUMNS`: ``t_s``, ``x_m``, ``y_m``, ...); ``.events``,
        ``.replans``, ``.sim_s``; ``.mcap`` the log's path; ``.to_json()`` the
        ``cosim fly --json`` object.

    Raises
    ------
    InputError
        An unknown planner or option, a bad value, or a log path that cannot be used.
    NoPlanError
        The planner found no plan.
    RunInterrupted
        Ctrl-C; the log up to then is finished.
    """
    from cosim.sim.run import fly as run_flight

    name = _planner_name(planner, "cosim.fly")
    sc = _scenario(scenario, "cosim.fly")
    text = _scenario_text(sc)
    if planner_options is not None and not isinstance(planner_options, dict):
        raise InputError("cosim.fly", "planner_options", f"must be a dict of option names and values, "
                                                         f"got {type(planner_options).__name__}")
    sc = with_planner_options(sc, name, planner_options or {}, "cosim.fly")
    fly_options = _fly_options(options)
    if plan is not None:
        _check_plan(plan, sc, name)
    mcap_path, log_dir = _record_target(record)
    return run_flight(sc, name, options=fly_options, mcap_path=mcap_path, log_dir=log_dir,
                      scenario_text=text, plan=plan, on_progress=on_progress, on_warning=on_warning,
                      live=live)


def _check_plan(plan: Plan, scenario: Scenario, planner: str) -> None:
    """Refuse a plan that is not ``planner``'s of ``scenario``: it was flown in the other
    world (another scenario's paths past this one's zones and targets) and the log named the
    wrong planner."""
    own = (scenario.name, planner, tuple(sorted(u.id for u in scenario.uavs)))
    given = (plan.scenario, plan.planner, tuple(sorted(plan.uavs)))
    if given != own:
        raise InputError("cosim.fly", "plan", f"is the {plan.planner} planner's plan of scenario {plan.scenario!r} "
                                              f"(UAVs {', '.join(given[2])}); this run flies {scenario.name!r} "
                                              f"(UAVs {', '.join(own[2])}) with the {planner} planner")


def read_log(path: str | Path) -> RunLog:
    """Read a cosim MCAP log: its run, status, scenario, summary, topics and counts.

    Parameters
    ----------
    path : str or Path
        A log written by :func:`fly` or ``cosim fly``; a file cut short (the process was
        killed) is read as far as it is whole.

    Returns
    -------
    RunLog
        ``.status``, ``.scenario_text``, ``.summary`` (the ``cosim fly --json`` object),
        ``.topics``, ``.message_counts``, ``.metadata``, ``.attachments``; the messages
        themselves with :func:`cosim.record.iter_messages`.

    Raises
    ------
    InputError
        The file does not exist or is not MCAP.
    """
    from cosim.record.reader import read_log as read

    if not isinstance(path, (str, Path)):
        raise InputError("cosim.read_log", "path", f"must be a path, got {type(path).__name__}")
    return read(path)


__all__ = ["fly", "load_scenario", "plan", "read_log", "with_planner_options"]
