"""Run a sweep's runs on a local process pool or a Dask cluster, streaming rows to a file.

Rows are appended to a JSON-lines file as each run finishes, so an interrupted sweep keeps
its finished runs and ``resume`` continues it.
"""

from __future__ import annotations

import json
import os
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator

from cosim.errors import InputError
from cosim.scenario.model import Scenario
from cosim.scenario.overrides import Override
from cosim.sweep.runs import Perturbation, RunSpec, run_one, specs_for
from cosim.sweep.stats import aggregate


@dataclass(frozen=True)
class SweepResult:
    rows: tuple[dict[str, Any], ...]
    stats: dict[str, Any]
    out_path: str | None
    backend: str
    workers: int
    resumed: int

    def to_json(self) -> dict[str, Any]:
        return {"backend": self.backend, "workers": self.workers, "runs": len(self.rows),
                "resumed": self.resumed, "out": self.out_path, "stats": self.stats}


def _read_done(path: Path) -> tuple[dict[int, dict[str, Any]], int]:
    """Rows already in a JSON-lines file, and the length in bytes of its complete lines.

    Only the last line may be torn (an interrupted write leaves no newline after it); it is
    left out of the length so that it can be cut off before rows are appended. Any other
    line that is not a result row means the file is not a sweep's, and is refused.
    """
    done: dict[int, dict[str, Any]] = {}
    if not path.exists():
        return done, 0
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise InputError(str(path), "", f"cannot be read ({exc.strerror or exc})") from None
    *complete, last = data.split(b"\n")
    keep = len(data) - len(last)
    for n, raw in enumerate(complete, 1):
        row = _row(raw)
        if row is None:
            if raw.strip():
                raise InputError(str(path), f"line {n}", "not a sweep result row; cannot resume it")
            continue
        done[int(row["index"])] = row
    tail = _row(last)
    if tail is not None:  # a whole row whose newline was lost: keep it
        done[int(tail["index"])] = tail
        keep = len(data)
    return done, keep


def _row(raw: bytes) -> dict[str, Any] | None:
    """One JSON-lines row of a sweep, or ``None`` when ``raw`` is not one."""
    try:
        row = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError):
        return None
    return row if isinstance(row, dict) and isinstance(row.get("index"), int) else None


#: The worker's native thread-pool limits, kept alive for the life of the worker process.
_LIMITS: Any = None


def _one_native_thread() -> None:
    """Worker initialiser: one BLAS/OpenMP thread per process.

    The sweep's parallelism is across processes; each process's OpenBLAS would otherwise start
    a thread per core and the workers would fight over the cores (measured: 2 workers no
    faster than 1 on 2 cores).
    """
    global _LIMITS
    from threadpoolctl import threadpool_limits

    _LIMITS = threadpool_limits(limits=1)


def _local(specs: list[RunSpec], workers: int) -> Iterator[dict[str, Any]]:
    if workers == 1:
        for s in specs:
            yield run_one(s)
        return
    with ProcessPoolExecutor(max_workers=workers, initializer=_one_native_thread) as pool:
        futures = [pool.submit(run_one, s) for s in specs]
        try:
            for f in as_completed(futures):
                yield f.result()
        except BaseException:
            for f in futures:
                f.cancel()
            raise


def _dask(specs: list[RunSpec], address: str) -> Iterator[dict[str, Any]]:
    try:
        from distributed import Client
        from distributed import as_completed as dask_completed
    except ImportError:
        raise InputError("--scheduler", "", "needs dask.distributed: pip install 'cosim[cluster]'") from None
    try:
        client = Client(address, timeout="10s")
    except (OSError, TimeoutError, ValueError) as exc:  # ValueError: a malformed address
        raise InputError("--scheduler", "", f"cannot reach the Dask scheduler at {address} ({exc})") from None
    try:
        futures = client.map(run_one, specs, pure=False)
        for f in dask_completed(futures):
            yield f.result()
    finally:
        client.close()


def _resumed(out_path: Path | None, resume: bool, seed: int, planner: str,
             overrides: tuple[Override, ...]) -> dict[int, dict[str, Any]]:
    """The rows already done in ``out_path`` (with ``resume``); refuses to mix sweeps, and
    cuts off a torn last line so that the rows appended next start on a line of their own."""
    if out_path is None:
        return {}
    if out_path.is_dir():
        raise InputError("--out", "", f"{out_path}: is a folder; name the sweep's .jsonl file")
    if out_path.exists() and not resume:
        raise InputError(str(out_path), "", "exists; pass --resume to continue that sweep, or another --out")
    done, keep = _read_done(out_path) if resume else ({}, 0)
    sets = [o.text for o in overrides]
    for row in done.values():
        if row.get("seed") != seed or row.get("planner") != planner or row.get("overrides", []) != sets:
            raise InputError(str(out_path), "", "holds a sweep with another seed, planner or --set; "
                                                "cannot resume it")
    try:
        out_path.parent.mkdir(parents=True, exist_ok=True)
        if out_path.exists():
            with out_path.open("r+b") as fh:
                fh.truncate(keep)
                fh.seek(max(keep - 1, 0))
                if keep and fh.read(1) != b"\n":
                    fh.seek(0, os.SEEK_END)
                    fh.write(b"\n")
    except OSError as exc:
        raise InputError("--out", "", f"cannot write {out_path}: {exc.strerror or exc}") from None
    return done


#: No perturbation: only the mission's own random events vary between runs.
NO_PERTURBATION = Perturbation()


def run_sweep(scenario_path: str | Path, *, planner: str, runs: int, seed: int = 0,
              perturbation: Perturbation = NO_PERTURBATION, workers: int | None = None,
              scheduler: str | None = None, out_path: Path | None = None, resume: bool = False,
              on_row: Callable[[int, int], None] | None = None,
              overrides: tuple[Override, ...] = (),
              loaded: tuple[Scenario, str] | None = None) -> SweepResult:
    """Run ``runs`` seeded flights of a scenario.

    Parameters
    ----------
    scenario_path : path
        The scenario file, read here once: every run carries its text and aircraft name, so
        workers on other hosts need no shared file system.
    planner : str
    runs : int
        Number of runs; run ``i`` is seeded from (``seed``, ``i``), whatever backend runs it.
    workers : int, optional
        Local processes (default: the CPU count). Ignored with ``scheduler``.
    scheduler : str, optional
        Address of a Dask scheduler (``tcp://host:8786``): run there instead.
    out_path : Path, optional
        JSON-lines file receiving a row per finished run.
    resume : bool
        Keep the rows already in ``out_path`` and run only the missing ones.
    on_row : callable(done, total), optional
        Progress callback.
    overrides : tuple of Override
        ``--set`` overrides every run applies to the scenario (recorded in each row).
    loaded : (Scenario, str), optional
        The scenario and its text as already read (with ``overrides``), so that the file is
        not read again (see :func:`~cosim.sweep.runs.specs_for`).
    """
    specs_all = specs_for(scenario_path, planner=planner, seed=seed, runs=runs, perturbation=perturbation,
                          overrides=overrides, loaded=loaded)
    done = _resumed(out_path, resume, seed, planner, overrides)
    resumed = len(done)
    todo = [s for s in specs_all if s.index not in done]
    n_workers = workers or os.cpu_count() or 1
    if scheduler:
        stream: Iterable[dict[str, Any]] = _dask(todo, scheduler)
        backend = f"dask {scheduler}"
    else:
        stream = _local(todo, min(n_workers, max(1, len(todo))))
        backend = "local"
    rows = dict(done)
    fh = out_path.open("a", encoding="utf-8") if out_path is not None else None
    try:
        if on_row:
            on_row(len(rows), runs)
        for row in stream:
            rows[int(row["index"])] = row
            if fh is not None:
                fh.write(json.dumps(row, allow_nan=False, sort_keys=True) + "\n")
                fh.flush()
            if on_row:
                on_row(len(rows), runs)
    finally:
        if fh is not None:
            fh.close()
    ordered = tuple(rows[i] for i in sorted(rows))
    return SweepResult(ordered, aggregate(list(ordered)), str(out_path) if out_path else None,
                       backend, n_workers if not scheduler else 0, resumed)


__all__ = ["SweepResult", "run_sweep"]
