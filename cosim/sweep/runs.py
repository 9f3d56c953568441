"""One run of a sweep: a seed, the perturbations it draws, and the flight it measures.

A run is a pure function of its :class:`RunSpec`, so the same spec gives the same result on
any worker, local or on a cluster. The spec carries the scenario's text and its aircraft's
name, not a path: a worker needs no shared file system. It finds the aircraft where the
driver found it when that folder exists on the worker, else among its own installed
aircraft (or ``COSIM_AIRCRAFT_PATH``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from cosim.errors import CosimError, InputError, NoPlanError
from cosim.scenario import Scenario, Uav, parse_scenario
from cosim.scenario.load import load_scenario_and_text
from cosim.scenario.overrides import Override
from cosim.scenario.wind import Wind

# Imported here, not in run_one: forked workers then inherit JSBSim, HiGHS and the planners
# already loaded instead of each importing them again.
from cosim.sim.options import FlyOptions
from cosim.sim.run import fly


@dataclass(frozen=True)
class Perturbation:
    """Random changes drawn per run (all zero: only the mission's own random events vary).

    Attributes
    ----------
    position_m : float
        Standard deviation of each start coordinate, m.
    heading_deg : float
        Standard deviation of each initial course, degrees.
    wind_mps : float
        Largest steady wind speed; the direction is uniform, m/s.
    """

    position_m: float = 0.0
    heading_deg: float = 0.0
    wind_mps: float = 0.0


@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep, complete in itself (picklable, no file needed on the worker).

    Attributes
    ----------
    scenario_text : str
        The scenario's YAML.
    scenario_name : str
        The scenario's file stem (its default name, and the source named in errors).
    aircraft : str
        The scenario's aircraft, checked against the parsed text on the worker.
    planner : str
    seed, index : int
        Run ``index`` of the sweep seeded by ``seed``.
    perturbation : Perturbation
    aircraft_root : str or None
        The folder whose ``aircraft/`` held the aircraft on the driver; used only where it
        exists (a local worker), else the worker's installed aircraft are used.
    overrides : tuple of Override
        ``--set`` overrides, applied on the worker as it parses the text.
    """

    scenario_text: str
    scenario_name: str
    aircraft: str
    planner: str
    seed: int
    index: int
    perturbation: Perturbation = Perturbation()
    aircraft_root: str | None = None
    overrides: tuple[Override, ...] = ()


def _perturbed(scenario: Scenario, spec: RunSpec, rng: np.random.Generator) -> tuple[Scenario, Any]:
    p = spec.perturbation
    uavs = []
    for u in scenario.uavs:
        pos = u.position_m
        vel = u.velocity_mps
        if p.position_m > 0:
            d = rng.normal(0.0, p.position_m, 2)
            cand = (pos[0] + float(d[0]), pos[1] + float(d[1]))
            # Keep the start valid: inside the field and out of every zone.
            if scenario.battlefield.contains(cand) and all(z.signed_distance_m(cand) > 0 for z in scenario.nfz):
                pos = cand
        if p.heading_deg > 0:
            dpsi = math.radians(float(rng.normal(0.0, p.heading_deg)))
            c, s = math.cos(-dpsi), math.sin(-dpsi)  # course is clockwise, rotation counter-clockwise
            vel = (c * vel[0] - s * vel[1], s * vel[0] + c * vel[1])
        uavs.append(Uav(u.id, pos, vel))
    wind = None
    if p.wind_mps > 0:
        speed = float(rng.uniform(0.0, p.wind_mps))
        direction = float(rng.uniform(0.0, 2 * math.pi))
        wind = Wind(east_mps=speed * math.sin(direction), north_mps=speed * math.cos(direction))
    return replace(scenario, uavs=tuple(uavs)), wind


def run_one(spec: RunSpec) -> dict[str, Any]:
    """Fly one run and return its flat result row (JSON-safe)."""
    scenario = scenario_of(spec)
    rng = np.random.default_rng([spec.seed, spec.index, 0x5EED])
    scenario, wind = _perturbed(scenario, spec, rng)
    run_seed = int(rng.integers(0, 2**31 - 1))
    row: dict[str, Any] = {"index": spec.index, "seed": spec.seed, "run_seed": run_seed,
                           "planner": spec.planner, "scenario": scenario.name,
                           "perturbation": asdict(spec.perturbation)}
    if spec.overrides:
        row["overrides"] = [o.text for o in spec.overrides]
    try:
        result = fly(scenario, spec.planner, options=FlyOptions(seed=run_seed, wind=wind))
    except NoPlanError as exc:
        row.update(outcome="no-plan", reason=str(exc))
        return row
    except CosimError as exc:
        row.update(outcome="failed", reason=str(exc))
        return row
    uavs = result.uavs
    mission = result.mission or {}
    n_targets = len(scenario.targets)
    radius = scenario.mission.sensor_radius_m
    reached = {tid for u in uavs.values() for tid, tp in u.metrics.targets.items() if tp.miss_m <= radius}
    destroyed = len(mission["targets_destroyed"]) if "targets_destroyed" in mission else None
    row.update(
        outcome="flown",
        cost_m=result.plan.cost_m,
        solve_s=result.plan.solve_s,
        sim_s=result.sim_s,
        mission_s=mission.get("end_s") or result.sim_s,
        uavs=len(uavs),
        uavs_lost=sum(1 for u in uavs.values() if u.status == "lost"),
        uavs_survived=sum(1 for u in uavs.values() if u.status != "lost"),
        targets=n_targets,
        targets_reached=len(reached),
        targets_destroyed=destroyed,
        replans=len(result.replans),
        xtrack_max_m=max(u.metrics.xtrack_max_m for u in uavs.values()),
        xtrack_mean_m=float(np.mean([u.metrics.xtrack_mean_m for u in uavs.values()])),
        flown_m=sum(u.metrics.flown_m for u in uavs.values()),
        nfz_incursions=sum(u.metrics.nfz_incursions for u in uavs.values()),
        threat_time_s=sum(u.metrics.threat_time_s for u in uavs.values()),
        p_kill_max=max(u.metrics.p_kill for u in uavs.values()),
        statuses={k: u.status for k, u in uavs.items()},
    )
    return row


def scenario_of(spec: RunSpec) -> Scenario:
    """The spec's scenario, parsed on the worker; its aircraft from the worker's own search path."""
    root = Path(spec.aircraft_root) if spec.aircraft_root else None
    base = root if root is not None and (root / "aircraft" / spec.aircraft).is_dir() else None
    scenario = parse_scenario(spec.scenario_text, source=f"{spec.scenario_name}.yaml",
                              default_name=spec.scenario_name, base_dir=base, overrides=spec.overrides)
    if scenario.aircraft != spec.aircraft:
        raise InputError(f"{spec.scenario_name}.yaml", "aircraft",
                         f"the run names {spec.aircraft!r}, its scenario text {scenario.aircraft!r}")
    return scenario


def specs_for(scenario_path: str | Path, *, planner: str, seed: int, runs: int,
              perturbation: Perturbation = Perturbation(),
              overrides: tuple[Override, ...] = (),
              loaded: tuple[Scenario, str] | None = None) -> list[RunSpec]:
    """The runs of a sweep of the scenario file ``scenario_path`` (read once, here, unless
    ``loaded`` gives it as :func:`~cosim.scenario.load.load_scenario_and_text` read it, with
    the same ``overrides``: a pipe can be read only once), with ``overrides`` (``--set``) applied."""
    scenario, text = loaded if loaded is not None else load_scenario_and_text(scenario_path, overrides=overrides)
    root = scenario.aircraft_dir.parent.parent if scenario.aircraft_dir is not None else None
    return [RunSpec(text, Path(scenario_path).stem, scenario.aircraft, planner, seed, i, perturbation,
                    str(root) if root is not None else None, overrides) for i in range(runs)]
