"""cosim: cooperative UAV path planning and task allocation, planned and flown.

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

__version__ = "0.1.0"
