"""Stencil tables: k levels of refinement composed once, applied many times.

A :class:`StencilTable` is a sparse table in CSR form: output point ``i`` is
``sum_k weights[k] * P[indices[k]]`` over ``k`` in ``indptr[i] .. indptr[i+1]``. Any linear
map from control points to curve points is such a table, so one type serves

* refinement: :func:`refinement_table` composes the k-level subdivision matrix
  (:func:`subdiv.subdivision_matrix`) for a fixed scheme, polygon size and boundary mode;
* limit stencils: :func:`subdiv.analysis.limit.limit_table` (closed polygons) or, for any
  limit-stencil matrix
  built elsewhere (e.g. from :mod:`subdiv.analysis.limit`), :meth:`StencilTable.from_matrix`;
* local stencils repeated around a closed polygon: :meth:`StencilTable.from_local`.

Tables compose (``table_b @ table_a``), so "refine k levels, then project to the limit" is
one table. Applying a table is the interactive case: same scheme and polygon size, moving
points. The compiled kernel applies it in parallel, with the GIL released, into an optional
``out=`` buffer; without the kernel scipy does the product.

Examples
--------
>>> import numpy as np
>>> from subdiv import refine
>>> table = refinement_table("chaikin", n=4, levels=2)
>>> table.shape
(16, 4)
>>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
>>> bool(np.allclose(table.apply(square), refine("chaikin", square, levels=2)))
True
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import scipy.sparse as sp

from subdiv.core.errors import InvalidPointsError
from subdiv.core.mask import Mask
from subdiv.core.scheme import Scheme
from subdiv.refinement.matrix import subdivision_matrix
from subdiv.refinement.refine import (
    _allocate,
    _check_dtype,
    _check_finite_result,
    _check_out,
    _check_threads,
    _kernel,
    _kernel_error,
    validate_points,
)

__all__ = ["StencilTable", "refinement_table"]


class StencilTable:
    """A sparse table mapping ``n`` control points to ``N`` output points.

    Parameters
    ----------
    indptr, indices, weights : array_like
        CSR arrays: row ``i`` uses entries ``indptr[i] .. indptr[i+1] - 1``.
    n : int
        Number of control points (columns).

    Examples
    --------
    >>> t = StencilTable([0, 2, 3], [0, 1, 1], [0.5, 0.5, 1.0], n=2)
    >>> t.apply(np.array([[0.0], [2.0]])).ravel().tolist()
    [1.0, 2.0]
    """

    def __init__(self, indptr: Any, indices: Any, weights: Any, n: int) -> None:
        if isinstance(n, bool) or not isinstance(n, int | np.integer):
            raise InvalidPointsError(f"n must be an integer column count, got {n!r}")
        arrays = []
        for name, values, kind in (("indptr", indptr, np.int64), ("indices", indices, np.int64),
                                   ("weights", weights, np.float64)):
            try:
                if isinstance(values, str) or np.iscomplexobj(values):
                    raise TypeError
                raw = np.asarray(values)
                if kind is np.int64 and raw.size and raw.dtype.kind not in "iu":
                    raise TypeError
                arrays.append(np.ascontiguousarray(raw, dtype=kind))
            except (TypeError, ValueError, OverflowError):
                raise InvalidPointsError(f"{name} must be an array of "
                                         f"{'integers' if kind is np.int64 else 'numbers'}, "
                                         f"got {values!r:.60}") from None
        self.indptr, self.indices, self.weights = arrays
        self.n = int(n)
        ip, ix, w = self.indptr, self.indices, self.weights
        if self.n < 1:
            raise InvalidPointsError(f"a stencil table needs n >= 1 columns, got {n}")
        if ip.ndim != 1 or ix.ndim != 1 or w.ndim != 1 or ip.size < 1 or ip[0] != 0:
            raise InvalidPointsError("indptr, indices and weights must be 1-D; indptr[0] == 0")
        if ix.size != w.size or ip[-1] != ix.size or np.any(np.diff(ip) < 0):
            raise InvalidPointsError("indptr must be non-decreasing and end at len(indices)")
        if ix.size and (ix.min() < 0 or ix.max() >= self.n):
            raise InvalidPointsError(f"stencil indices must lie in 0 .. {self.n - 1}")
        if not np.all(np.isfinite(w)):
            raise InvalidPointsError("stencil weights must be finite")

    # constructors ------------------------------------------------------------------------

    @classmethod
    def from_matrix(cls, matrix: Any) -> StencilTable:
        """The table of a (scipy sparse or dense) ``N x n`` matrix; zeros are dropped.

        Examples
        --------
        >>> import scipy.sparse as sp
        >>> StencilTable.from_matrix(sp.identity(3)).shape
        (3, 3)
        """
        csr = sp.csr_matrix(matrix, dtype=np.float64)
        csr.eliminate_zeros()
        csr.sort_indices()
        return cls(csr.indptr, csr.indices, csr.data, csr.shape[1])

    @classmethod
    def from_local(cls, offsets: Sequence[int], weights: Sequence[Any], n: int) -> StencilTable:
        """A local stencil ``out[i] = sum w_k P[(i + offsets[k]) mod n]`` at every point of a
        closed ``n``-gon (weights may be exact numbers; they are converted to floats).

        Examples
        --------
        >>> t = StencilTable.from_local([-1, 0, 1], [1 / 6, 2 / 3, 1 / 6], 4)
        >>> t.shape, t.nnz
        ((4, 4), 12)
        """
        offs = np.asarray(offsets, dtype=np.int64)
        w = np.asarray([float(x) for x in weights], dtype=np.float64)
        if offs.shape != w.shape or offs.ndim != 1:
            raise InvalidPointsError("offsets and weights must be 1-D of the same length")
        rows = np.repeat(np.arange(n), offs.size)
        cols = (rows + np.tile(offs, n)) % n
        mat = sp.csr_matrix((np.tile(w, n), (rows, cols)), shape=(n, n))  # sums wraps
        return cls.from_matrix(mat)

    # properties --------------------------------------------------------------------------

    @property
    def shape(self) -> tuple[int, int]:
        """``(N, n)``: output points by control points."""
        return (self.indptr.size - 1, self.n)

    @property
    def nnz(self) -> int:
        """Number of stored weights."""
        return int(self.indices.size)

    def to_matrix(self) -> sp.csr_matrix:
        """The table as a scipy CSR matrix.

        Examples
        --------
        >>> StencilTable([0, 1], [0], [2.0], 1).to_matrix().toarray().tolist()
        [[2.0]]
        """
        return sp.csr_matrix((self.weights, self.indices, self.indptr), shape=self.shape)

    def __matmul__(self, other: StencilTable) -> StencilTable:
        """Composition: ``(a @ b).apply(P) == a.apply(b.apply(P))``."""
        if not isinstance(other, StencilTable):
            return NotImplemented
        if other.shape[0] != self.n:
            raise InvalidPointsError(
                f"cannot compose a {self.shape} table with a {other.shape} table"
            )
        return StencilTable.from_matrix(self.to_matrix() @ other.to_matrix())

    def __repr__(self) -> str:
        return f"StencilTable(shape={self.shape}, nnz={self.nnz})"

    # application -------------------------------------------------------------------------

    def apply(self, points: Any, *, out: np.ndarray | None = None, threads: int | None = None,
              dtype: Any = None) -> np.ndarray:
        """Evaluate the table on control points ``(n, d)`` or a batch ``(b, n, d)``.

        ``out``, ``threads`` and ``dtype`` work as in :func:`subdiv.refine`; all input is
        checked before any work.

        Examples
        --------
        >>> t = StencilTable.from_local([0, 1], [0.5, 0.5], 3)
        >>> t.apply(np.array([[[0.0], [1.0], [2.0]]] * 2)).shape
        (2, 3, 1)
        """
        kind = _check_dtype(dtype, out)
        nthreads = _check_threads(threads)
        arr = validate_points(points, kind)
        if arr.shape[-2] != self.n:
            raise InvalidPointsError(
                f"this table takes {self.n} control points, got {arr.shape[-2]}"
            )
        batched = arr.ndim == 3
        b, d = (arr.shape[0] if batched else 1), arr.shape[-1]
        rows = self.shape[0]
        shape = (b, rows, d) if batched else (rows, d)
        if out is not None:
            _check_out(out, shape, kind, arr)
        else:
            out = _allocate(shape, kind)
        if _kernel is not None:
            target = out if type(out) is np.ndarray else out.view(np.ndarray)
            try:
                _kernel.apply_stencils(self.indptr, self.indices, self.weights,
                                       np.ascontiguousarray(arr.reshape(b, self.n, d)),
                                       target.reshape(b, rows, d), nthreads)
            except _kernel.KernelError as err:
                raise _kernel_error(err) from None
            return out
        mat = self.to_matrix()
        result = [mat @ arr[k].astype(np.float64) for k in range(b)] if batched else \
            mat @ arr.astype(np.float64)
        result = np.asarray(result)
        _check_finite_result(result, kind)
        out[...] = result
        return out


def refinement_table(
    scheme: Scheme | Mask | str,
    n: int,
    levels: int = 1,
    closed: bool = True,
    boundary: str = "reflect",
    memory_limit: int | None = None,
) -> StencilTable:
    """The k-level refinement of an ``n``-point polygon as a stencil table.

    ``refinement_table(s, n, k, closed, boundary).apply(P)`` equals
    ``refine(s, P, k, closed, boundary)``.

    Examples
    --------
    >>> refinement_table("chaikin", 5, 3).shape
    (40, 5)
    """
    S = subdivision_matrix(scheme, n, closed=closed, levels=levels, boundary=boundary,
                           memory_limit=memory_limit)
    return StencilTable.from_matrix(S)
