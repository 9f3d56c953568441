"""Scenarios built in code for the co-simulation and sweep benchmarks.

Each UAV flies a straight-ish leg to its own target around a no-fly zone, long enough that
the flight (not start-up) dominates the wall time.
"""

from __future__ import annotations

import math
from pathlib import Path

import yaml


def fleet_scenario_doc(n_uavs: int, *, leg_m: float = 200.0, name: str | None = None) -> dict:
    """A scenario document: ``n_uavs`` mav85s on parallel lanes, one target each.

    Parameters
    ----------
    n_uavs : int
        Number of UAVs (and targets).
    leg_m : float
        Distance from each start to its target, m (about ``leg_m / 13.41`` s of flight).
    """
    lane_m = 30.0
    width = leg_m + 80.0
    height = lane_m * (n_uavs + 1)
    uavs, targets = [], []
    for i in range(n_uavs):
        y = lane_m * (i + 1)
        uavs.append({"id": f"uav{i + 1}", "position": [20.0, y], "velocity": [13.41, 0.0]})
        targets.append({"id": f"t{i + 1}", "position": [20.0 + leg_m, y + 5.0 * math.sin(i)]})
    return {
        "name": name or f"fleet{n_uavs}",
        "battlefield": [0, 0, width, height],
        "altitude_m": 50,
        "aircraft": "mav85",
        "uavs": uavs,
        "targets": targets,
        "nfz": [{"id": "zone", "center": [20.0 + leg_m / 2, height + 40.0 - 20.0], "radius_m": 10}],
        "threats": [],
    }


def write_fleet_scenario(folder: Path, n_uavs: int, *, leg_m: float = 200.0) -> Path:
    """Write :func:`fleet_scenario_doc` to ``folder/fleet<n>.yaml`` and return the path."""
    doc = fleet_scenario_doc(n_uavs, leg_m=leg_m)
    # Keep the zone on the field but off the lanes: it only shapes the roadmap.
    doc["battlefield"][3] = doc["nfz"][0]["center"][1] + 20.0
    path = folder / f"{doc['name']}.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False), encoding="utf-8")
    return path
