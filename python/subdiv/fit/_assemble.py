"""Banded normal equations of a least-squares fit, assembled without the design matrix.

The design matrix ``A`` (:func:`subdiv.fit.basis.design_matrix`) has ``width`` entries per
data point, in the columns ``base_i - r`` of the polygon extended past its ends. The
compiled kernel (``subdiv._kernel.lsq_normal``) evaluates those entries exactly as
``design_matrix`` does and sums them into the upper band of ``A_ext^T A_ext`` and into
``A_ext^T q`` over the extended columns, in one pass over the data and O(width^2) work per
point; nothing of size n is stored. The extended columns are then folded onto the m
control points by a sparse ``F`` (closed: column c onto c mod m; open: the boundary mode's
ghost rule, :func:`subdiv.fit._common.ghost_matrix`), ``A = A_ext F``, so
``A^T A = F^T (A_ext^T A_ext) F`` and ``A^T q = F^T (A_ext^T q)``: m-sized sparse products.
The residual ``A P - q`` is likewise computed by the kernel (``lsq_residual``) from
``F P`` without forming ``A``.

Without the compiled kernel (an older build) the callers use ``design_matrix`` instead.

Examples
--------
>>> import numpy as np
>>> from subdiv.fit.basis import design_matrix, limit_basis
>>> basis = limit_basis("b-spline")
>>> t = np.linspace(0.0, 4.0, 50)
>>> q = np.c_[np.sin(t), np.cos(t)]
>>> banded = assemble(basis, t, q, 5, closed=False, boundary="reflect")
>>> A = design_matrix(basis, t, 5, False, "reflect")
>>> bool(np.allclose(banded.gram.toarray(), (A.T @ A).toarray(), rtol=1e-13, atol=1e-15))
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ._common import ghost_matrix
from .basis import LimitBasis

try:  # the compiled kernel is optional at import time
    from subdiv import _kernel  # type: ignore[attr-defined]
except ImportError:  # pragma: no cover - exercised only without the built extension
    _kernel = None

__all__ = ["Banded", "assemble", "available"]


def available() -> bool:
    """Whether the compiled kernel has the least-squares assembly (else: design_matrix).

    Examples
    --------
    >>> isinstance(available(), bool)
    True
    """
    return hasattr(_kernel, "lsq_normal")


@dataclass(frozen=True, eq=False)
class Banded:
    """Normal equations of a fit, and what the residual needs.

    Attributes
    ----------
    gram : scipy.sparse.csr_matrix, shape (m, m)
        ``A^T A``.
    rhs : numpy.ndarray, shape (m, d)
        ``A^T q``.
    fold : scipy.sparse.csr_matrix
        ``F`` from the control points to the kernel's extended columns.
    cmin : int
        First extended column.
    layout : tuple
        The basis layout passed to the kernel.
    """

    gram: sp.csr_matrix
    rhs: np.ndarray
    fold: sp.csr_matrix
    cmin: int
    layout: tuple[float, float, float, int, int]


def _layout(basis: LimitBasis) -> tuple[float, float, float, int, int]:
    lo, hi = basis.support
    width = math.ceil(hi - lo) + 1
    return (float(basis.start), float(basis.step), float(lo), int(width),
            round(1.0 / basis.step))


def _slopes(basis: LimitBasis) -> np.ndarray:
    return basis.slopes if basis.slopes is not None else np.empty(0)


def assemble(basis: LimitBasis, parameters: np.ndarray, data: np.ndarray, m: int,
             closed: bool, boundary: str | None) -> Banded:
    """``A^T A`` and ``A^T q`` of the fit of ``data`` at ``parameters`` with m control points.

    Examples
    --------
    >>> from subdiv.fit.basis import limit_basis
    >>> b = assemble(limit_basis("b-spline"), np.arange(8.0), np.ones((8, 1)), 8, True, None)
    >>> b.gram.shape, b.rhs.round(12).ravel().tolist()
    ((8, 8), [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0])
    """
    layout = _layout(basis)
    width = layout[3]
    t = np.ascontiguousarray(parameters, dtype=np.float64)
    cmin, band, rhs_ext, used = _kernel.lsq_normal(t, data, basis.values, _slopes(basis), layout)
    cols = band.shape[0]
    if closed:
        first, size = cmin, cols
        ext = np.arange(cmin, cmin + cols)
        fold = sp.csr_matrix((np.ones(cols), (np.arange(cols), ext % m)), shape=(cols, m))
    else:  # the columns with a non-zero weight, and the control points themselves
        lo_used, hi_used = used if used is not None else (0, m - 1)
        first, last = min(0, lo_used), max(m - 1, hi_used)
        size = last - first + 1
        fold = ghost_matrix(m, first, last, str(boundary))
    if first != cmin or size != cols:  # the band over first .. first + size - 1
        sel = np.zeros((size, width))
        rsel = np.zeros((size, rhs_ext.shape[1]))
        a, b = max(first, cmin), min(first + size, cmin + cols)
        sel[a - first:b - first] = band[a - cmin:b - cmin]
        rsel[a - first:b - first] = rhs_ext[a - cmin:b - cmin]
        band, rhs_ext = sel, rsel
    rows = np.repeat(np.arange(size), width)
    cols_k = rows + np.tile(np.arange(width), size)
    vals = band.ravel()
    keep = (cols_k < size) & (vals != 0)
    upper = sp.csr_matrix((vals[keep], (rows[keep], cols_k[keep])), shape=(size, size))
    gram_ext = upper + sp.triu(upper, k=1, format="csr").T
    gram = (fold.T @ gram_ext @ fold).tocsr()
    return Banded(gram, np.asarray(fold.T @ rhs_ext), _full_fold(fold, first, cmin, cols),
                  cmin, layout)


def _full_fold(fold: sp.csr_matrix, first: int, cmin: int, cols: int) -> sp.csr_matrix:
    """``fold`` re-indexed onto every extended column of the kernel (zero rows elsewhere):
    the residual kernel looks up all ``width`` columns of a point, zero weights included."""
    if first == cmin and fold.shape[0] == cols:
        return fold
    coo = fold.tocoo()
    r = coo.row + (first - cmin)
    ok = (r >= 0) & (r < cols)
    return sp.csr_matrix((coo.data[ok], (r[ok], coo.col[ok])), shape=(cols, fold.shape[1]))


def residual_norms(banded: Banded, basis: LimitBasis, parameters: np.ndarray,
                   data: np.ndarray, control: np.ndarray) -> tuple[float, float]:
    """``(sum_i |F(t_i) - q_i|^2, max_i |F(t_i) - q_i|)`` for the control points ``control``.

    Examples
    --------
    >>> from subdiv.fit.basis import limit_basis
    >>> basis, t = limit_basis("b-spline"), np.arange(8.0)
    >>> b = assemble(basis, t, np.ones((8, 1)), 8, True, None)
    >>> [round(x, 12) for x in residual_norms(b, basis, t, np.ones((8, 1)), np.ones((8, 1)))]
    [0.0, 0.0]
    """
    t = np.ascontiguousarray(parameters, dtype=np.float64)
    ext = np.ascontiguousarray(banded.fold @ control)
    return _kernel.lsq_residual(t, data, basis.values, _slopes(basis), banded.layout, ext,
                                banded.cmin)
