"""Shared pieces of :mod:`subdiv.fit`: scheme and data checks, ghost rules, an exact solver.

Open polygons. A fit of an open polygon uses the limit curve of the polygon extended once,
at both ends, by the boundary mode's ghost points (:mod:`subdiv.plan`):
``"reflect"`` puts ghost ``g`` at ``2 P_0 - P_g``, ``"linear"`` at ``P_0 - g (P_1 - P_0)``
(and the same at the other end). This is the operator of
:func:`subdiv.analysis.limit.limit_points` with ``closed=False``, so an interpolant's limit
points are the data by that function. For symmetric primal schemes (grid shift 0) with
``"reflect"`` it is also the limit of :func:`subdiv.refine`, which re-reflects at every level.

Examples
--------
>>> ghost_rule(-2, 5, "reflect")
[(0, 2), (2, -1)]
>>> ghost_rule(6, 5, "linear")
[(4, 3), (3, -2)]
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import numpy as np
import scipy.sparse as sp
import sympy

from subdiv.analysis.limit import limit_stencil
from subdiv.core.convergence import warn_if_not_convergent
from subdiv.core.convert import as_mask, as_scheme
from subdiv.core.mask import Mask
from subdiv.core.scheme import Scheme

from .errors import FitDataError, FitError, IllConditionedError, TooFewPointsError

__all__ = [
    "EXACT_MAX_POINTS",
    "FIT_BOUNDARIES",
    "check_boundary",
    "exact_data",
    "float_data",
    "ghost_matrix",
    "ghost_rule",
    "scheme_label",
    "solve_exact",
]

FIT_BOUNDARIES = ("reflect", "linear")
"""Boundary modes a fit of an open polygon accepts (``"interior"`` invents no ghost points,
so the curve would not reach the end data)."""

EXACT_MAX_POINTS = 2000
"""Most points an exact (rational) solve accepts; exact work grows quickly with n."""


def resolve_mask(scheme: Scheme | Mask | str) -> Mask:
    """The bound mask of a scheme, mask or catalogue name.

    Warns (:class:`~subdiv.core.errors.SubdivWarning`) when the scheme is certified not to
    converge (:mod:`subdiv.core.convergence`); the fit then refuses it, since its limit
    stencils need a certified continuous limit, which also settles an uncertain verdict.
    """
    mask = as_mask(scheme)
    label = scheme_label(scheme) if isinstance(scheme, Scheme | str) else None
    warn_if_not_convergent(mask, label, stacklevel=3, divergent_only=True)
    return mask


def scheme_label(scheme: Scheme | Mask | str) -> str:
    """A short name for reports: the scheme label, the catalogue name or the mask text."""
    if isinstance(scheme, Scheme | str):
        return as_scheme(scheme).label
    return str(scheme)


def check_boundary(closed: Any, boundary: Any) -> str | None:
    """Validate ``closed`` and ``boundary``; the boundary mode for open data, None if closed."""
    if not isinstance(closed, bool | np.bool_):
        raise FitError(f"closed must be True or False, got {closed!r}")
    if closed:
        return None
    if boundary not in FIT_BOUNDARIES:
        raise FitError(f"boundary must be one of {', '.join(FIT_BOUNDARIES)} for an open fit "
                       f"(--boundary), got {boundary!r}")
    return str(boundary)


def _shape_error(arr_shape: tuple[int, ...], what: str) -> FitDataError:
    hint = " (for scalar data use data[:, None])" if len(arr_shape) == 1 else ""
    return FitDataError(f"{what} must be an (n, d) array of points, got shape {arr_shape}{hint}")


def float_data(data: Any, what: str = "data") -> np.ndarray:
    """``data`` as a finite float64 (n, d) array, or :class:`FitDataError`."""
    try:
        arr = np.asarray(data, dtype=np.float64)  # no copy: fits never write into it
    except (TypeError, ValueError) as err:
        raise FitDataError(f"{what} must be a numeric (n, d) array: {err}") from None
    if arr.ndim != 2 or arr.shape[0] < 1 or arr.shape[1] < 1:
        raise _shape_error(arr.shape, what)
    # one pass: the sum of finite values is finite unless it overflows, and then the
    # element-wise test below decides
    with np.errstate(over="ignore", invalid="ignore"):
        total = np.add.reduce(arr, axis=None)
    if np.isfinite(total):
        return arr
    bad = ~np.isfinite(arr)
    if bad.any():
        row = int(np.argwhere(bad)[0][0])
        raise FitDataError(f"{what} must be finite: row {row} is {arr[row].tolist()} "
                           "(remove or fill NaN/inf rows first)")
    return arr


def _to_fraction(value: Any) -> Fraction | None:
    if isinstance(value, bool | np.bool_):
        return None
    if isinstance(value, Fraction):
        return value
    if isinstance(value, int | np.integer):
        return Fraction(int(value))
    if isinstance(value, sympy.Rational):
        return Fraction(int(value.p), int(value.q))
    if isinstance(value, float | np.floating) and math.isfinite(value):
        return Fraction(float(value))  # the binary value itself, exactly
    return None


def is_exact_input(data: Any) -> bool:
    """True for data holding Fractions or sympy Rationals (and no floats)."""
    if isinstance(data, np.ndarray) and data.dtype.kind in "biufc":
        return False  # a numeric array cannot hold Fractions: no per-element scan
    arr = np.asarray(data, dtype=object)
    if arr.ndim != 2:
        return False
    flat = arr.ravel().tolist()
    has_rational = any(isinstance(v, Fraction | sympy.Rational) for v in flat)
    no_float = not any(isinstance(v, float | np.floating | sympy.Float) for v in flat)
    return has_rational and no_float


def exact_data(data: Any, what: str = "data") -> list[list[Fraction]]:
    """``data`` as rows of Fractions (ints, Fractions, sympy Rationals; floats exactly)."""
    arr = np.asarray(data, dtype=object)
    if arr.ndim != 2 or arr.shape[0] < 1 or arr.shape[1] < 1:
        raise _shape_error(arr.shape, what)
    rows = []
    for i, row in enumerate(arr.tolist()):
        out = []
        for v in row:
            f = _to_fraction(v)
            if f is None:
                raise FitDataError(f"{what} row {i} holds {v!r}: exact fitting needs integers, "
                                   "Fractions or sympy Rationals (finite)")
            out.append(f)
        rows.append(out)
    return rows


def as_object_array(rows: Sequence[Sequence[Fraction]]) -> np.ndarray:
    """Rows of Fractions as an (n, d) object array."""
    out = np.empty((len(rows), len(rows[0]) if rows else 0), dtype=object)
    for i, row in enumerate(rows):
        for j, v in enumerate(row):
            out[i, j] = v
    return out


def ghost_rule(e: int, n: int, boundary: str) -> list[tuple[int, int]]:
    """Extended point ``e`` of an open ``n``-gon as integer combination of real points.

    Raises :class:`TooFewPointsError` when ``"reflect"`` would need a point the polygon does
    not have (ghost g needs g <= n - 1), or when n < 2.
    """
    if 0 <= e < n:
        return [(e, 1)]
    if n < 2:
        raise TooFewPointsError("an open fit needs at least 2 points")
    left = e < 0
    g = -e if left else e - (n - 1)
    end, inner = (0, 1) if left else (n - 1, n - 2)
    if boundary == "reflect":
        if g > n - 1:
            raise TooFewPointsError(
                f"boundary 'reflect' needs {g + 1} or more points for this scheme's support, "
                f"got {n} (add points, or use --boundary linear)")
        return [(end, 2), (end - g if not left else g, -1)]
    return [(end, 1 + g), (inner, -g)]


def ghost_matrix(n: int, first: int, last: int, boundary: str) -> sp.csr_matrix:
    """Sparse ``(last - first + 1, n)`` matrix taking the points to extended points
    ``first .. last`` (ghosts outside ``0 .. n-1``)."""
    size = last - first + 1
    lo, hi = max(0, -first), min(size, n - first)
    rows = [np.arange(lo, hi)]
    cols = [np.arange(lo, hi) + first]
    vals = [np.ones(hi - lo)]
    extra_r, extra_c, extra_v = [], [], []
    for r in list(range(lo)) + list(range(hi, size)):
        for c, w in ghost_rule(first + r, n, boundary):
            extra_r.append(r)
            extra_c.append(c)
            extra_v.append(float(w))
    rows.append(np.array(extra_r, dtype=np.int64))
    cols.append(np.array(extra_c, dtype=np.int64))
    vals.append(np.array(extra_v))
    return sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(size, n))


@functools.lru_cache(maxsize=128)
def position_stencil(mask: Mask) -> tuple[tuple[int, ...], tuple[Any, ...], bool]:
    """Offsets, weights (Fractions when rational, else floats) of the limit position
    stencil, and whether the weights are exact (memoised: the exact stencil and the
    smoothness check behind it cost milliseconds)."""
    st = limit_stencil(mask, 0)
    if all(isinstance(w, sympy.Rational) for w in st.weights):
        return st.offsets, tuple(Fraction(int(w.p), int(w.q)) for w in st.weights), True
    return st.offsets, tuple(float(w) for w in st.weights), False


def stencil_rows(offsets: Sequence[int], weights: Sequence[Any], n: int, closed: bool,
                 boundary: str | None) -> list[dict[int, Any]]:
    """Row j: the stencil at point j as {column: weight}, ghosts folded in (any number type)."""
    rows: list[dict[int, Any]] = []
    for j in range(n):
        row: dict[int, Any] = {}
        for o, w in zip(offsets, weights, strict=True):
            terms = [((j + o) % n, 1)] if closed else ghost_rule(j + o, n, str(boundary))
            for c, k in terms:
                row[c] = row.get(c, 0) + k * w
        rows.append({c: v for c, v in row.items() if v != 0})
    return rows


def solve_exact(rows: list[dict[int, Fraction]], rhs: list[list[Fraction]]
                ) -> list[list[Fraction]]:
    """Solve the square sparse system ``rows @ X = rhs`` exactly (Gaussian elimination over
    the rationals, pivoting on the shortest row to limit fill-in).

    Raises :class:`IllConditionedError` (condition ``inf``) for a singular system.

    Examples
    --------
    >>> solve_exact([{0: Fraction(2), 1: Fraction(1)}, {0: Fraction(1), 1: Fraction(3)}],
    ...             [[Fraction(3)], [Fraction(4)]])
    [[Fraction(1, 1)], [Fraction(1, 1)]]
    """
    n = len(rows)
    work = [dict(r) for r in rows]
    b = [list(r) for r in rhs]
    by_col: dict[int, set[int]] = {}
    for i, r in enumerate(work):
        for c in r:
            by_col.setdefault(c, set()).add(i)
    unused = set(range(n))
    order: list[tuple[int, int]] = []
    for col in range(n):
        cands = [i for i in by_col.get(col, ()) if i in unused]
        if not cands:
            raise IllConditionedError(
                f"the system is singular (column {col} has no pivot in exact arithmetic)",
                math.inf)
        p = min(cands, key=lambda i: (len(work[i]), i))
        unused.discard(p)
        prow, pb = work[p], b[p]
        pivot = prow[col]
        for i in cands:
            if i == p:
                continue
            row = work[i]
            f = row[col] / pivot
            for c, v in prow.items():
                nv = row.get(c, 0) - f * v
                if nv == 0:
                    if c in row:
                        del row[c]
                        by_col[c].discard(i)
                else:
                    if c not in row:
                        by_col.setdefault(c, set()).add(i)
                    row[c] = nv
            b[i] = [x - f * y for x, y in zip(b[i], pb, strict=True)]
        order.append((col, p))
    x: list[list[Fraction]] = [[] for _ in range(n)]
    for col, p in reversed(order):
        prow = work[p]
        acc = list(b[p])
        for c, v in prow.items():
            if c != col:
                acc = [a - v * xc for a, xc in zip(acc, x[c], strict=True)]
        x[col] = [a / prow[col] for a in acc]
    return x


def apply_rows(rows: list[dict[int, Any]], points: Sequence[Sequence[Any]]) -> list[list[Any]]:
    """``rows @ points`` in the number type of the inputs (exact for Fractions)."""
    d = len(points[0])
    out = []
    for row in rows:
        acc: list[Any] = [0] * d
        for c, w in row.items():
            acc = [a + w * p for a, p in zip(acc, points[c], strict=True)]
        out.append(acc)
    return out


def stencil_matrix(offsets: Sequence[int], weights: Sequence[Any], n: int, closed: bool,
                   boundary: str | None) -> sp.csr_matrix:
    """The float ``(n, n)`` matrix of :func:`stencil_rows`, built without Python loops over n
    (only the few entries that reach a ghost point are expanded one by one)."""
    offs = np.asarray(offsets, dtype=np.int64)
    w = np.asarray([float(x) for x in weights])
    rows = np.repeat(np.arange(n), offs.size)
    cols = rows + np.tile(offs, n)
    vals = np.tile(w, n)
    if closed:
        return sp.csr_matrix((vals, (rows, cols % n)), shape=(n, n))
    ghost = (cols < 0) | (cols >= n)
    extra_r, extra_c, extra_v = [], [], []
    for r, c, v in zip(rows[ghost].tolist(), cols[ghost].tolist(), vals[ghost].tolist(),
                       strict=True):
        for col, k in ghost_rule(c, n, str(boundary)):
            extra_r.append(r)
            extra_c.append(col)
            extra_v.append(k * v)
    keep = ~ghost
    return sp.csr_matrix((np.concatenate([vals[keep], extra_v]),
                          (np.concatenate([rows[keep], extra_r]).astype(np.int64),
                           np.concatenate([cols[keep], extra_c]).astype(np.int64))),
                         shape=(n, n))


def rows_to_sparse(rows: list[dict[int, Any]], ncols: int) -> sp.csr_matrix:
    """Rows of {column: weight} as a float CSR matrix."""
    r = [i for i, row in enumerate(rows) for _ in row]
    c = [k for row in rows for k in row]
    v = [float(w) for row in rows for w in row.values()]
    return sp.csr_matrix((v, (r, c)), shape=(len(rows), ncols))


def rms(residual: np.ndarray) -> float:
    """Root mean square of the point distances (rows of ``residual``)."""
    return float(np.sqrt(np.mean(np.sum(np.asarray(residual, dtype=float) ** 2, axis=1))))
