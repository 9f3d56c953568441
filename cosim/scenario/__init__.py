"""Scenario files: load, validate, and the frozen records every later stage sees."""

from cosim.scenario.catalogue import THREAT_TYPES, ThreatType
from cosim.scenario.load import load_scenario, parse_scenario
from cosim.scenario.model import (
    Battlefield,
    CircleZone,
    CombinedOptions,
    DecoupledOptions,
    MissionOptions,
    Origin,
    PlannerOptions,
    PolygonZone,
    Scenario,
    Target,
    Threat,
    Uav,
    Zone,
)
from cosim.scenario.wind import Gust, Wind

__all__ = [
    "THREAT_TYPES", "ThreatType", "load_scenario", "parse_scenario", "Battlefield", "CircleZone",
    "CombinedOptions", "DecoupledOptions", "MissionOptions", "Origin", "PlannerOptions", "PolygonZone", "Scenario",
    "Target", "Threat", "Uav", "Gust", "Wind", "Zone",
]
