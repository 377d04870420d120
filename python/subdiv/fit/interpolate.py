r"""Interpolation: control points whose limit curve passes through the data.

With the exact limit position stencil ``w`` of the scheme
(:func:`subdiv.analysis.limit.limit_stencil`), the limit curve of control points ``P`` at
control point ``j`` is ``sum_o w_o P_{j+o}``. Interpolation solves ``W P = Q``:

* closed data: ``W`` is circulant, diagonalised by the DFT, with eigenvalues
  ``w(e^{2 pi i k / n}) = sum_o w_o e^{2 pi i o k / n}`` (the stencil's symbol at the n-th
  roots of unity). The solve is one real FFT per coordinate, O(n log n). The condition
  number is ``max |w| / min |w|`` over those roots; where the symbol vanishes on the unit
  circle the system is singular for the n that hit the zero and ill-conditioned near it;
* open data: ``W`` is banded, with the boundary mode's ghost points folded into the first
  and last rows (see :mod:`subdiv.fit._common`); a sparse LU (``scipy.sparse.linalg.splu``)
  solves it, and the 1-norm condition number is estimated with
  ``scipy.sparse.linalg.onenormest``;
* interpolatory schemes: the stencil is computed, found to be the identity, and the control
  points are the data;
* exact data (Fractions or sympy Rationals, or ``exact=True``) with a rational scheme:
  sparse Gaussian elimination over the rationals (n <= 2000), and the residual is checked to
  be exactly zero.

Examples
--------
>>> import numpy as np
>>> from subdiv.core.catalog import scheme
>>> t = np.linspace(0, 2 * np.pi, 8, endpoint=False)
>>> circle = np.c_[np.cos(t), np.sin(t)]
>>> fit = interpolate(scheme("b-spline", degree=3), circle)
>>> fit.method, fit.residual_rms < 1e-14
('fft', True)
>>> from subdiv.analysis.limit import limit_points
>>> bool(np.allclose(limit_points("b-spline", fit.control).points, circle))
True
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
import scipy.fft
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from subdiv.core.mask import Mask
from subdiv.core.scheme import Scheme

from ._common import (
    EXACT_MAX_POINTS,
    apply_rows,
    as_object_array,
    check_boundary,
    exact_data,
    float_data,
    is_exact_input,
    position_stencil,
    resolve_mask,
    rms,
    scheme_label,
    solve_exact,
    stencil_matrix,
    stencil_rows,
)
from .errors import FitError, IllConditionedError, TooFewPointsError

__all__ = ["DEFAULT_MAX_CONDITION", "InterpolationResult", "interpolate", "symbol_minimum"]

DEFAULT_MAX_CONDITION = 1e10
"""Largest condition number ``method="solve"`` accepts (about 6 of 16 digits survive)."""

SYMBOL_SAMPLES = 8192
"""Points of the unit circle at which :func:`symbol_minimum` samples the stencil symbol."""


@dataclass(frozen=True, eq=False)
class InterpolationResult:
    """Control points of an interpolating limit curve, and how they were found.

    Attributes
    ----------
    control : numpy.ndarray, shape (n, d)
        The control points (float64, or an object array of Fractions when exact).
    scheme : str
        The scheme's label.
    closed : bool
        Periodic data.
    boundary : str or None
        Ghost rule for open data (None when closed).
    method : str
        ``"identity"`` (interpolatory scheme), ``"fft"``, ``"banded"``, ``"exact"`` or
        ``"lstsq"`` (the least-squares fallback of an ill-conditioned system).
    condition : float
        Condition number of the interpolation matrix (closed: exact from the symbol, 2-norm;
        open: a 1-norm estimate; ``inf`` when singular).
    min_symbol : float or None
        Minimum of ``|w(z)|`` on the unit circle (closed data; sampled at 8192 points and at
        the n-th roots of unity, where it is the smallest eigenvalue), 0 when singular.
    residual_rms : float
        RMS distance between the limit points of ``control`` and the data (recomputed from
        the result, in floating point; exactly 0.0 for an exact solve that checked zero).
    exact : bool
        Rational arithmetic throughout.
    interpolatory : bool
        The limit stencil is the identity.
    stencil : tuple
        ``(offsets, weights)`` of the limit position stencil (weights as text).
    dropped_modes : int
        Fourier modes (closed) set to zero by ``method="lstsq"``; 0 otherwise.
    """

    control: np.ndarray = field(repr=False)
    scheme: str
    closed: bool
    boundary: str | None
    method: str
    condition: float
    min_symbol: float | None
    residual_rms: float
    exact: bool
    interpolatory: bool
    stencil: tuple[tuple[int, ...], tuple[str, ...]] = field(repr=False)
    dropped_modes: int = 0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (exact control points as strings "p/q")."""
        ctrl = [[str(v) for v in row] for row in self.control.tolist()] if self.exact else \
            self.control.tolist()
        return {
            "kind": "interpolation", "scheme": self.scheme, "closed": self.closed,
            "boundary": self.boundary, "method": self.method,
            "condition": _json_float(self.condition), "min_symbol": self.min_symbol,
            "residual_rms": self.residual_rms, "exact": self.exact,
            "interpolatory": self.interpolatory,
            "stencil": {"offsets": list(self.stencil[0]), "weights": list(self.stencil[1])},
            "dropped_modes": self.dropped_modes, "n": int(self.control.shape[0]),
            "control": ctrl,
        }

    def __repr__(self) -> str:
        n, d = self.control.shape
        where = "closed" if self.closed else f"open/{self.boundary}"
        return (f"InterpolationResult({self.scheme}, n={n}, d={d}, {where}, "
                f"method={self.method}, residual_rms={self.residual_rms:.3g}, "
                f"condition={self.condition:.3g})")

    def __str__(self) -> str:
        n, d = self.control.shape
        offs, ws = self.stencil
        terms = ", ".join(f"{o:+d}: {w}" for o, w in zip(offs, ws, strict=True))
        lines = [
            f"interpolation with {self.scheme}: {n} points in {d}-D, "
            + ("closed" if self.closed else f"open (boundary {self.boundary})"),
            f"  limit stencil      {{{terms}}}"
            + ("  (identity: interpolatory scheme)" if self.interpolatory else ""),
            f"  method             {self.method}" + (" (rational arithmetic)" if self.exact
                                                    else ""),
            f"  condition number   {self.condition:.6g}",
        ]
        if self.min_symbol is not None:
            lines.append(f"  min |symbol|       {self.min_symbol:.6g} on the unit circle")
        if self.dropped_modes:
            lines.append(f"  dropped modes      {self.dropped_modes} (least-squares fallback)")
        lines.append(f"  residual RMS       {self.residual_rms:.3g}")
        return "\n".join(lines)


def _json_float(x: float) -> float | str:
    return x if math.isfinite(x) else "inf"


def symbol_minimum(offsets: Any, weights: Any, n: int | None = None) -> float:
    """Minimum of ``|sum_o w_o z^o|`` on the unit circle (sampled; plus the n-th roots).

    Examples
    --------
    >>> round(symbol_minimum([-1, 0, 1], [1 / 6, 2 / 3, 1 / 6]), 12)  # B-spline: 1/3 at -1
    0.333333333333
    """
    return _symbol_minimum(tuple(int(o) for o in offsets), tuple(float(x) for x in weights),
                           n)


@functools.lru_cache(maxsize=256)
def _symbol_minimum(offsets: tuple[int, ...], weights: tuple[float, ...], n: int | None
                    ) -> float:
    theta = np.linspace(0.0, 2 * np.pi, SYMBOL_SAMPLES, endpoint=False)
    if n is not None:
        theta = np.concatenate([theta, 2 * np.pi * np.arange(n) / n])
    values = np.exp(1j * np.outer(theta, np.asarray(offsets, dtype=float))) @ np.asarray(weights)
    return float(np.min(np.abs(values)))


def _circulant_eigenvalues(offsets: Any, weights: Any, n: int) -> np.ndarray:
    """Eigenvalues ``sum_o w_o e^{2 pi i o k / n}`` for modes k = 0 .. n//2 (the rfft half)
    of the circulant stencil matrix: the real FFT of its first column."""
    column = np.zeros(n)
    for o, w in zip(offsets, weights, strict=True):
        column[(-o) % n] += float(w)
    return scipy.fft.rfft(column)


def _min_points(offsets: tuple[int, ...], closed: bool) -> int:
    if closed:
        return max(3, max(offsets) - min(offsets) + 1)
    return max(2, max(abs(o) for o in offsets) + 1)


def interpolate(
    scheme: Scheme | Mask | str,
    data: Any,
    closed: bool = True,
    boundary: str = "reflect",
    method: str = "solve",
    exact: bool | None = None,
    max_condition: float = DEFAULT_MAX_CONDITION,
) -> InterpolationResult:
    """Control points whose limit curve passes through ``data`` at the control points.

    Parameters
    ----------
    scheme : Scheme, Mask or str
        A bound scheme with a continuous limit.
    data : array_like, shape (n, d)
        Points ``q_0 .. q_{n-1}``; Fractions/sympy Rationals select exact arithmetic.
    closed : bool
        Periodic data (the curve closes up).
    boundary : {"reflect", "linear"}
        Ghost rule at the ends of open data.
    method : {"solve", "lstsq"}
        ``"solve"`` refuses a system whose condition number exceeds ``max_condition``
        (:class:`IllConditionedError`, with the number); ``"lstsq"`` returns the
        minimum-norm least-squares solution instead (closed: the Fourier modes with
        ``|eigenvalue| < max|eigenvalue| / max_condition`` are dropped; open: LSQR).
    exact : bool, optional
        Force (True) or forbid (False) rational arithmetic; by default exact when the data
        holds Fractions or sympy Rationals. Needs a rational scheme and n <= 2000.
    max_condition : float
        Threshold of ``"solve"`` (default 1e10).

    Returns
    -------
    InterpolationResult

    Raises
    ------
    TooFewPointsError, FitDataError, IllConditionedError, FitError

    Examples
    --------
    >>> from fractions import Fraction as F
    >>> data = [[F(0), F(0)], [F(1), F(0)], [F(1), F(1)], [F(0), F(1)]]
    >>> fit = interpolate("b-spline", data)
    >>> [str(v) for v in fit.control[0]], fit.residual_rms
    (['-1/4', '-1/4'], 0.0)
    """
    mask = resolve_mask(scheme)
    label = scheme_label(scheme)
    mode = check_boundary(closed, boundary)
    if method not in ("solve", "lstsq"):
        raise FitError(f"method must be 'solve' or 'lstsq', got {method!r}")
    if not (isinstance(max_condition, int | float) and max_condition > 1):
        raise FitError(f"max_condition must be a number > 1, got {max_condition!r}")
    offsets, weights, rational = position_stencil(mask)
    stencil_text = (offsets, tuple(str(w) for w in weights))
    want_exact = is_exact_input(data) if exact is None else bool(exact)
    if want_exact and not rational:
        raise FitError(f"exact interpolation needs a rational scheme; {label} has the "
                       "irrational limit stencil " + ", ".join(stencil_text[1]))
    rows_q = exact_data(data) if want_exact else None
    arr = None if want_exact else float_data(data)
    n = len(rows_q) if rows_q is not None else arr.shape[0]  # type: ignore[union-attr]
    need = _min_points(offsets, bool(closed))
    if n < need:
        raise TooFewPointsError(
            f"{'closed' if closed else 'open'} interpolation with {label} needs at least "
            f"{need} data points (limit stencil offsets {min(offsets)}..{max(offsets)}), "
            f"got {n}")
    if want_exact and n > EXACT_MAX_POINTS:
        raise FitError(f"exact interpolation is limited to {EXACT_MAX_POINTS} points, got {n};"
                       " pass float data (or exact=False)")
    interpolatory = offsets == (0,) and weights[0] == 1
    # the open matrix also checks that the ghost points exist (reflect: g <= n - 1)
    matrix = None if closed else stencil_matrix(offsets, weights, n, False, mode)
    common = {"scheme": label, "closed": bool(closed), "boundary": mode,
              "interpolatory": interpolatory, "stencil": stencil_text}
    if interpolatory:
        control = as_object_array(rows_q) if rows_q is not None else arr.copy()  # type: ignore
        return InterpolationResult(control, method="identity", condition=1.0,
                                   min_symbol=1.0 if closed else None, residual_rms=0.0,
                                   exact=want_exact, **common)
    min_sym = symbol_minimum(offsets, weights) if closed else None
    if rows_q is not None:
        rows = stencil_rows(offsets, weights, n, bool(closed), mode)
        return _exact(rows, matrix, rows_q, offsets, weights, n, min_sym, common)
    assert arr is not None
    if closed:
        return _closed(arr, offsets, weights, method, max_condition, min_sym, common)
    assert matrix is not None
    return _open(arr, matrix, method, max_condition, common)


def _exact(rows: list[dict[int, Any]], matrix: sp.csr_matrix | None, rows_q: list[list[Fraction]],
           offsets: Any, weights: Any, n: int, min_sym: float | None, common: dict[str, Any]
           ) -> InterpolationResult:
    cond = _closed_condition(offsets, weights, n) if matrix is None else \
        _open_condition(matrix)[0]
    solution = solve_exact(rows, rows_q)
    back = apply_rows(rows, solution)
    if back != rows_q:  # cannot happen for a correct elimination; checked, not assumed
        raise FitError("internal error: the exact solution does not reproduce the data")
    return InterpolationResult(as_object_array(solution), method="exact", condition=cond,
                               min_symbol=min_sym, residual_rms=0.0, exact=True, **common)


def _closed_condition(offsets: Any, weights: Any, n: int) -> float:
    mag = np.abs(_circulant_eigenvalues(offsets, weights, n))
    return math.inf if mag.min() == 0 else float(mag.max() / mag.min())


def _closed(arr: np.ndarray, offsets: Any, weights: Any, method: str, max_condition: float,
            min_sym: float | None, common: dict[str, Any]) -> InterpolationResult:
    n = arr.shape[0]
    lam = _circulant_eigenvalues(offsets, weights, n)
    mag = np.abs(lam)
    cond = math.inf if mag.min() == 0 else float(mag.max() / mag.min())
    min_sym = min(float(min_sym), float(mag.min())) if min_sym is not None else None
    keep = mag >= mag.max() / max_condition
    dropped = 0
    if not keep.all():
        if method == "solve":
            state = "singular" if cond == math.inf else "ill-conditioned"
            raise IllConditionedError(
                f"the closed interpolation system is {state} (condition number {cond:.3g}, "
                f"min |symbol| on the unit circle {min_sym:.3g}) for n = {n}; use another n, "
                "or method='lstsq' (--lstsq) for the least-squares solution", cond)
        # rfft mode k > 0 (and k < n/2) stands for two complex modes
        dropped = int(sum(1 if k == 0 or 2 * k == n else 2 for k in np.flatnonzero(~keep)))
    # coordinates as contiguous rows, so each FFT runs over contiguous memory
    spectrum = scipy.fft.rfft(np.ascontiguousarray(arr.T), axis=1, workers=-1)
    inv = np.zeros_like(lam)
    inv[keep] = 1.0 / lam[keep]
    spectrum *= inv
    control = scipy.fft.irfft(spectrum, n=n, axis=1, workers=-1).T
    residual = _apply_circulant(control, offsets, weights) - arr
    return InterpolationResult(control, method="fft" if dropped == 0 else "lstsq",
                               condition=cond, min_symbol=min_sym, residual_rms=rms(residual),
                               exact=False, dropped_modes=dropped, **common)


def _apply_circulant(points: np.ndarray, offsets: Any, weights: Any) -> np.ndarray:
    """``out_j = sum_o w_o P_{(j + o) mod n}`` with slices (no rolled copies)."""
    n = points.shape[0]
    out = np.zeros_like(points)
    for o, w in zip(offsets, weights, strict=True):
        k = o % n
        out[: n - k] += float(w) * points[k:]
        if k:
            out[n - k:] += float(w) * points[:k]
    return out


def _open_condition(matrix: sp.spmatrix) -> tuple[float, Any]:
    """(1-norm condition estimate, LU factor or None when singular)."""
    csc = sp.csc_matrix(matrix)
    try:
        lu = spla.splu(csc)
    except RuntimeError:  # "Factor is exactly singular"
        return math.inf, None
    n = csc.shape[0]
    if n <= 4:
        inv_norm = float(np.abs(lu.solve(np.eye(n))).sum(axis=0).max())
    else:
        inv = spla.LinearOperator((n, n), matvec=lu.solve, rmatvec=lambda b: lu.solve(b, "T"),
                                  dtype=float)
        inv_norm = float(spla.onenormest(inv))
    norm = float(abs(csc).sum(axis=0).max())
    cond = norm * inv_norm
    return (cond if math.isfinite(cond) else math.inf), lu


def _open(arr: np.ndarray, matrix: sp.csr_matrix, method: str, max_condition: float,
          common: dict[str, Any]) -> InterpolationResult:
    n = arr.shape[0]
    cond, lu = _open_condition(matrix)
    if cond > max_condition or lu is None:
        if method == "solve":
            state = "singular" if lu is None else "ill-conditioned"
            raise IllConditionedError(
                f"the open interpolation system is {state} (condition number {cond:.3g}) "
                f"for n = {n}; use method='lstsq' (--lstsq) for the least-squares solution", cond)
        control = np.column_stack([
            spla.lsqr(matrix, arr[:, k], atol=1e-14, btol=1e-14, iter_lim=20 * n)[0]
            for k in range(arr.shape[1])])
        used = "lstsq"
    else:
        control = lu.solve(arr)
        used = "banded"
    residual = matrix @ control - arr
    return InterpolationResult(control, method=used, condition=cond, min_symbol=None,
                               residual_rms=rms(residual), exact=False, **common)
