"""Monte Carlo sweeps: many seeded runs of one scenario, on a process pool or a Dask cluster."""

from cosim.sweep.runner import SweepResult, run_sweep
from cosim.sweep.runs import Perturbation, RunSpec, run_one

__all__ = ["Perturbation", "RunSpec", "run_one", "SweepResult", "run_sweep"]
