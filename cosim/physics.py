"""Physical constants shared by the planners, the flight layer and the simulation (SI)."""

from __future__ import annotations

#: Standard gravity, m/s^2 (the conventional value; JSBSim's own gravity model varies with
#: altitude by well under 0.1 % at the altitudes flown here).
G_MPS2 = 9.80665
