r"""The limit curve at arbitrary parameters, as a sparse matrix in the control points.

The limit curve of control points ``P`` is ``F(t) = sum_j P_j phi(t - j)`` with ``phi`` the
basic limit function on the parameter line (control point j at t = j, as in
:mod:`subdiv.plan`). ``phi`` is known exactly (up to float rounding) at the m-adic points
``i / m^L``: refine the unit impulse L levels and apply the exact limit position stencil
(and the first-derivative stencil, times ``m^L``) at every point of level L. Between those
points :class:`LimitBasis` interpolates with cubic Hermite polynomials (values and
derivatives) when the limit is C^1, and linearly otherwise.

Accuracy. ``LimitBasis.error`` is measured, not assumed: the largest difference between the
interpolant and the exact values at the points of level L + 1 that are not points of level
L. For the cubic B-spline (piecewise cubic with knots at the integers) the interpolant is
exact (1.1e-16); for the other catalogue schemes it is at most about 1e-7 at the default
level (``python -m subdiv.fit.basis`` prints it for each, with example parameter values).

Examples
--------
>>> import numpy as np
>>> from subdiv.core.catalog import scheme
>>> basis = limit_basis(scheme("b-spline", degree=3))
>>> basis(np.array([0.0, 0.5, 1.0])).round(6).tolist()  # 2/3, 23/48, 1/6
[0.666667, 0.479167, 0.166667]
>>> basis.error < 1e-14
True
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from subdiv.analysis.errors import AnalysisError
from subdiv.analysis.limit import limit_stencil
from subdiv.core.mask import Mask
from subdiv.core.scheme import Scheme
from subdiv.refinement.plan import make_plan
from subdiv.refinement.refine import refine

from ._common import ghost_matrix, resolve_mask

__all__ = ["LimitBasis", "design_matrix", "limit_basis"]

MIN_SAMPLES_PER_UNIT = 1024
"""The sampling level L is the smallest with m^L >= this."""


@dataclass(frozen=True, eq=False)
class LimitBasis:
    """Samples of the basic limit function and its interpolant.

    Attributes
    ----------
    start, step : float
        Sample k sits at ``start + k * step`` (``step = m^-L``).
    values, slopes : numpy.ndarray
        ``phi`` and (C^1 schemes) ``phi'`` at the samples; ``slopes`` is None otherwise.
    support : tuple of float
        ``[lo, hi]`` outside which ``phi`` vanishes.
    level : int
        L.
    error : float
        Measured interpolation error (see the module notes).
    """

    start: float
    step: float
    values: np.ndarray = field(repr=False)
    slopes: np.ndarray | None = field(repr=False)
    support: tuple[float, float]
    level: int
    error: float = math.nan

    @property
    def kind(self) -> str:
        """``"hermite"`` or ``"linear"``."""
        return "linear" if self.slopes is None else "hermite"

    def __call__(self, u: np.ndarray) -> np.ndarray:
        """``phi(u)`` (0 outside the support)."""
        u = np.asarray(u, dtype=np.float64)
        pos = (u - self.start) / self.step
        k = np.clip(np.floor(pos).astype(np.int64), 0, self.values.size - 2)
        s = pos - k
        y0, y1 = self.values[k], self.values[k + 1]
        if self.slopes is None:
            out = y0 + s * (y1 - y0)
        else:
            m0, m1 = self.slopes[k] * self.step, self.slopes[k + 1] * self.step
            s2 = s * s
            s3 = s2 * s
            out = ((2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * m0
                   + (3 * s2 - 2 * s3) * y1 + (s3 - s2) * m1)
        lo, hi = self.support
        return np.where((u > lo) & (u < hi), out, 0.0)


def _samples(mask: Mask, level: int, with_slopes: bool) -> tuple[np.ndarray, np.ndarray,
                                                                   np.ndarray | None]:
    m = mask.arity
    span = (mask.stop - mask.start) / (m - 1)
    width = math.ceil(span) + 6
    centre = width // 2
    impulse = np.zeros((width, 1))
    impulse[centre, 0] = 1.0
    fine = refine(mask, impulse, levels=level, closed=True)[:, 0]
    params = make_plan(mask, width, level, closed=True).parameters()
    u = params - centre
    u = (u + width / 2) % width - width / 2
    order = np.argsort(u, kind="stable")

    def apply(order_n: int) -> np.ndarray:
        st = limit_stencil(mask, order_n, check=False)
        out = np.zeros_like(fine)
        for o, w in zip(st.offsets, st.as_float(), strict=True):
            out += w * np.roll(fine, -o)
        return out * float(m) ** (order_n * level)

    values = apply(0)[order]
    slopes = apply(1)[order] if with_slopes else None
    return u[order], values, slopes


@functools.lru_cache(maxsize=64)
def _basis(mask: Mask) -> LimitBasis:
    m = mask.arity
    level = math.ceil(math.log(MIN_SAMPLES_PER_UNIT) / math.log(m) - 1e-12)
    limit_stencil(mask, 0)  # raises LimitError without a continuous limit
    try:
        limit_stencil(mask, 1)
        smooth = True
    except AnalysisError:
        smooth = False
    u, values, slopes = _samples(mask, level, smooth)
    # support [start/(m-1) - mu, stop/(m-1) - mu] (see subdiv.analysis.reproduction)
    mu = float(mask.grid_shift())
    lo, hi = mask.start / (m - 1) - mu, mask.stop / (m - 1) - mu
    step = float(m) ** -level
    basis = LimitBasis(float(u[0]), step, values, slopes, (lo, hi), level)
    # measured accuracy: exact values at the next level's new points
    u2, v2, _ = _samples(mask, level + 1, False)
    on_old = np.abs((u2 - basis.start) / step - np.round((u2 - basis.start) / step)) < 1e-6
    inside = (u2 > basis.start) & (u2 < u[-1])
    pick = ~on_old & inside
    error = float(np.max(np.abs(basis(u2[pick]) - v2[pick]))) if pick.any() else 0.0
    return LimitBasis(basis.start, step, values, slopes, (lo, hi), level, error)


def limit_basis(scheme: Scheme | Mask | str) -> LimitBasis:
    """The (cached) :class:`LimitBasis` of a bound scheme with a continuous limit.

    Examples
    --------
    >>> limit_basis("chaikin").kind, limit_basis("chaikin").support
    ('hermite', (-1.5, 1.5))
    """
    return _basis(resolve_mask(scheme))


def design_matrix(basis: LimitBasis, parameters: np.ndarray, n: int, closed: bool,
                  boundary: str | None) -> sp.csr_matrix:
    """Sparse ``(len(parameters), n)`` matrix ``A`` with ``A @ P = F(parameters)``.

    Closed: parameters are taken modulo n. Open: the polygon is extended by the boundary
    mode's ghost points (:func:`subdiv.fit._common.ghost_matrix`).

    Examples
    --------
    >>> basis = limit_basis("b-spline")
    >>> design_matrix(basis, np.array([0.0, 2.5]), 5, True, None).toarray().round(4).tolist()
    [[0.6667, 0.1667, 0.0, 0.0, 0.1667], [0.0, 0.0208, 0.4792, 0.4792, 0.0208]]
    """
    from subdiv.core._checks import check_bool, check_int

    from .errors import FitError

    if not isinstance(basis, LimitBasis):
        raise FitError(f"basis must be a LimitBasis (limit_basis(scheme)), got "
                       f"{type(basis).__name__}")
    n = check_int(n, "n", lo=1, hi=10**8, error=FitError)
    closed = check_bool(closed, "closed", FitError)
    try:
        parameters = np.asarray(parameters, dtype=np.float64)
    except (TypeError, ValueError):
        raise FitError(f"parameters must be real numbers, got {parameters!r:.60}") from None
    if parameters.ndim != 1 or not np.all(np.isfinite(parameters)):
        raise FitError(f"parameters must be a 1-D array of finite numbers, got shape "
                       f"{parameters.shape}")
    t = np.asarray(parameters, dtype=np.float64)
    lo, hi = basis.support
    width = math.ceil(hi - lo) + 1
    base = np.floor(t - lo).astype(np.int64)
    # Column j = base - r sees u = t - j = lo + f + r with the same fraction f for every r,
    # and r moves the sample index by r * m^L: one set of Hermite weights serves all r.
    per_unit = round(1.0 / basis.step)
    pos = (t - base - basis.start) / basis.step
    k0 = np.floor(pos).astype(np.int64)
    frac = pos - k0
    last = basis.values.size - 2
    if basis.slopes is None:
        w_left, w_right = 1.0 - frac, frac
    else:
        f2 = frac * frac
        f3 = f2 * frac
        h00, h01 = 2 * f3 - 3 * f2 + 1, 3 * f2 - 2 * f3
        h10, h11 = (f3 - 2 * f2 + frac) * basis.step, (f3 - f2) * basis.step
    vals = np.empty((width, t.size))
    for r in range(width):
        k = np.clip(k0 + r * per_unit, 0, last)
        if basis.slopes is None:
            vals[r] = w_left * basis.values[k] + w_right * basis.values[k + 1]
        else:
            vals[r] = (h00 * basis.values[k] + h10 * basis.slopes[k]
                       + h01 * basis.values[k + 1] + h11 * basis.slopes[k + 1])
    # samples outside the support are exact zeros, so entries there are 0 (kept: a fixed
    # width per row lets the CSR arrays be written directly)
    col = (base[:, None] - np.arange(width)[None, :]).ravel()
    val = vals.T.ravel()
    indptr = np.arange(0, t.size * width + 1, width, dtype=np.int64)
    if closed:
        out = sp.csr_matrix((val, col % n, indptr), shape=(t.size, n))
        out.sum_duplicates()  # only when n < width do columns wrap onto each other
        out.eliminate_zeros()
        return out
    used = col[val != 0]
    first, end = min(0, int(used.min())), max(n - 1, int(used.max()))
    keep = (col >= first) & (col <= end)  # columns beyond hold zero weights only
    val = np.where(keep, val, 0.0)
    col = np.clip(col, first, end)
    ext = sp.csr_matrix((val, col - first, indptr), shape=(t.size, end - first + 1))
    ext.eliminate_zeros()
    return (ext @ ghost_matrix(n, first, end, str(boundary))).tocsr()


EXAMPLE_BINDINGS = {"wang-li-2018": {"t": "1/2"}, "four-point": {"w": "1/16"},
                    "six-point": {"w": "3/256"}, "cao-tan-2013": {"v": "1"},
                    "ternary-four-point": {"mu": "1/27"}}
"""Parameter values used by the report below for the catalogue families that need them."""


def _main() -> None:  # pragma: no cover - a report, run by hand
    from subdiv.core.catalog import names, scheme

    for name in names():
        values = EXAMPLE_BINDINGS.get(name, {})
        label = name + "".join(f" {k}={v}" for k, v in values.items())
        try:
            b = limit_basis(scheme(name, **values))
        except Exception as err:  # report every scheme, whatever fails
            print(f"{label:34s} -  ({type(err).__name__}: {err})"[:110])
            continue
        print(f"{label:34s} level {b.level:2d}  {b.kind:8s} measured error {b.error:.2e}")


if __name__ == "__main__":  # pragma: no cover
    _main()
