"""Physical constants shared by the planners, the flight layer and the simulation (SI)."""

from __future__ import annotations

#: Standard gravity, m/s^2 (the conventional value; JSBSim's local gravity differs by about
#: 0.3 %, far below what the planners' turn radii and the followers' banks need).
G_MPS2 = 9.80665
