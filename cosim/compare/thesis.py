"""The thesis's published results (Chapter 4): Table 3 (mission cost, m) and Table 4 (CPU time, s).

Table 4 was measured with MATLAB (decoupled) and the student AMPL/CPLEX (combined) on a
Pentium 4 at 2.0 GHz with 512 MB of RAM; times are not comparable across machines, only
the ratio between the planners is.
"""

from __future__ import annotations

#: scenario -> (partial/decoupled, combined), metres
TABLE3_COST_M = {
    "s1": (41.5, 42.3),
    "s2": (59.8, 65.8),
    "s3": (38.4, 39.0),
    "s4": (30.6, 33.5),
    "s5": (55.6, 60.4),
}

#: scenario -> (partial/decoupled, combined), seconds
TABLE4_TIME_S = {
    "s1": (0.391, 0.050),
    "s2": (0.401, 0.050),
    "s3": (0.360, 0.050),
    "s4": (0.361, 0.060),
    "s5": (0.381, 0.050),
}

#: Within this distance of Table 3, a cost counts as reproduced (issue 3 / issue 8).
REPRODUCED_TOLERANCE_M = 1.5


def thesis_cost_m(scenario: str, planner: str) -> float | None:
    row = TABLE3_COST_M.get(scenario)
    return None if row is None else row[0 if planner == "decoupled" else 1]


def thesis_time_s(scenario: str, planner: str) -> float | None:
    row = TABLE4_TIME_S.get(scenario)
    return None if row is None else row[0 if planner == "decoupled" else 1]
