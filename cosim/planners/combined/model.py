"""The MILP as plain arrays: column bounds, costs, integrality and a CSR constraint matrix.

Builders (:mod:`.thesis`, :mod:`.improved`) allocate named blocks of columns with
:class:`Columns` and add families of rows, each family vectorised, with :class:`Rows`.
The result, :class:`Milp`, is handed to HiGHS in one ``passModel`` call (:mod:`.solve`).
Building this way takes well under a millisecond for the thesis model; highspy's expression
layer took 20-190 ms for the same model (measured, see the notes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Mapping

import numpy as np
import scipy.sparse as sp

INF = np.inf


def bcast(x: np.ndarray | float, shape: tuple[int, ...]) -> np.ndarray:
    """``x`` broadcast to ``shape`` as a new array.

    Same result as ``np.broadcast_to(x, shape).copy()``; a few times faster for the small
    arrays here, where the model build's cost is per call, not per element.
    """
    a = np.asarray(x)
    if a.shape == shape:
        return a
    out = np.empty(shape, dtype=a.dtype)
    out[...] = a
    return out


def _floats(x: np.ndarray | float, shape: tuple[int, ...]) -> np.ndarray:
    """``x`` as a float array of ``shape`` (scalars filled, arrays broadcast)."""
    if isinstance(x, (int, float)):
        return np.full(shape, float(x))
    return bcast(np.asarray(x, dtype=float), shape)


class Columns:
    """Allocates blocks of columns; each block is an index array of a given shape."""

    def __init__(self) -> None:
        self.n = 0
        self.blocks: dict[str, np.ndarray] = {}
        # (size, shape, lo, hi, integrality, binary, cost) per block, values as given: they
        # are broadcast into the final arrays once, in arrays(), because the build's cost is
        # per numpy call, not per element.
        self._specs: list[tuple[int, tuple[int, ...], Any, Any, int, bool, Any]] = []

    def add(self, name: str, shape: tuple[int, ...], lo: float | np.ndarray, hi: float | np.ndarray,
            integer: bool = False, cost: float | np.ndarray = 0.0, binary: bool = False) -> np.ndarray:
        """A new block ``name`` of ``shape``; returns its column indices with that shape.

        ``binary`` declares 0-1 columns (integer; ``lo``/``hi`` may still fix some of them,
        which is how implied bounds enter without changing the model's structure).
        """
        size = math.prod(shape)
        idx = np.arange(self.n, self.n + size).reshape(shape)
        self.n += size
        self.blocks[name] = idx
        self._specs.append((size, shape, lo, hi, 1 if (integer or binary) else 0, binary, cost))
        return idx

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(lower, upper, integrality, cost, is_binary), each of length ``n``."""
        if not self._specs:
            return np.zeros(0), np.zeros(0), np.zeros(0, np.int32), np.zeros(0), np.zeros(0, bool)
        n = self.n
        lo, hi, cost = np.empty(n), np.empty(n), np.empty(n)
        integ = np.empty(n, dtype=np.int32)
        binary = np.empty(n, dtype=bool)
        start = 0
        for size, shape, blo, bhi, kind, is_bin, bcost in self._specs:
            end = start + size
            # Slice assignment broadcasts and converts to float exactly as
            # np.asarray(x, float) followed by broadcasting did.
            lo[start:end].reshape(shape)[...] = blo
            hi[start:end].reshape(shape)[...] = bhi
            cost[start:end].reshape(shape)[...] = bcost
            integ[start:end] = kind
            binary[start:end] = is_bin
            start = end
        return lo, hi, integ, cost, binary


class Rows:
    """Collects row families as COO triplets; ``lo <= A x <= hi``."""

    def __init__(self) -> None:
        self.n = 0
        self.families: dict[str, tuple[int, int]] = {}
        # (rows, terms, cols, vals, lo, hi) per family, as given; broadcast into the CSR
        # arrays once, in matrix() (one allocation per array instead of several per family).
        self._specs: list[tuple[int, int, np.ndarray, Any, Any, Any]] = []
        self._nnz = 0

    def add(self, name: str, cols: np.ndarray, vals: np.ndarray | float,
            lo: np.ndarray | float, hi: np.ndarray | float) -> None:
        """A family of rows: ``cols`` and ``vals`` of shape (rows, terms) (vals broadcast).

        Parameters
        ----------
        name : str
            Family name (e.g. ``"max_force"``); repeated names extend the family's range.
        cols : ndarray of int, shape (R, K)
            Column index of each term of each row.
        vals : ndarray or float, broadcastable to (R, K)
            Coefficients.
        lo, hi : ndarray or float, broadcastable to (R,)
            Row bounds (``-inf``/``inf`` for one-sided rows).
        """
        cols = np.asarray(cols)
        if cols.ndim == 1:
            cols = cols[:, None]
        nr, nk = cols.shape
        if nr == 0:
            return
        self._specs.append((nr, nk, cols, vals, lo, hi))
        self._nnz += nr * nk
        start = self.families.get(name, (self.n, self.n))[0]
        self.families[name] = (start, self.n + nr)
        self.n += nr

    def matrix(self, ncols: int) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray]:
        """(A as CSR, row lower, row upper).

        Rows are added whole and in order, so the CSR arrays are the terms in order and
        the cumulative row lengths; no sort. Zero coefficients (a big-M that the bounds
        made 0) are kept: HiGHS drops them itself. A row never names a column twice.
        """
        if not self._specs:
            return sp.csr_matrix((0, ncols)), np.zeros(0), np.zeros(0)
        data = np.empty(self._nnz)
        indices = np.empty(self._nnz, dtype=np.int32)
        rlo, rhi = np.empty(self.n), np.empty(self.n)
        lengths = np.empty(self.n, dtype=np.int32)
        r = e = 0
        for nr, nk, cols, vals, lo, hi in self._specs:
            r1, e1 = r + nr, e + nr * nk
            # Slice assignment broadcasts and casts like the explicit np.full/broadcast +
            # concatenate + astype(int32) it replaces (same values, same dtypes).
            indices[e:e1].reshape(nr, nk)[...] = cols
            data[e:e1].reshape(nr, nk)[...] = vals
            rlo[r:r1] = lo
            rhi[r:r1] = hi
            lengths[r:r1] = nk
            r, e = r1, e1
        indptr = np.zeros(self.n + 1, dtype=np.int32)
        np.cumsum(lengths, out=indptr[1:])
        a = sp.csr_matrix((data, indices, indptr), shape=(self.n, ncols))
        return a, rlo, rhi


@dataclass(frozen=True)
class Milp:
    """A MILP ``min c x + offset`` s.t. ``row_lo <= A x <= row_hi``, ``col_lo <= x <= col_hi``.

    Attributes
    ----------
    cost, col_lo, col_hi : ndarray, shape (n,)
    integrality : ndarray of int32, shape (n,)
        1 for integer columns (binaries are integers with bounds 0..1).
    is_binary : ndarray of bool, shape (n,)
        Columns declared binary (some may be fixed by implied bounds).
    a : scipy.sparse.csr_matrix, shape (m, n)
    row_lo, row_hi : ndarray, shape (m,)
    blocks : mapping of str to ndarray
        Column indices of each named variable block, for decoding.
    families : mapping of str to (int, int)
        Row range of each named constraint family.
    offset : float
        Constant added to the objective.
    info : mapping
        Builder facts (zones used, symmetry groups, notes).
    """

    cost: np.ndarray
    col_lo: np.ndarray
    col_hi: np.ndarray
    integrality: np.ndarray
    is_binary: np.ndarray
    a: sp.csr_matrix
    row_lo: np.ndarray
    row_hi: np.ndarray
    blocks: Mapping[str, np.ndarray]
    families: Mapping[str, tuple[int, int]]
    offset: float = 0.0
    info: Mapping[str, Any] = field(default_factory=dict)

    @property
    def columns(self) -> int:
        return int(self.cost.shape[0])

    @property
    def rows(self) -> int:
        return int(self.a.shape[0])

    @property
    def binaries(self) -> int:
        return int(np.count_nonzero(self.is_binary))

    def size(self) -> dict[str, int]:
        return {"columns": self.columns, "rows": self.rows, "binaries": self.binaries}


def assemble(cols: Columns, rows: Rows, *, offset: float = 0.0,
             info: Mapping[str, Any] | None = None) -> Milp:
    """Freeze the collected columns and rows into a :class:`Milp`."""
    lo, hi, integ, cost, binary = cols.arrays()
    a, rlo, rhi = rows.matrix(cols.n)
    return Milp(cost, lo, hi, integ, binary, a, rlo, rhi, dict(cols.blocks), dict(rows.families),
                offset, dict(info or {}))
