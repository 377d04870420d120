r"""Exact limit positions, tangents and curvature; the basic limit function.

Limit stencils
--------------
Write ``phi`` for the basic limit function, ``phi(x) = sum_i a_i phi(m x - i)``, and
``psi(x) = phi(x + start/(m-1))`` (supported on ``[0, s/(m-1)]``, s = stop - start). The
vector ``v_n(x) = (psi^{(n)}(x + r))_{r=0..K-1}`` satisfies, for every digit e,

    v_n((x + e)/m) = m^n T_e v_n(x),   (T_e)_{r,j} = a_{start + e + m r - j},

with K = max(1, ceil(s/(m-1))). For a rational x in [0, 1) with m-adic digits
``d_1 .. d_k (c_1 .. c_l)^oo``, ``v_n(x') `` at the periodic tail is an eigenvector of
``T_{c_1} ... T_{c_l}`` for the eigenvalue ``m^{-n l}``, fixed by the moment conditions
``sum_r (-r)^p v_n(x)_r = n! [p = n]`` (p = 0..n; they follow from polynomial generation),
and ``v_n(x) = m^{nk} T_{d_1} ... T_{d_k} v_n(x')``. With the parameter line of
:mod:`subdiv.plan` (control point j at parameter j) the limit curve is
``F(s) = sum_j P_j phi(s + mu - j)``, so the **limit stencil** of order n at a control
point is ``phi^{(n)}(mu - j)``. For a primal scheme (mu = 0) this is the dominant left
eigenvector of the local subdivision matrix (the classical limit stencil), and its
n-th-derivative analogues. Rational masks give exact rational stencils (sympy); other
masks use floating point.

A derivative of order n needs alpha > n (:mod:`.regularity`); otherwise
:class:`LimitError` is raised.

Examples
--------
>>> from subdiv.core.catalog import scheme
>>> [str(w) for w in limit_stencil(scheme("b-spline", degree=3), 0).weights]
['1/6', '2/3', '1/6']
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
import sympy

from subdiv.analysis.errors import AnalysisError
from subdiv.core.convert import as_mask
from subdiv.core.display import DISPLAY_ROWS, Display, Table
from subdiv.core.mask import Mask
from subdiv.core.scheme import Scheme
from subdiv.refinement.stencil import StencilTable, refinement_table

__all__ = [
    "LimitError",
    "LimitEvaluation",
    "Stencil",
    "basic_limit_function",
    "limit_points",
    "limit_stencil",
    "limit_table",
    "project_to_limit",
]


class LimitError(AnalysisError):
    """A limit quantity that does not exist for this scheme (not smooth enough), or bad input."""


def _rational(mask: Mask) -> bool:
    return all(isinstance(c, sympy.Rational) for c in mask.coefficients)


def _matrices(mask: Mask, exact: bool) -> list[Any]:
    m = mask.arity
    s = mask.stop - mask.start
    size = max(1, math.ceil(s / (m - 1)))
    mats = []
    for e in range(m):
        rows = [[mask.coefficient(mask.start + e + m * r - j) for j in range(size)]
                for r in range(size)]
        mats.append(sympy.Matrix(rows) if exact else
                    np.array([[float(x) for x in row] for row in rows]))
    return mats


def _digits(x: Fraction, m: int) -> tuple[list[int], list[int]]:
    seen: dict[Fraction, int] = {}
    digits: list[int] = []
    while x not in seen:
        seen[x] = len(digits)
        y = x * m
        d = math.floor(y)
        digits.append(d)
        x = y - d
    start = seen[x]
    return digits[:start], digits[start:]


def _window(mask: Mask, x: Fraction, n: int, exact: bool) -> list[Any]:
    """``v_n(x)_r = psi^{(n)}(x + r)``, r = 0..K-1, for rational x in [0, 1)."""
    m = mask.arity
    mats = _matrices(mask, exact)
    size = mats[0].shape[0]
    pre, period = _digits(x, m)
    moments = [[(-r) ** p for r in range(size)] for p in range(n + 1)]
    target = [0] * n + [math.factorial(n)]
    if exact:
        prod = sympy.eye(size)
        for c in period:
            prod = prod * mats[c]
        lam = sympy.Rational(1, m ** (n * len(period)))
        basis = (prod - lam * sympy.eye(size)).nullspace()
        if not basis:
            raise LimitError(f"m^-{n * len(period)} is not an eigenvalue of the periodic "
                             f"product: the {n}-th derivative does not exist")
        B = sympy.Matrix.hstack(*basis)
        M = sympy.Matrix(moments) * B
        sol, params = M.gauss_jordan_solve(sympy.Matrix(target))
        sol = sol.subs({p: 0 for p in params})
        vec = B * sol
        for d in reversed(pre):
            vec = m**n * mats[d] * vec
        return list(vec)
    prod = np.eye(size)
    for c in period:
        prod = prod @ mats[c]
    lam = float(m) ** (-n * len(period))
    _, sv, vt = np.linalg.svd(prod - lam * np.eye(size))
    null = vt[sv <= 1e-9 * max(1.0, sv[0])].T
    if null.shape[1] == 0:
        raise LimitError(f"the {n}-th derivative does not exist at this point")
    coef, *_ = np.linalg.lstsq(np.array(moments, dtype=float) @ null,
                               np.array(target, dtype=float), rcond=None)
    vec = null @ coef
    for d in reversed(pre):
        vec = m**n * mats[d] @ vec
    return [float(v) for v in vec]


@dataclass(frozen=True)
class Stencil:
    """Limit stencil: ``F^{(n)}(j) = sum_i weights[i] P_{j + offsets[i]}``."""

    order: int
    offsets: tuple[int, ...]
    weights: tuple[Any, ...]

    def as_float(self) -> np.ndarray:
        """Weights as floats."""
        return np.array([float(w) for w in self.weights])


def _check_smooth(mask: Mask, n: int) -> None:
    from subdiv.analysis.regularity import hoelder_regularity

    reg = hoelder_regularity(mask)
    if reg.alpha is None or reg.upper <= n:
        got = "no continuous limit" if reg.alpha is None or reg.upper <= 0 else \
            f"alpha = {reg.alpha:.6g}"
        what = ["position", "tangent", "curvature"][n] if n < 3 else f"derivative {n}"
        raise LimitError(f"the {what} needs a C^{n} limit (alpha > {n}); this scheme has {got}")


def limit_stencil(scheme: Scheme | Mask | str, order: int = 0, check: bool = True) -> Stencil:
    """The stencil giving the n-th derivative of the limit curve at a control point.

    Derivatives are with respect to the parameter line on which consecutive control points
    are one unit apart.

    Parameters
    ----------
    scheme : Scheme, Mask or str
        A bound scheme.
    order : int
        0 (position), 1 (tangent), 2 (second derivative), ...
    check : bool
        Verify alpha > order first (:class:`LimitError` otherwise).

    Examples
    --------
    >>> from subdiv.core.catalog import scheme
    >>> st = limit_stencil(scheme("four-point", w="1/16"), 1)
    >>> st.offsets, [str(w) for w in st.weights]
    ((2, 1, -1, -2), ['-1/12', '2/3', '-2/3', '1/12'])
    """
    mask = as_mask(scheme)
    if order < 0:
        raise LimitError(f"the derivative order must be >= 0, got {order}")
    if check:
        _check_smooth(mask, order)
    m = mask.arity
    mu = mask.grid_shift()
    sigma = sympy.Rational(mask.start, m - 1)
    u = mu - sigma
    if not isinstance(u, sympy.Rational):
        if order > 0:
            raise LimitError("derivative stencils need a rational grid shift; this mask's "
                             f"shift is {mu}")
        return _float_position_stencil(mask, float(u))
    r0 = math.floor(u)
    x = Fraction(int((u - r0).p), int((u - r0).q))
    exact = _rational(mask)
    vec = _window(mask, x, order, exact)
    offsets, weights = [], []
    for r, w in enumerate(vec):
        if w != 0:
            offsets.append(int(r0) - r)
            weights.append(w)
    return Stencil(order, tuple(offsets), tuple(weights))


def _float_position_stencil(mask: Mask, u: float) -> Stencil:
    m = mask.arity
    mats = _matrices(mask, False)
    r0 = math.floor(u)
    x = u - r0
    digits = []
    for _ in range(64):
        x *= m
        d = min(math.floor(x), m - 1)
        digits.append(d)
        x -= d
    vec = np.asarray(_window(mask, Fraction(0), 0, False))  # any partition of unity
    for d in reversed(digits):
        vec = mats[d] @ vec
    pairs = [(int(r0) - r, float(w)) for r, w in enumerate(vec) if w != 0]
    return Stencil(0, tuple(p for p, _ in pairs), tuple(w for _, w in pairs))


def _apply(stencil: Stencil, points: np.ndarray, closed: bool, boundary: str) -> np.ndarray:
    n = points.shape[0]
    w = stencil.as_float()
    offs = np.array(stencil.offsets)
    if closed:
        out = np.zeros_like(points)
        for o, c in zip(offs, w, strict=True):
            out += c * points[(np.arange(n) + o) % n]
        return out
    lo, hi = max(0, -int(offs.min())), max(0, int(offs.max()))
    if boundary == "interior":
        out = points.copy()
        if n - hi > lo:
            idx = np.arange(lo, n - hi)
            out[idx] = sum(c * points[idx + o] for o, c in zip(offs, w, strict=True))
        return out
    if n < 2:
        return points.copy()
    ext = np.empty((n + lo + hi, points.shape[1]))
    ext[lo:lo + n] = points
    for g in range(1, lo + 1):
        gg = min(g, n - 1)
        ext[lo - g] = 2 * points[0] - points[gg] if boundary == "reflect" else \
            points[0] - g * (points[1] - points[0])
    for g in range(1, hi + 1):
        gg = min(g, n - 1)
        ext[lo + n - 1 + g] = 2 * points[-1] - points[-1 - gg] if boundary == "reflect" \
            else points[-1] + g * (points[-1] - points[-2])
    idx = np.arange(n) + lo
    return sum(c * ext[idx + o] for o, c in zip(offs, w, strict=True))


def project_to_limit(scheme: Scheme | Mask | str, refined_points: Any, levels: int = 0,
                     closed: bool = True, boundary: str = "reflect") -> np.ndarray:
    """Move refined points onto the limit curve (the position stencil, at any level).

    Parameters
    ----------
    scheme : Scheme, Mask or str
        The bound scheme that produced the points (must have a continuous limit).
    refined_points : array_like, shape (N, d) or (b, N, d)
        Output of :func:`subdiv.refine` (consecutive points of one level).
    levels : int
        The level they belong to (the position stencil does not depend on it).
    closed : bool
        Periodic polygon.
    boundary : {"reflect", "linear", "interior"}
        For open polygons: ghost points as in :mod:`subdiv.plan`; ``"interior"`` leaves
        the points whose stencil would leave the polygon unchanged.

    Examples
    --------
    >>> import numpy as np
    >>> sq = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> project_to_limit("b-spline", sq)[0].round(12).tolist()
    [0.166666666667, 0.166666666667]
    """
    from subdiv.refinement.plan import BOUNDARY_MODES

    if boundary not in BOUNDARY_MODES:
        raise LimitError(f"unknown boundary {boundary!r}; choose {', '.join(BOUNDARY_MODES)}")
    del levels
    stencil = limit_stencil(scheme, 0)
    arr = np.asarray(refined_points, dtype=float)
    if arr.ndim == 3:
        return np.stack([_apply(stencil, a, closed, boundary) for a in arr])
    if arr.ndim != 2 or arr.shape[0] < 1:
        raise LimitError(f"points must have shape (n, d) or (b, n, d), got {arr.shape}")
    return _apply(stencil, arr, closed, boundary)


@dataclass(frozen=True, repr=False)
class LimitEvaluation(Display):
    """Limit positions, first derivatives (tangent vectors) and curvature at control points.

    ``tangents`` is None when the limit is not C^1, ``curvature`` None when it is not C^2
    (curvature is the signed planar curvature for d = 2, its magnitude for other d).
    """

    points: np.ndarray
    tangents: np.ndarray | None
    curvature: np.ndarray | None
    second: np.ndarray | None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        def lst(a: np.ndarray | None) -> Any:
            return None if a is None else a.tolist()
        return {"points": lst(self.points), "tangents": lst(self.tangents),
                "curvature": lst(self.curvature)}

    def _display_summary(self) -> str:
        n, d = self.points.shape
        have = [k for k, a in (("tangents", self.tangents), ("curvature", self.curvature))
                if a is not None]
        return f"{n} limit points in {d}-D" + "".join(f", {k}" for k in have)

    def _display_title(self) -> str:
        return "limit points" + ("" if self.tangents is None else ", tangents") + (
            "" if self.curvature is None else ", curvature")

    def _display_table(self) -> Table:
        n, d = self.points.shape
        axes = ["x", "y", "z"][:d] if d <= 3 else [f"x{i}" for i in range(d)]
        cols = [self.points]
        head = ["i", *axes]
        if self.tangents is not None:
            cols.append(self.tangents)
            head += [f"d{a}" for a in axes]
        if self.curvature is not None:
            cols.append(self.curvature[:, None])
            head.append("curvature")
        table = np.hstack(cols)
        shown = min(n, DISPLAY_ROWS)
        rows = [(i, *map(float, table[i])) for i in range(shown)]
        return Table(rows, head, f"first {shown} of {n} rows" if shown < n else "")


def limit_points(scheme: Scheme | Mask | str, points: Any, closed: bool = True,
                 boundary: str = "reflect") -> LimitEvaluation:
    """Exact limit positions, tangents and curvature at the control points.

    Examples
    --------
    >>> import numpy as np
    >>> line = np.array([[0.0, 0.0], [1.0, 2.0], [2.0, 4.0], [3.0, 6.0]])
    >>> limit_points("b-spline", line, closed=False).tangents[1].tolist()
    [1.0, 2.0]
    """
    from subdiv.analysis.regularity import hoelder_regularity

    mask = as_mask(scheme)
    arr = np.asarray(points, dtype=float)
    if arr.ndim != 2 or arr.shape[0] < 1 or not np.all(np.isfinite(arr)):
        raise LimitError(f"points must be a finite (n, d) array, got shape {arr.shape}")
    reg = hoelder_regularity(mask)
    if reg.lower is None or reg.upper <= 0:
        raise LimitError(f"the scheme has no continuous limit ({reg.message})")
    pos = _apply(limit_stencil(mask, 0, check=False), arr, closed, boundary)
    tan = second = curv = None
    if reg.upper > 1:
        tan = _apply(limit_stencil(mask, 1, check=False), arr, closed, boundary)
    if reg.upper > 2 and tan is not None:
        second = _apply(limit_stencil(mask, 2, check=False), arr, closed, boundary)
        speed = np.linalg.norm(tan, axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            if arr.shape[1] == 2:
                cross = tan[:, 0] * second[:, 1] - tan[:, 1] * second[:, 0]
            else:
                t2 = np.sum(tan * tan, axis=1)
                ts = np.sum(tan * second, axis=1)
                s2 = np.sum(second * second, axis=1)
                cross = np.sqrt(np.maximum(t2 * s2 - ts**2, 0.0))
            curv = np.where(speed > 0, cross / speed**3, np.nan)
    return LimitEvaluation(pos, tan, curv, second)


def basic_limit_function(scheme: Scheme | Mask | str, level: int = 4, derivative: int = 0
                         ) -> tuple[np.ndarray, np.ndarray]:
    """The basic limit function (or a derivative) at the m-adic points ``i / m^level``.

    Returns ``(x, values)`` with x on the parameter line (control point 0 at 0), covering
    the support. Values are exact for rational masks (computed in rationals, returned as
    floats): ``phi(l/m^k) = sum_i p^k_i phi(l - i)`` with ``p^k = S^k delta``.

    Examples
    --------
    >>> x, y = basic_limit_function("b-spline", level=1)
    >>> dict(zip(x.tolist(), y.round(6).tolist()))[0.0]
    0.666667
    """
    mask = as_mask(scheme)
    if level < 0 or level > 16:
        raise LimitError(f"level must be in 0..16, got {level}")
    if derivative < 0:
        raise LimitError(f"the derivative order must be >= 0, got {derivative}")
    _check_smooth(mask, derivative)
    m = mask.arity
    exact = _rational(mask)
    sigma = sympy.Rational(mask.start, m - 1)
    # phi^{(n)} at the integers: psi window at x = frac(-sigma), shifted
    u = -sigma
    r0 = math.floor(u)
    x0 = Fraction(int((u - r0).p), int((u - r0).q))
    vec = _window(mask, x0, derivative, exact)
    # vec[r] = psi^{(n)}(x0 + r) = phi^{(n)}(x0 + r + sigma), and x0 + sigma is an integer
    base = int(x0 + Fraction(int(sigma.p), int(sigma.q)))
    ints = {base + r: w for r, w in enumerate(vec)}
    coeffs: list[Any] = [sympy.Integer(1)] if exact else [1.0]
    first = 0
    a = list(mask.coefficients) if exact else [float(c) for c in mask.coefficients]
    for _ in range(level):
        out: dict[int, Any] = {}
        for j, p in enumerate(coeffs):
            for e, c in enumerate(a):
                i = m * (first + j) + mask.start + e
                out[i] = out.get(i, 0) + c * p
        first = min(out)
        coeffs = [out.get(i, 0) for i in range(first, max(out) + 1)]
    lo = first + min(ints)
    hi = first + len(coeffs) - 1 + max(ints)
    ls = np.arange(lo, hi + 1)
    scale = m ** (derivative * level)
    vals = []
    for ell in ls:
        total: Any = 0
        for q, w in ints.items():
            i = ell - q
            if first <= i < first + len(coeffs):
                total += coeffs[i - first] * w
        vals.append(float(total * scale))
    mu = float(mask.grid_shift())
    return ls / m**level - mu, np.array(vals)


def limit_table(
    scheme: Scheme | Mask | str,
    n: int,
    levels: int = 0,
    order: int = 0,
    stencil: tuple[Sequence[int], Sequence[Any]] | None = None,
) -> StencilTable:
    """Limit positions (``order=0``) or derivatives of a closed ``n``-gon refined ``levels``
    times, at every point of that level, as one table.

    The local limit stencil comes from :func:`subdiv.analysis.limit.limit_stencil` unless
    ``stencil=(offsets, weights)`` is given; it is repeated around the level-k polygon and
    composed with the k-level refinement table. Derivatives are per unit of the level-k
    parameter spacing, as the local stencil gives them. Open polygons: build the limit matrix
    for your boundary treatment and use :meth:`StencilTable.from_matrix`.

    Examples
    --------
    >>> t = limit_table("b-spline", 4, levels=1, stencil=([-1, 0, 1], [1/6, 2/3, 1/6]))
    >>> t.shape
    (8, 4)
    """
    if stencil is None:
        st = limit_stencil(scheme, order)
        offsets, weights = st.offsets, st.weights
    else:
        offsets, weights = stencil
    refined = refinement_table(scheme, n, levels, closed=True)
    local = StencilTable.from_local(offsets, weights, refined.shape[0])
    return local @ refined
