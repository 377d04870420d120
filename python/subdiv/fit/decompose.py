r"""Reverse subdivision: a fine polygon as a coarse polygon plus details, and back.

One level: with the subdivision matrix ``S`` (:func:`subdiv.subdivision_matrix`, n coarse to
N fine points), the coarse polygon is the least-squares projection
``c = argmin |S c - f|``, i.e. ``(S^T S) c = S^T f``, and the details are the residual
``d = f - S c``. Then ``f = S c + d`` exactly (:func:`reconstruct`), ``S^T d = 0``, and a
fine polygon that *is* a refinement has zero details. Several levels repeat this on the
coarse polygon. The projection exists when ``S`` has full column rank (``S^T S`` is
non-singular; its condition number is reported).

Exact input (Fractions or sympy Rationals) with a rational scheme is decomposed in rational
arithmetic (at most 2000 fine points), so the reconstruction reproduces it exactly; float
input reconstructs to rounding (about 1e-16 relative).

Closed polygons need N divisible by m per level. Open polygons: the coarse size is the n
whose ``levels``-level refinement with the boundary mode has N points (an error says which N
are possible); each level uses that plan's step, as :func:`subdiv.refine` does (for schemes
with a non-zero grid shift the step depends on the level, so an open multi-level
decomposition is not a repeated one-level one).

Examples
--------
>>> import numpy as np
>>> import subdiv
>>> coarse = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]])
>>> fine = subdiv.refine("chaikin", coarse, levels=2)
>>> dec = decompose("chaikin", fine, levels=2)
>>> bool(np.allclose(dec.coarse, coarse)), float(abs(dec.details[0]).max()) < 1e-12
(True, True)
>>> bool(np.allclose(reconstruct("chaikin", dec), fine))
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from subdiv.core.errors import SubdivError
from subdiv.core.mask import Mask
from subdiv.core.scheme import Scheme
from subdiv.refinement.matrix import _ghost_matrix, _open_level, subdivision_matrix
from subdiv.refinement.plan import GHOST_MODE_CODES, RefinementPlan, make_plan

from ._common import (
    EXACT_MAX_POINTS,
    apply_rows,
    as_object_array,
    check_boundary,
    exact_data,
    float_data,
    ghost_rule,
    is_exact_input,
    resolve_mask,
    rms,
    scheme_label,
    solve_exact,
)
from .errors import FitDataError, FitError, IllConditionedError

__all__ = ["Decomposition", "decompose", "reconstruct"]

MAX_DECOMPOSE_CONDITION = 1e12


@dataclass(frozen=True, eq=False)
class Decomposition:
    """Coarse polygon and details, coarsest level last.

    Attributes
    ----------
    coarse : numpy.ndarray, shape (n, d)
        The coarsest polygon (floats, or Fractions when exact).
    details : tuple of numpy.ndarray
        ``details[0]`` belongs to the finest level (shape of the input), ``details[-1]``
        to the level just above ``coarse``.
    sizes : tuple of int
        Point counts from the finest polygon to the coarsest.
    conditions : tuple of float
        Condition number of ``S^T S`` per level (2-norm, from its eigenvalues).
    detail_rms : tuple of float
        RMS size of each level's details.
    closed, boundary, exact, scheme
        As used.
    """

    coarse: np.ndarray = field(repr=False)
    details: tuple[np.ndarray, ...] = field(repr=False)
    sizes: tuple[int, ...]
    conditions: tuple[float, ...]
    detail_rms: tuple[float, ...]
    closed: bool
    boundary: str | None
    exact: bool
    scheme: str

    @property
    def levels(self) -> int:
        """Number of levels removed."""
        return len(self.details)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (exact values as strings)."""
        def conv(a: np.ndarray) -> Any:
            return [[str(v) for v in row] for row in a.tolist()] if self.exact else a.tolist()
        return {"kind": "decomposition", "scheme": self.scheme, "closed": self.closed,
                "boundary": self.boundary, "exact": self.exact, "sizes": list(self.sizes),
                "conditions": list(self.conditions), "detail_rms": list(self.detail_rms),
                "coarse": conv(self.coarse), "details": [conv(d) for d in self.details]}

    def __repr__(self) -> str:
        sizes = " -> ".join(str(s) for s in self.sizes)
        return (f"Decomposition({self.scheme}, {sizes}, "
                f"{'closed' if self.closed else 'open/' + str(self.boundary)}, "
                f"exact={self.exact}, detail_rms={[float(f'{x:.3g}') for x in self.detail_rms]}, "
                f"condition={max(self.conditions):.3g})")

    def __str__(self) -> str:
        lines = [f"decomposition with {self.scheme}: "
                 + " -> ".join(str(s) for s in self.sizes) + " points, "
                 + ("closed" if self.closed else f"open (boundary {self.boundary})")
                 + (", rational arithmetic" if self.exact else "")]
        for k, (n, c, r) in enumerate(zip(self.sizes[1:], self.conditions, self.detail_rms,
                                          strict=True)):
            lines.append(f"  level {k + 1}: {self.sizes[k]} -> {n} points, detail RMS {r:.6g}, "
                         f"condition {c:.3g}")
        return "\n".join(lines)


def _find_plan(mask: Mask, fine: int, levels: int, closed: bool, boundary: str | None
               ) -> RefinementPlan:
    """The plan of the ``levels``-level refinement that produces ``fine`` points."""
    m = mask.arity
    if closed:
        if fine % m**levels or fine // m**levels < 2:
            raise FitDataError(f"a closed polygon of {fine} points is not a {levels}-level "
                               f"refinement by this {m}-ary scheme (need a multiple of "
                               f"{m**levels} and at least {2 * m**levels} points)")
        return make_plan(mask, fine // m**levels, levels, closed=True)
    guess = fine // m**levels
    reach = 2 * (mask.stop - mask.start) + 2
    tried = {}
    for n in range(max(2, guess - reach), guess + reach):
        try:
            plan = make_plan(mask, n, levels, closed=False, boundary=str(boundary))
        except SubdivError:  # too short for this scheme and mode: try the next n
            continue
        tried[n] = plan.output_size
        if plan.output_size == fine:
            return plan
    near = ", ".join(str(v) for v in sorted(set(tried.values())))
    raise FitDataError(f"an open polygon of {fine} points is not the {levels}-level refinement "
                       f"of any polygon with boundary {boundary!r}; possible sizes near it: "
                       f"{near or 'none'}")


def _step_matrix(mask: Mask, plan: RefinementPlan, k: int) -> sp.csr_matrix:
    """Level k -> k + 1 of the plan as a float matrix (the construction of subdiv.matrix)."""
    n = plan.sizes[k]
    if plan.closed:
        return subdivision_matrix(mask, n, closed=True, levels=1)
    level = plan.levels[k]
    ghost = _ghost_matrix(n, level, GHOST_MODE_CODES[plan.boundary])
    step = _open_level(mask, mask.to_numpy(), level.in_first - level.ghost_left,
                       ghost.shape[0], level)
    return (step @ ghost).tocsr()


def _exact_rows(mask: Mask, plan: RefinementPlan, k: int) -> list[dict[int, Fraction]]:
    """Rows of the level-k step in Fractions (ghost rules written out, as subdiv.plan)."""
    m = mask.arity
    coeffs = mask.to_fractions()
    n = plan.sizes[k]
    if plan.closed:
        in_first, out_first, count = 0, 0, n * m
    else:
        level = plan.levels[k]
        in_first, out_first, count = level.in_first, level.out_first, level.out_count
    rows = []
    for i in range(out_first, out_first + count):
        row: dict[int, Fraction] = {}
        for offset, c in enumerate(coeffs):
            e = mask.start + offset
            if c == 0 or (i - e) % m:
                continue
            j = (i - e) // m - in_first
            terms = [(j % n, 1)] if plan.closed else ghost_rule(j, n, plan.boundary)
            for col, w in terms:
                row[col] = row.get(col, 0) + w * c
        rows.append({col: v for col, v in row.items() if v != 0})
    return rows


def _gram_exact(rows: list[dict[int, Fraction]], n: int) -> list[dict[int, Fraction]]:
    gram: list[dict[int, Fraction]] = [{} for _ in range(n)]
    for row in rows:
        for a, va in row.items():
            for b, vb in row.items():
                gram[a][b] = gram[a].get(b, 0) + va * vb
    return gram


def _transpose_apply(rows: list[dict[int, Fraction]], n: int, f: list[list[Fraction]]
                     ) -> list[list[Fraction]]:
    d = len(f[0])
    out: list[list[Any]] = [[0] * d for _ in range(n)]
    for row, fr in zip(rows, f, strict=True):
        for c, v in row.items():
            out[c] = [o + v * x for o, x in zip(out[c], fr, strict=True)]
    return out


def _condition(gram: sp.spmatrix) -> float:
    dense = gram.toarray() if gram.shape[0] <= 3000 else None
    if dense is not None:
        eig = np.linalg.eigvalsh(dense)
        return math.inf if eig[0] <= 0 else float(eig[-1] / eig[0])
    lo = spla.eigsh(gram, k=1, sigma=0, which="LM", return_eigenvectors=False)[0]
    hi = spla.eigsh(gram, k=1, which="LA", return_eigenvectors=False)[0]
    return math.inf if lo <= 0 else float(hi / lo)


def decompose(
    scheme: Scheme | Mask | str,
    fine: Any,
    levels: int = 1,
    closed: bool = True,
    boundary: str = "reflect",
    exact: bool | None = None,
) -> Decomposition:
    """Coarse polygon plus details of ``fine``, ``levels`` levels down.

    Parameters
    ----------
    scheme : Scheme, Mask or str
        A bound scheme.
    fine : array_like, shape (N, d)
        The fine polygon (Fractions/sympy Rationals select exact arithmetic).
    levels : int
        Levels to remove (>= 1).
    closed : bool
    boundary : {"reflect", "linear"}
        Open polygons: the ghost rule the refinement used.
    exact : bool, optional
        Force or forbid rational arithmetic (default: exact for exact input).

    Returns
    -------
    Decomposition

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> fine = [[F(k * k)] for k in range(8)]
    >>> dec = decompose("b-spline", fine)
    >>> dec.exact, reconstruct("b-spline", dec).tolist() == fine
    (True, True)
    """
    mask = resolve_mask(scheme)
    mode = check_boundary(closed, boundary)
    if isinstance(levels, bool) or not isinstance(levels, int | np.integer) or levels < 1:
        raise FitError(f"levels must be an integer >= 1, got {levels!r}")
    if levels > 64:
        raise FitError(f"levels must be at most 64, got {levels}")
    want_exact = is_exact_input(fine) if exact is None else bool(exact)
    label = scheme_label(scheme)
    current: Any = exact_data(fine, "fine") if want_exact else float_data(fine, "fine")
    if want_exact and len(current) > EXACT_MAX_POINTS:
        raise FitError(f"exact decomposition is limited to {EXACT_MAX_POINTS} points, got "
                       f"{len(current)}; pass float data (or exact=False)")
    plan = _find_plan(mask, len(current), int(levels), bool(closed), mode)
    conds, details, detail_rms = [], [], []
    for k in reversed(range(int(levels))):
        n, big = plan.sizes[k], plan.sizes[k + 1]
        S = _step_matrix(mask, plan, k)
        gram = (S.T @ S).tocsc()
        cond = _condition(gram)
        if not cond <= MAX_DECOMPOSE_CONDITION:
            raise IllConditionedError(
                f"S^T S is {'singular' if cond == math.inf else 'ill-conditioned'} (condition "
                f"number {cond:.3g}) at {big} -> {n} points: this scheme has no stable "
                "least-squares reverse here", cond)
        if want_exact:
            rows = _exact_rows(mask, plan, k)
            coarse = solve_exact(_gram_exact(rows, n), _transpose_apply(rows, n, current))
            back = apply_rows(rows, coarse)
            det = [[a - b for a, b in zip(fr, br, strict=True)]
                   for fr, br in zip(current, back, strict=True)]
            details.append(as_object_array(det))
            detail_rms.append(rms(np.array(det, dtype=float)))
        else:
            coarse = spla.splu(gram).solve(np.asarray(S.T @ current))
            det_f = current - S @ coarse
            details.append(det_f)
            detail_rms.append(rms(det_f))
        conds.append(cond)
        current = coarse
    sizes = tuple(reversed(plan.sizes))
    coarse_arr = as_object_array(current) if want_exact else np.asarray(current)
    return Decomposition(coarse_arr, tuple(details), sizes, tuple(conds),
                         tuple(detail_rms), bool(closed), mode, want_exact, label)


def reconstruct(scheme: Scheme | Mask | str, decomposition: Decomposition) -> np.ndarray:
    """The fine polygon ``S c + d``, level by level (exactly for an exact decomposition).

    Examples
    --------
    >>> fine = np.arange(16.0).reshape(8, 2) ** 2
    >>> bool(np.allclose(reconstruct("chaikin", decompose("chaikin", fine)), fine))
    True
    """
    if not isinstance(decomposition, Decomposition):
        raise FitError("reconstruct needs the Decomposition that decompose returned")
    mask = resolve_mask(scheme)
    dec = decomposition
    plan = make_plan(mask, dec.sizes[-1], dec.levels, closed=dec.closed,
                     boundary=dec.boundary or "reflect")
    if tuple(reversed(plan.sizes)) != dec.sizes:
        raise FitError("the decomposition does not belong to this scheme (sizes "
                       f"{dec.sizes} vs {tuple(reversed(plan.sizes))})")
    current: Any = dec.coarse
    for k in range(dec.levels):
        det = dec.details[dec.levels - 1 - k]
        if dec.exact:
            up = apply_rows(_exact_rows(mask, plan, k), current.tolist())
            current = as_object_array([[a + b for a, b in zip(u, dr, strict=True)]
                                       for u, dr in zip(up, det.tolist(), strict=True)])
        else:
            current = _step_matrix(mask, plan, k) @ np.asarray(current, dtype=float) + det
    return current
