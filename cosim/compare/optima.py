"""The spread of mission cost among the combined MILP's equally optimal solutions.

The MILP minimises the completion time in steps (tbar + epsilon * sum tp), not the path
length, so many solutions share the optimal objective and their lengths differ: the
thesis's combined costs in Table 3 are one arbitrary pick among them. HiGHS returns a
different optimal vertex for a different random seed; re-solving the objective alone under
several seeds, keeping the solutions whose objective equals the optimum, and adding the
planner's own (lexicographic: the shortest of them) plan gives the span of lengths that
were actually found (a lower bound on the true span).
"""

from __future__ import annotations

from dataclasses import dataclass

from cosim.planners.combined import build, plan_combined
from cosim.planners.combined import solve as _solve
from cosim.planners.combined.decode import uav_plans
from cosim.planners.combined.problem import prepare
from cosim.scenario.model import Scenario

#: Seeds re-solved by default.
SEEDS = tuple(range(12))


@dataclass(frozen=True)
class CostSpread:
    """Lengths of equally optimal solutions: the span and how many seeds found one."""

    min_m: float
    max_m: float
    objective: float
    solutions: int
    seeds: int


def equal_optima_costs(scenario: Scenario, seeds: tuple[int, ...] = SEEDS,
                       time_limit_s: float = 5.0) -> CostSpread | None:
    """Re-solve the scenario's combined MILP under ``seeds``; None when no seed proves optimality."""
    pb = prepare(scenario)
    milp = build(pb)
    found: list[tuple[float, float]] = []
    for seed in seeds:
        h = _solve.load(milp, time_limit_s=time_limit_s)
        h.setOptionValue("random_seed", int(seed))
        sol = _solve.run(h)
        if sol.status != "optimal" or sol.x is None or sol.objective is None:
            continue
        plans, _ = uav_plans(milp, pb, sol.x)
        found.append((float(sol.objective), sum(p.length_m for p in plans.values())))
    if not found:
        return None
    decided = plan_combined(scenario)
    if decided.status == "optimal" and decided.objective is not None:
        found.append((float(decided.objective), sum(p.length_m for p in decided.uavs.values())))
    best = min(o for o, _ in found)
    lengths = [c for o, c in found if abs(o - best) <= 1e-6 * max(1.0, abs(best))]
    return CostSpread(min(lengths), max(lengths), best, len(lengths), len(seeds))


def equal_optima_cost_range(scenario: Scenario) -> tuple[float, float] | None:
    """(shortest, longest) mission cost among the equally optimal solutions found, m."""
    spread = equal_optima_costs(scenario)
    return None if spread is None else (spread.min_m, spread.max_m)
