"""The subdivision operator as a sparse matrix: ``refine(P) == S @ P``.

Built level by level from the mask entries (and, for open polygons, the ghost-point
extension as a matrix of its own), independently of the refinement backends, so that tests
can check one against the other.

Examples
--------
>>> import numpy as np
>>> import subdiv
>>> S = subdiv.subdivision_matrix("chaikin", 4, closed=True, levels=1)
>>> S.shape
(8, 4)
>>> bool(np.allclose(S.sum(axis=1), 1.0))
True
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from subdiv.core.budget import check_memory_limit
from subdiv.core.convert import as_mask
from subdiv.core.errors import MemoryBudgetError
from subdiv.core.mask import Mask
from subdiv.core.scheme import Scheme
from subdiv.refinement.plan import GHOST_MODE_CODES, LevelPlan, make_plan

__all__ = ["subdivision_matrix"]


def _closed_level(mask: Mask, coeffs: np.ndarray, n: int) -> sp.csr_matrix:
    m = mask.arity
    rows, cols, vals = [], [], []
    fine = np.arange(m * n)
    for offset, c in enumerate(coeffs):
        if c == 0.0:
            continue
        e = mask.start + offset
        sel = fine[(fine - e) % m == 0]
        rows.append(sel)
        cols.append(((sel - e) // m) % n)
        vals.append(np.full(sel.size, c))
    return sp.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(m * n, n)
    )  # duplicates (when n is smaller than the support) are summed, as wrapping requires


def _ghost_matrix(n: int, level: LevelPlan, mode: int) -> sp.csr_matrix:
    gl, gr = level.ghost_left, level.ghost_right
    size = n + gl + gr
    rows, cols, vals = list(range(gl, gl + n)), list(range(n)), [1.0] * n
    for g in range(1, gl + 1):
        row = gl - g
        if mode == 1:  # 2 p_0 - p_g
            rows += [row, row]
            cols += [0, g]
            vals += [2.0, -1.0]
        else:  # p_0 - g (p_1 - p_0)
            rows += [row, row]
            cols += [0, 1]
            vals += [1.0 + g, -float(g)]
    for g in range(1, gr + 1):
        row = gl + n - 1 + g
        if mode == 1:
            rows += [row, row]
            cols += [n - 1, n - 1 - g]
            vals += [2.0, -1.0]
        else:
            rows += [row, row]
            cols += [n - 1, n - 2]
            vals += [1.0 + g, -float(g)]
    return sp.csr_matrix((vals, (rows, cols)), shape=(size, n))


def _open_level(mask: Mask, coeffs: np.ndarray, ext_first: int, ext_size: int,
                level: LevelPlan) -> sp.csr_matrix:
    m = mask.arity
    fine = np.arange(level.out_first, level.out_first + level.out_count)
    rows, cols, vals = [], [], []
    for offset, c in enumerate(coeffs):
        if c == 0.0:
            continue
        e = mask.start + offset
        sel = fine[(fine - e) % m == 0]
        coarse = (sel - e) // m - ext_first
        rows.append(sel - level.out_first)
        cols.append(coarse)
        vals.append(np.full(sel.size, c))
    cols_all = np.concatenate(cols)
    assert cols_all.min() >= 0 and cols_all.max() < ext_size, "plan reads outside polygon"
    return sp.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), cols_all)),
        shape=(level.out_count, ext_size),
    )


def subdivision_matrix(
    scheme: Scheme | Mask | str,
    n: int,
    closed: bool = True,
    levels: int = 1,
    boundary: str = "reflect",
    memory_limit: int | None = None,
) -> sp.csr_matrix:
    """Sparse matrix S with ``refine(scheme, P, levels, closed, boundary) == S @ P``.

    Parameters
    ----------
    scheme : Scheme, Mask or str
        A scheme with all parameters bound, or a catalogue name.
    n : int
        Number of control points.
    closed, levels, boundary
        As in :func:`subdiv.refine`.
    memory_limit : int, optional
        Byte budget for the matrix (estimated from its non-zero count before building).

    Returns
    -------
    scipy.sparse.csr_matrix, shape (N, n)

    Examples
    --------
    >>> S = subdivision_matrix("four-point", 5, closed=False, levels=2)  # doctest: +SKIP
    """
    mask = as_mask(scheme)
    plan = make_plan(mask, n, levels, closed=closed, boundary=boundary)
    coeffs = mask.to_numpy()
    # the k-level matrix has about N * (support of the k-step mask / m^k) non-zeros
    width = (mask.stop - mask.start) / (mask.arity - 1) + 2
    estimate = int(plan.output_size * width * 16)
    budget = check_memory_limit(memory_limit)
    if estimate > budget:
        raise MemoryBudgetError(
            f"the {plan.output_size:,} x {n} subdivision matrix needs about "
            f"{estimate / 2**20:,.0f} MiB, over the budget of {budget / 2**20:,.0f} MiB"
        )
    result = sp.identity(n, format="csr")
    if plan.closed:
        for size in plan.sizes[:-1]:
            result = _closed_level(mask, coeffs, size) @ result
        return result.tocsr()
    mode = GHOST_MODE_CODES[plan.boundary]
    for size, level in zip(plan.sizes[:-1], plan.levels, strict=True):
        ghost = _ghost_matrix(size, level, mode)
        step = _open_level(mask, coeffs, level.in_first - level.ghost_left, ghost.shape[0],
                           level)
        result = step @ (ghost @ result)
    return result.tocsr()
