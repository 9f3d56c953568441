"""The partially decoupled planner (thesis Chapter 2): Voronoi roadmap, Dijkstra, line of
sight, fillets, allocation, return to base.

Modules, one job each, in the order of the data: :mod:`.obstacles` (zones and threats as
circles and shapely polygons, every test an STRtree query), :mod:`.roadmap` (Voronoi
diagram, endpoints joined to it), :mod:`.costs` (Eq. 1-4), :mod:`.paths` (Dijkstra),
:mod:`.shorten` (line of sight), :mod:`.tighten` and :mod:`.tangent_step` (pulling paths
taut), :mod:`.fillet_geometry` and :mod:`.fillets` (turns kept out of the zones),
:mod:`.checks` (final check and cost), :mod:`.heading` (initial course),
:mod:`.context` (the chain for one snapshot), :mod:`.allocation`, :mod:`.home`,
:mod:`.details` and :mod:`.planner`.
"""

from cosim.planners.decoupled.home import plan_home
from cosim.planners.decoupled.planner import plan_decoupled

__all__ = ["plan_decoupled", "plan_home"]
