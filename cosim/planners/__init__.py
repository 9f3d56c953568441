"""Planners and their registry.

Each planner is a function ``plan(scenario: Scenario) -> Plan`` living in its own
sub-package: :mod:`cosim.planners.decoupled` (Voronoi roadmap, Dijkstra, line of sight,
fillets, allocation) and :mod:`cosim.planners.combined` (one MILP on HiGHS).
"""

from __future__ import annotations

import importlib
from typing import Callable

from cosim.errors import NotBuiltError
from cosim.planners.path import Arc, Line, Path
from cosim.planners.plan import Plan, UavPlan
from cosim.scenario.model import Scenario

#: planner name -> (module, function)
PLANNERS: dict[str, tuple[str, str]] = {
    "decoupled": ("cosim.planners.decoupled", "plan_decoupled"),
    "combined": ("cosim.planners.combined", "plan_combined"),
}


def get_planner(name: str) -> Callable[[Scenario], Plan]:
    """The planning function registered as ``name``."""
    if name not in PLANNERS:
        raise KeyError(f"unknown planner {name!r}; known: {', '.join(PLANNERS)}")
    module, func = PLANNERS[name]
    try:
        mod = importlib.import_module(module)
    except ModuleNotFoundError as exc:
        if exc.name == module:
            raise NotBuiltError(f"the {name} planner is not built yet") from None
        raise
    return getattr(mod, func)


def make_plan(scenario: Scenario, planner: str) -> Plan:
    """Plan ``scenario`` with the planner named ``planner``."""
    return get_planner(planner)(scenario)


__all__ = ["PLANNERS", "get_planner", "make_plan", "Plan", "UavPlan", "Path", "Line", "Arc"]
