"""The flight layer: JSBSim aircraft, their autopilot, envelope and path-following guidance.

:class:`cosim.flight.vehicle.Vehicle` is what the sim loop flies; everything in SI units,
JSBSim's own units confined to :mod:`cosim.flight.jsbsim_adapter`.
"""
