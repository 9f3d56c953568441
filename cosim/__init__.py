"""cosim: cooperative UAV path planning and task allocation, planned and flown.

From Python (see :mod:`cosim.api`)::

    import cosim
    scenario = cosim.load_scenario("s4.yaml")
    plan = cosim.plan(scenario, "combined")
    result = cosim.fly(scenario, "decoupled", record="logs/")
    log = cosim.read_log(result.mcap)

The data flows scenario -> planner -> plan -> guidance -> autopilot -> aircraft ->
metrics/recorder, and the sub-packages follow that flow:

- :mod:`cosim.scenario`: load and validate scenario files into frozen records.
- :mod:`cosim.planners`: the plan record, the path geometry and the two planners.
- :mod:`cosim.flight`: the JSBSim adapter, the autopilot and the path-following guidance.
- :mod:`cosim.sim`: the lock-step co-simulation loop, the mission (world snapshots in, events
  out) and metrics.
- :mod:`cosim.record`: the MCAP log for Foxglove.
- :mod:`cosim.cli`: the ``cosim`` command, one module per subcommand.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from cosim._version import __version__

#: The top-level API, imported from :mod:`cosim.api` on first use so ``import cosim`` stays cheap.
_API = ("load_scenario", "plan", "fly", "read_log")

if TYPE_CHECKING:
    from cosim.api import fly, load_scenario, plan, read_log


def __getattr__(name: str) -> Any:  # noqa: ANN401 - the API's functions
    if name in _API:
        from cosim import api

        return getattr(api, name)
    raise AttributeError(f"module 'cosim' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_API])


__all__ = ["__version__", "fly", "load_scenario", "plan", "read_log"]
