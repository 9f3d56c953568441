"""What the state-aware start reads of the aircraft: its folder's files, as data.

The flight layer (below the planners' users, above the planners) writes, owns and validates
these files; the planner reads the few values it needs from the documents, not from the
flight layer's modules: the roll time and roll lag (``autopilot.yaml``), the turn delays and
the follower's roll-in (``guidance.yaml``) and the cruise speed the UAVs are released at
(``envelope.yaml``). Each file is parsed once per version (a mission's plans, replans and
paths home all read the same files).
"""

from __future__ import annotations

import functools
import math
from pathlib import Path
from typing import Any

from cosim.errors import FlightError
from cosim.scenario.aircraft_path import ENVELOPE_FILE, GAINS_FILE, GUIDANCE_FILE, read_aircraft_file
from cosim.scenario.model import Scenario


def roll_time_s(scenario: Scenario) -> float:
    """Roll-in time before a minimum-radius turn from wings level, seconds:
    ``planner.decoupled.roll_in_s`` if given, else the longer of the roll to the bank limit
    at the autopilot's roll-rate limit (the aircraft's ``autopilot.yaml``: ``bank_limit_rad /
    bank_rate_rps``) and the follower's roll-in (its ``guidance.yaml``: the measured
    ``design.turn_entry_delay_s`` plus half ``l1.preview_window_s``, see the module); 0 when
    the aircraft folder is not known (a scenario built in code without one)."""
    opts = scenario.planner.decoupled
    if opts.roll_in_s is not None:
        return float(opts.roll_in_s)
    if scenario.aircraft_dir is None:
        return 0.0
    # The flight layer (below the planners' users, above the planners) owns and validates the
    # gains file; the planner reads the two values it needs from the data, not the module.
    folder = Path(scenario.aircraft_dir)
    path = folder / GAINS_FILE
    try:
        gains = _aircraft_doc(path)["gains"]
        rolled = float(gains["bank_limit_rad"]) / float(gains["bank_rate_rps"])
    except (KeyError, TypeError, ValueError, ZeroDivisionError) as exc:
        raise FlightError(f"{path}: no roll time for the state-aware start ({exc}); give "
                          f"planner.decoupled.roll_in_s or run {_design(folder)}") from None
    path = folder / GUIDANCE_FILE
    doc = _aircraft_doc(path)
    try:
        follower = float(doc["design"]["turn_entry_delay_s"]) + 0.5 * float(doc["l1"]["preview_window_s"])
    except (KeyError, TypeError, ValueError) as exc:
        raise FlightError(f"{path}: no roll-in for the state-aware start ({exc}); run {_design(folder)}") from None
    return max(rolled, follower)


def _design(folder: Path) -> str:
    """The command that writes an aircraft folder's designed files."""
    return f"cosim design {folder.name}"


def bank_ahead_rad(scenario: Scenario, bank_rad: float, roll_rate_rps: float) -> float:
    """The bank a start is planned from, radians: ``bank_rad`` one roll-loop lag ahead at its
    rate ``roll_rate_rps`` (rad/s), within the bank limit; both from the aircraft's
    ``autopilot.yaml`` (the design's ``roll_lag_s``, 1 / the roll loop's closed-loop
    bandwidth, the lead its bank feed-forward takes too; ``bank_limit_rad``); the bank as it
    is without the folder or a rate.

    An aircraft caught mid-roll goes on rolling while the new path's command takes hold:
    planned from its bank alone, a zagi rolling in through 20 deg came 1.15 m off a reversal
    and a mav85 rolling in through 58 deg 1.42 m; from the bank a lag ahead, 0.77 and 0.65 m
    (tests/sim/test_replan_banked.py; two lags ahead overshot on the zagi)."""
    if scenario.aircraft_dir is None or roll_rate_rps == 0.0:
        return bank_rad
    path = Path(scenario.aircraft_dir) / GAINS_FILE
    try:
        gains = _aircraft_doc(path)["gains"]
        lag, limit = float(gains["roll_lag_s"]), float(gains["bank_limit_rad"])
    except (KeyError, TypeError, ValueError) as exc:
        raise FlightError(f"{path}: no roll lag for the state-aware start ({exc}); "
                          f"run {_design(path.parent)}") from None
    return min(max(bank_rad + lag * roll_rate_rps, -limit), limit)


def turn_exit_delay_s(scenario: Scenario) -> float:
    """Delay of the aircraft's turn rate behind a commanded roll-out, seconds: the guidance
    design's ``turn_exit_delay_s`` in the aircraft's ``guidance.yaml`` (measured in JSBSim,
    :func:`cosim.flight.guidance_design.turn_rate_delays_s`); 0 when the aircraft folder is not
    known (a scenario built in code without one)."""
    if scenario.aircraft_dir is None:
        return 0.0
    path = Path(scenario.aircraft_dir) / GUIDANCE_FILE
    try:
        delay = float(_aircraft_doc(path)["design"]["turn_exit_delay_s"])
    except (KeyError, TypeError, ValueError) as exc:
        raise FlightError(f"{path}: no turn exit delay for the state-aware start ({exc}); "
                          f"run {_design(path.parent)}") from None
    if not (math.isfinite(delay) and delay >= 0.0):
        raise FlightError(f"{path}: design.turn_exit_delay_s must be a delay >= 0 s, got {delay:g}")
    return delay


def _aircraft_doc(path: Path) -> Any:  # noqa: ANN401 - whatever the YAML document holds
    """An aircraft file's document, parsed once per version of the file: every plan and
    replan (and every path home) of a mission reads the same files.

    Raises
    ------
    FlightError
        One line naming the file: missing or unreadable, or not valid YAML (where and what),
        with the command that writes it.
    """
    remedy = f"cosim envelope {path.parent.name}" if path.name == ENVELOPE_FILE else _design(path.parent)
    try:
        st = path.stat()
        version = (st.st_mtime_ns, st.st_size)
    except OSError:
        version = (-1, -1)  # (read all the same, which says why it cannot be)
    return _parsed(str(path), *version, f"run {remedy}")


@functools.lru_cache(maxsize=16)
def _parsed(path: str, mtime_ns: int, size: int, remedy: str) -> Any:  # noqa: ANN401 - as above
    return read_aircraft_file(Path(path), remedy)


def flight_speed_mps(scenario: Scenario) -> float | None:
    """The speed the UAVs fly, m/s: the aircraft's cruise (``envelope.yaml``), at which the
    flight releases every UAV whatever its given speed; ``None`` when the aircraft folder is
    not known (a scenario built in code without one: the given speeds stand)."""
    if scenario.aircraft_dir is None:
        return None
    # Read as data like the gains (the flight layer owns and validates the envelope).
    path = Path(scenario.aircraft_dir) / ENVELOPE_FILE
    try:
        cruise = float(_aircraft_doc(path)["cruise_mps"])
    except (KeyError, TypeError, ValueError) as exc:
        raise FlightError(f"{path}: no cruise speed for the state-aware start ({exc}); "
                          "run cosim envelope") from None
    if not (math.isfinite(cruise) and cruise > 0.0):
        raise FlightError(f"{path}: cruise_mps must be a positive speed, got {cruise:g}")
    return cruise


def flight_velocities(scenario: Scenario) -> list[tuple[float, float]]:
    """Each UAV's release velocity as flown, m/s: the given velocity's course at
    :func:`flight_speed_mps` (the given velocity where that is not known, or where the
    given speed is zero and has no course)."""
    speed = flight_speed_mps(scenario)
    out = []
    for u in scenario.uavs:
        v = u.velocity_mps
        given = math.hypot(*v)
        if speed is None or not given > 0.0:
            out.append((float(v[0]), float(v[1])))
        else:
            out.append((v[0] * speed / given, v[1] * speed / given))
    return out
