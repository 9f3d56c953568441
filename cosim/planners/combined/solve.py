"""Hand a :class:`~cosim.planners.combined.model.Milp` to HiGHS and read the answer.

The model goes in with one ``passModel`` call (CSR arrays). HiGHS is driven through
``highspy._core._Highs``, the pybind class under ``highspy.Highs``: the Python wrapper
enables callbacks in its constructor, which makes HiGHS print its banner on stdout before
``output_flag`` can be switched off, and stdout carries ``cosim plan --json``.
"""

from __future__ import annotations

import threading
import time
from dataclasses import dataclass

import numpy as np

try:  # the pybind core class; see the module docstring
    from highspy._core import _Highs as _HighsCore
except ImportError:  # pragma: no cover - older highspy layouts
    from highspy import Highs as _HighsCore
import highspy

from cosim.planners.combined.model import Milp

#: Fixed random seed, so that the same model gives the same plan on every run. It is
#: HiGHS's own default, set explicitly; it was not chosen for speed (on s1 the run time
#: varies about 6x between seeds, see the benchmark).
RANDOM_SEED = 0
#: HiGHS threads. One: these models are small, a single thread is deterministic, and with
#: the default pool HiGHS spent about 19 ms waiting on its workers on a 2-core machine.
THREADS = 1
#: Primal heuristics switched on beyond HiGHS's defaults. On the thesis model nearly all of
#: the time went into root cut rounds that could not move the bound while no incumbent
#: existed; the shifting heuristic finds one at once (median 45 -> 9 ms on s4, measured).
HEURISTICS = {"mip_heuristic_run_shifting": True}
#: The MIP's relative gap at which HiGHS stops. The thesis objective's smallest step is
#: epsilon (0.001) on a value of a few steps, so 1e-5 never stops short of the optimum.
MIP_REL_GAP = 1e-5

_STATUS = highspy.HighsModelStatus
# passModel's enum arguments as ints, looked up once: pybind enum attribute lookups cost
# about as much as a small numpy call each, and load() runs in every plan's build time.
_ROWWISE = int(highspy.MatrixFormat.kRowwise.value)
_MINIMIZE = int(highspy.ObjSense.kMinimize.value)
_ERROR = highspy.HighsStatus.kError


@dataclass(frozen=True)
class Solution:
    """HiGHS's answer.

    Attributes
    ----------
    status : str
        ``"optimal"``, ``"time_limit"``, ``"feasible"`` (stopped otherwise with a solution),
        ``"infeasible"`` or ``"no_solution"``.
    x : ndarray or None
        Column values when a solution exists.
    objective : float or None
        Objective of ``x``.
    gap : float or None
        Relative MIP gap HiGHS reports.
    bound : float or None
        Best dual bound.
    run_s : float
        Wall time of ``run()`` alone, seconds.
    cpu_s : float
        Process CPU time of ``run()``, seconds (a fairer measure on a shared machine).
    nodes : int
        Branch-and-bound nodes.
    model_status : str
        HiGHS's own model status text.
    """

    status: str
    x: np.ndarray | None
    objective: float | None
    gap: float | None
    bound: float | None
    run_s: float
    cpu_s: float
    nodes: int
    model_status: str


_pool_lock = threading.Lock()
_pool_threads: int | None = None


def _ensure_pool(h: _HighsCore, threads: int) -> None:
    """Size HiGHS's process-wide thread pool for ``threads``, once per process.

    HiGHS fixes its pool at the first ``run()`` of the process, and ``run()`` fails when a
    later instance asks for another count; rebuilding the pool while another thread is
    solving would pull it from under that solve, so it is rebuilt once, under a lock, and
    again only if a ``run()`` reports the mismatch (:func:`run` retries then).
    """
    global _pool_threads
    with _pool_lock:
        if _pool_threads != threads:
            _reset_pool(h)
            _pool_threads = threads


def _reset_pool(h: _HighsCore) -> None:
    """Rebuild HiGHS's thread pool; highspy before 1.8 (the floor, 1.7.2) cannot, and there
    the pool keeps the size of the process's first run."""
    reset = getattr(h, "resetGlobalScheduler", None)
    if reset is not None:
        reset(True)


def load(milp: Milp, *, time_limit_s: float, threads: int | None = THREADS,
         max_nodes: int | None = None, rel_gap: float = MIP_REL_GAP,
         abs_gap: float | None = None) -> _HighsCore:
    """A HiGHS instance holding ``milp`` (one ``passModel`` call) with cosim's options.

    ``max_nodes`` bounds the branch-and-bound work (HiGHS ``mip_max_nodes``): unlike the
    wall-clock ``time_limit_s`` it stops every run at the same point, on any machine.
    ``rel_gap`` and ``abs_gap`` are HiGHS's ``mip_rel_gap`` and ``mip_abs_gap`` (the latter
    HiGHS's default when None); the lexicographic stages set both (:mod:`.lexico`).
    """
    h = _HighsCore()
    h.setOptionValue("output_flag", False)
    if max_nodes is not None:
        h.setOptionValue("mip_max_nodes", int(max_nodes))
    h.setOptionValue("random_seed", RANDOM_SEED)
    h.setOptionValue("mip_rel_gap", float(rel_gap))
    if abs_gap is not None:
        h.setOptionValue("mip_abs_gap", float(abs_gap))
    h.setOptionValue("time_limit", float(time_limit_s))
    for key, value in HEURISTICS.items():
        h.setOptionValue(key, value)
    if threads is not None:
        h.setOptionValue("threads", int(threads))
        _ensure_pool(h, int(threads))
    a = milp.a
    # One call with the raw arrays (row-wise matrix, int32 integrality): the HighsLp route
    # needs a Python object per column for the integrality. HiGHS copies them, so arrays
    # of the right dtype are passed as they are (no astype copies).
    status = h.passModel(
        milp.columns, milp.rows, int(a.nnz), _ROWWISE, _MINIMIZE, float(milp.offset),
        milp.cost, milp.col_lo, milp.col_hi, milp.row_lo, milp.row_hi,
        np.asarray(a.indptr, dtype=np.int32), np.asarray(a.indices, dtype=np.int32),
        np.asarray(a.data, dtype=float), np.asarray(milp.integrality, dtype=np.int32))
    if status == _ERROR:
        raise RuntimeError("HiGHS rejected the model (passModel failed)")
    return h


def set_start(h: _HighsCore, index: np.ndarray, value: np.ndarray) -> bool:
    """Give HiGHS a (possibly partial) MIP start; unknown columns are left to HiGHS.

    HiGHS fixes the given values and tries to complete them (a small sub-MIP); a start it
    cannot complete is ignored. Returns whether HiGHS accepted the call.
    """
    idx = np.asarray(index, dtype=np.int32)
    val = np.asarray(value, dtype=float)
    try:
        return h.setSolution(int(idx.size), idx, val) != highspy.HighsStatus.kError
    except TypeError:
        # highspy before 1.8 (the floor, 1.7.2) takes only a whole solution.
        n = int(h.getNumCol())
        if idx.size != n or not np.array_equal(np.sort(idx), np.arange(n)):
            return False
        full = highspy.HighsSolution()
        col = np.empty(n)
        col[idx] = val
        full.col_value = col.tolist()
        return h.setSolution(full) != highspy.HighsStatus.kError


def run(h: _HighsCore) -> Solution:
    """Run HiGHS on a loaded model and read status, solution, objective and gap."""
    global _pool_threads
    c0, t0 = time.process_time(), time.perf_counter()
    call = h.run()
    if call == highspy.HighsStatus.kError and h.getModelStatus() == _STATUS.kNotset:
        # Someone else in this process rebuilt HiGHS's pool for another thread count.
        with _pool_lock:
            _reset_pool(h)
            _pool_threads = None
        c0, t0 = time.process_time(), time.perf_counter()
        call = h.run()
    run_s = time.perf_counter() - t0
    cpu_s = time.process_time() - c0
    ms = h.getModelStatus()
    info = h.getInfo()
    text = h.modelStatusToString(ms)
    nodes = int(getattr(info, "mip_node_count", 0))
    has_x = int(info.primal_solution_status) == 2  # kSolutionStatusFeasible
    if call == highspy.HighsStatus.kError and not has_x:
        raise RuntimeError(f"HiGHS failed: {text}")
    if ms == _STATUS.kInfeasible:
        return Solution("infeasible", None, None, None, None, run_s, cpu_s, nodes, text)
    x = np.asarray(h.getSolution().col_value) if has_x else None
    obj = float(info.objective_function_value) if has_x else None
    gap = float(info.mip_gap) if has_x and np.isfinite(info.mip_gap) else None
    bound = float(info.mip_dual_bound) if np.isfinite(info.mip_dual_bound) else None
    if ms == _STATUS.kOptimal:
        status = "optimal"
    elif x is None:
        status = "no_solution"
    elif ms == _STATUS.kTimeLimit:
        status = "time_limit"
    else:
        status = "feasible"
    return Solution(status, x, obj, gap, bound, run_s, cpu_s, nodes, text)
