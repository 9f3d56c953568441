"""``cosim compare``: both planners on the same scenarios, against the thesis's tables."""

from cosim.compare.run import ComparisonRow, compare_scenarios

__all__ = ["ComparisonRow", "compare_scenarios"]
