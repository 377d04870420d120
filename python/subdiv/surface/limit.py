r"""The limit surface at the control points, and the smoothness of the surface.

Limit stencils
--------------
The basis function of the tensor-product scheme is ``Phi(x, y) = phi_u(x) phi_v(y)``, so
the limit surface is ``F(x, y) = sum_ij P_ij phi_u(x + mu_u - i) phi_v(y + mu_v - j)`` on
the parameter plane where control point (i, j) sits at (i, j) (:mod:`subdiv.plan`). Its
value and first partial derivatives at a control point are the curve limit stencils
(:func:`subdiv.analysis.limit.limit_stencil`) applied one direction after the other:

    F(i, j)     = sum_ab w0_u[a] w0_v[b] P[i + a, j + b]
    F_x(i, j)   = sum_ab w1_u[a] w0_v[b] P[i + a, j + b]    (tangent along u)
    F_y(i, j)   = sum_ab w0_u[a] w1_v[b] P[i + a, j + b]    (tangent along v)

and, for d = 3, the normal ``F_x x F_y``. With rational masks and a net of integers or
fractions everything is computed in exact rationals (:class:`fractions.Fraction`); a float
net gives floats. Open directions use the ghost points of the curve boundary modes, as
:func:`subdiv.limit_points` does for curves (``"interior"`` evaluates only where the
stencils fit inside the net).

Smoothness
----------
The Hoelder exponent of the tensor-product surface is the smaller of the two directions'
exponents (:func:`surface_regularity`; the argument is in ``docs/surface.md``).

Examples
--------
>>> import numpy as np
>>> from fractions import Fraction
>>> net = np.zeros((4, 4, 3), dtype=int)
>>> net[1, 1, 2] = 36
>>> lim = limit_surface("b-spline", net)
>>> lim.exact, lim.points[1, 1, 2], lim.points[0, 0, 2]
(True, Fraction(16, 1), Fraction(1, 1))
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
import sympy

from subdiv.analysis.limit import LimitError, Stencil, limit_stencil
from subdiv.analysis.regularity import Regularity, hoelder_regularity
from subdiv.core.display import DISPLAY_ROWS, Display, Table, float_text, interval_text
from subdiv.core.errors import InvalidArgumentError
from subdiv.core.mask import Mask
from subdiv.core.scheme import Scheme
from subdiv.refinement.plan import BOUNDARY_MODES
from subdiv.surface.errors import NetError
from subdiv.surface.refine import SchemeLike, as_mask_pair, pair, validate_net

__all__ = ["LimitSurface", "SurfaceRegularity", "limit_surface", "surface_regularity"]

MAX_EXACT_ENTRIES = 200_000
"""Largest net (m * n * d numbers) evaluated in exact rationals."""


def _rational_mask(mask: Mask) -> bool:
    return all(isinstance(c, sympy.Rational) for c in mask.coefficients)


def _to_fraction(x: Any) -> Fraction:
    if isinstance(x, sympy.Rational):
        return Fraction(int(x.p), int(x.q))
    return Fraction(x)


def _exact_net(net: Any) -> np.ndarray | None:
    """The net as an object array of Fractions when every entry is an int or a rational."""
    arr = np.asarray(net)
    if arr.dtype.kind in "iu":
        return np.vectorize(Fraction, otypes=[object])(arr) if arr.size else None
    if arr.dtype != object:
        return None
    flat = arr.ravel()
    ok = all(isinstance(x, int | Fraction | sympy.Rational) and not isinstance(x, bool)
             for x in flat)
    return np.vectorize(_to_fraction, otypes=[object])(arr) if ok and flat.size else None


def _ghosts(arr: np.ndarray, lo: int, hi: int, boundary: str) -> np.ndarray:
    """Extend axis 0 by ``lo`` and ``hi`` ghost rows (the curve modes' ghost points)."""
    n = arr.shape[0]
    first, second, last, before = arr[0], arr[min(1, n - 1)], arr[-1], arr[max(n - 2, 0)]
    left = [2 * first - arr[min(g, n - 1)] if boundary == "reflect" else
            first - g * (second - first) for g in range(lo, 0, -1)]
    right = [2 * last - arr[n - 1 - min(g, n - 1)] if boundary == "reflect" else
             last + g * (last - before) for g in range(1, hi + 1)]
    parts = [np.stack(left)] if left else []
    parts.append(arr)
    if right:
        parts.append(np.stack(right))
    return np.concatenate(parts, axis=0)


def _apply_axis(stencil: Stencil, arr: np.ndarray, axis: int, closed: bool, boundary: str,
                exact: bool, reach: tuple[int, int]) -> tuple[np.ndarray, int]:
    """The stencil applied along ``axis``; returns (values, index of the first value).

    ``reach = (lo, hi)``: the stencils of this direction read ``lo`` points before and
    ``hi`` after the centre (the same for every order, so that all results of an
    ``"interior"`` direction cover the same control points).
    """
    moved = np.moveaxis(arr, axis, 0)
    n = moved.shape[0]
    weights = [_to_fraction(w) for w in stencil.weights] if exact else stencil.as_float()
    offsets = stencil.offsets
    if closed:
        total = sum(w * np.roll(moved, -o, axis=0) for o, w in zip(offsets, weights,
                                                                     strict=True))
        return np.moveaxis(total, 0, axis), 0
    lo, hi = reach
    if boundary == "interior":
        first, count = lo, n - lo - hi
        if count < 1:
            raise NetError(f"a net of {n} points along an open direction has no point whose "
                           f"limit stencil (offsets {-lo}..{hi}) fits inside it with "
                           "boundary 'interior'; use more points or 'reflect'")
        ext = moved
    else:
        first, count = 0, n
        ext = _ghosts(moved, lo, hi, boundary)
    base = first + (0 if boundary == "interior" else lo)
    total = sum(w * ext[base + o: base + o + count] for o, w in zip(offsets, weights,
                                                                     strict=True))
    return np.moveaxis(total, 0, axis), first


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product over the last axis, written out so it works on Fractions too."""
    x = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    y = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    z = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return np.stack([x, y, z], axis=-1)


@dataclass(frozen=True, repr=False)
class SurfaceRegularity(Display):
    """Hoelder exponent of a tensor-product surface: the smaller of the two directions'.

    Attributes
    ----------
    u, v : Regularity
        The curve results (:func:`subdiv.hoelder_regularity`) of the two directions.
    alpha, lower, upper : float or None
        ``min`` of the directions' exponent and floating-point bounds (None: a direction
        does not converge).
    exact : bool
        Both directions' exponents have a closed form the checker verified.
    smoothness : int or None
        The largest k with the surface C^k for every control net (None: no continuous
        limit), decided as for curves: on the certified lower bound where there is one.
    """

    u: Regularity
    v: Regularity
    alpha: float | None
    lower: float | None
    upper: float | None
    exact: bool
    smoothness: int | None

    @property
    def certified(self) -> bool:
        """True when both directions' bounds were verified by the independent checker."""
        return self.u.certified and self.v.certified

    @property
    def alpha_bounds(self) -> tuple[float, float] | None:
        """Rigorous bounds of the surface's alpha (``min`` of the directions' certified
        bounds) when :attr:`certified`, else None."""
        if not self.certified or self.u.alpha_bounds is None or self.v.alpha_bounds is None:
            return None
        (lo_u, hi_u), (lo_v, hi_v) = self.u.alpha_bounds, self.v.alpha_bounds
        return min(lo_u, lo_v), min(hi_u, hi_v)

    @property
    def limiting(self) -> str:
        """Which direction bounds the smoothness: ``"u"``, ``"v"`` or ``"both"``."""
        if self.u.alpha == self.v.alpha:
            return "both"
        a_u = -np.inf if self.u.alpha is None else self.u.alpha
        a_v = -np.inf if self.v.alpha is None else self.v.alpha
        return "u" if a_u < a_v else "v"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (the curve results summarised)."""
        def side(r: Regularity) -> dict[str, Any]:
            return {"label": r.label, "alpha": r.alpha, "lower": r.lower, "upper": r.upper,
                    "certified": r.certified,
                    "alpha_bounds": list(r.alpha_bounds) if r.alpha_bounds else None,
                    "alpha_exact": r.alpha_exact, "exact": r.exact, "message": r.message}
        bounds = self.alpha_bounds
        return {"alpha": self.alpha, "lower": self.lower, "upper": self.upper,
                "certified": self.certified, "alpha_bounds": list(bounds) if bounds else None,
                "exact": self.exact, "smoothness": self.smoothness,
                "limiting": self.limiting, "u": side(self.u), "v": side(self.v),
                "basis": "Phi(x, y) = phi_u(x) phi_v(y): alpha = min(alpha_u, alpha_v)"}

    def __str__(self) -> str:
        def num(x: float | None) -> str:
            return "none" if x is None else float_text(x, 6)
        lo, hi = self.alpha_bounds or (self.lower, self.upper)
        how = " (exact)" if self.exact else " (certified bounds)" if self.certified else \
            " (floating-point estimates, not certified)"
        head = (f"surface: alpha = {num(self.alpha)}"
                + ("" if self.exact or lo is None or hi is None else
                   f" in {interval_text(lo, hi, 6)}") + how
                + ("; no continuous limit" if self.smoothness is None else
                   f"; C^{self.smoothness}") + f"; limited by {self.limiting}")
        return "\n".join([head, f"  u: {self.u}", f"  v: {self.v}"])

    def _display_summary(self) -> str:
        alpha = "none" if self.alpha is None else float_text(self.alpha, 6)
        smooth = "no continuous limit" if self.smoothness is None else f"C^{self.smoothness}"
        how = " exact" if self.exact else " certified" if self.certified else " estimated"
        return f"{self.u.label} x {self.v.label}: alpha={alpha}{how}, {smooth}"

    def _display_title(self) -> str:
        return str(self).split("\n", 1)[0]

    def _display_table(self) -> Table:
        def ends(r: Regularity | SurfaceRegularity) -> tuple[Any, Any]:
            return r.alpha_bounds or (r.lower, r.upper)

        rows = [(d, r.label, r.alpha, *ends(r), r.certified, r.exact, r.message)
                for d, r in (("u", self.u), ("v", self.v))]
        rows.append(("surface", "min of u, v", self.alpha, *ends(self), self.certified,
                     self.exact, "none" if self.smoothness is None else f"C^{self.smoothness}"))
        return Table(rows, ("direction", "scheme", "alpha", "lower", "upper", "certified",
                            "exact", "verdict"),
                     f"limited by {self.limiting}; bounds certified where marked, else "
                     "floating-point estimates")


def _smoothness(reg: Regularity) -> int | None:
    """Largest k with C^k guaranteed: ``lower > k`` strictly, on the certified lower bound
    where there is one (:attr:`Regularity.smoothness`)."""
    if not reg.convergent:
        return None
    return reg.smoothness


def surface_regularity(scheme: SchemeLike | Sequence[SchemeLike]) -> SurfaceRegularity:
    """Hoelder exponent of the tensor-product surface of one scheme or a pair (u, v).

    It is ``min(alpha_u, alpha_v)`` of the curve exponents (:func:`subdiv.hoelder_regularity`):
    the basis function is ``phi_u(x) phi_v(y)``; see ``docs/surface.md`` for the argument.
    Exact when both curve exponents are.

    Examples
    --------
    >>> from subdiv import scheme
    >>> r = surface_regularity((scheme("wang-li-2018", t="1/2"), "chaikin"))
    >>> r.alpha, r.exact, r.smoothness, r.limiting
    (2.0, True, 1, 'v')
    >>> r.certified, r.alpha_bounds
    (True, (2.0, 2.0))
    """
    scheme_u, scheme_v = pair(scheme, "scheme", (str, Scheme, Mask))
    as_mask_pair((scheme_u, scheme_v))  # the checks of refine: bound, known names
    reg_u = hoelder_regularity(scheme_u)
    reg_v = reg_u if scheme_v is scheme_u else hoelder_regularity(scheme_v)

    def low(a: float | None, b: float | None) -> float | None:
        return None if a is None or b is None else min(a, b)

    alpha = low(reg_u.alpha, reg_v.alpha)
    lower = low(reg_u.lower, reg_v.lower)
    upper = low(reg_u.upper, reg_v.upper)
    s_u, s_v = _smoothness(reg_u), _smoothness(reg_v)
    smooth = None if s_u is None or s_v is None else min(s_u, s_v)
    return SurfaceRegularity(reg_u, reg_v, alpha, lower, upper,
                             bool(reg_u.exact and reg_v.exact), smooth)


@dataclass(frozen=True, repr=False)
class LimitSurface(Display):
    """Limit points, tangents and normals of a tensor-product surface at control points.

    Arrays have shape (m', n', d) and belong to control points
    ``(offset[0] + i, offset[1] + j)``; m' = m and n' = n unless a direction is open with
    boundary ``"interior"``. With ``exact`` the entries are :class:`fractions.Fraction`
    (dtype object), else floats.

    Attributes
    ----------
    points : ndarray
        Limit positions F(i, j).
    tangent_u, tangent_v : ndarray or None
        Partial derivatives F_x (along u, rows i) and F_y (along v, columns j) per unit of
        control-point spacing; None when that direction's limit is not C^1.
    normals : ndarray or None
        ``tangent_u x tangent_v`` (not normalised; exact when the rest is), d = 3 only.
    exact : bool
        Exact rational arithmetic (rational masks and an integer/fraction net).
    offset : (int, int)
        Control-point index of ``points[0, 0]``.
    """

    points: np.ndarray
    tangent_u: np.ndarray | None
    tangent_v: np.ndarray | None
    normals: np.ndarray | None
    exact: bool
    offset: tuple[int, int]
    schemes: tuple[str, str]

    def unit_normals(self) -> np.ndarray | None:
        """The normals scaled to length 1, as floats (NaN where the tangents are parallel)."""
        if self.normals is None:
            return None
        vec = self.normals.astype(np.float64)
        length = np.linalg.norm(vec, axis=-1, keepdims=True)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(length > 0, vec / length, np.nan)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form: exact entries as ``"p/q"`` strings, floats as numbers."""
        def lst(a: np.ndarray | None) -> Any:
            if a is None:
                return None
            if self.exact:
                return np.vectorize(str, otypes=[object])(a).tolist()
            return a.tolist()
        return {"schemes": list(self.schemes), "exact": self.exact,
                "offset": list(self.offset), "points": lst(self.points),
                "tangent_u": lst(self.tangent_u), "tangent_v": lst(self.tangent_v),
                "normals": lst(self.normals)}

    def __str__(self) -> str:
        m, n, d = self.points.shape
        have = [name for name, a in (("tangent_u", self.tangent_u),
                                     ("tangent_v", self.tangent_v),
                                     ("normals", self.normals)) if a is not None]
        kind = "exact rationals" if self.exact else "floats"
        first = self.points[0, 0].tolist()
        shown = ", ".join(str(x) for x in first)
        return (f"limit surface of {self.schemes[0]} x {self.schemes[1]} at {m} x {n} "
                f"control points (d = {d}, {kind}, first at {self.offset}): points"
                + "".join(f", {h}" for h in have) + f"\n  F{self.offset} = ({shown})")

    def _display_summary(self) -> str:
        m, n, d = self.points.shape
        return (f"{self.schemes[0]} x {self.schemes[1]}: shape=({m}, {n}, {d}), "
                f"exact={self.exact}, tangents="
                f"{self.tangent_u is not None and self.tangent_v is not None}, "
                f"normals={self.normals is not None}, offset={self.offset}")

    def _display_title(self) -> str:
        return str(self).split("\n", 1)[0]

    def _display_table(self) -> Table:
        m, n, _ = self.points.shape
        arrays = [("F", self.points), ("F_u", self.tangent_u), ("F_v", self.tangent_v),
                  ("normal", self.normals)]
        arrays = [(k, a) for k, a in arrays if a is not None]
        cells = [(i, j) for i in range(m) for j in range(n)][:DISPLAY_ROWS]
        rows = [(f"{(self.offset[0] + i, self.offset[1] + j)}",
                 *("(" + ", ".join(str(x) for x in a[i, j].tolist()) + ")" for _, a in arrays))
                for i, j in cells]
        note = f"first {len(cells)} of {m * n} control points" if len(cells) < m * n else ""
        return Table(rows, ("control point", *(k for k, _ in arrays)), note)


def limit_surface(scheme: SchemeLike | Sequence[SchemeLike], net: Any,
                  closed: bool | tuple[bool, bool] = (True, True),
                  boundary: str | tuple[str, str] = "reflect",
                  exact: bool | None = None) -> LimitSurface:
    """Limit positions, both tangents and the normal at the control points of a net.

    Parameters
    ----------
    scheme : Scheme, Mask, str or a pair of them
        The scheme(s) of the two directions (u, v).
    net : array_like, shape (m, n, d)
        Control net; integers or fractions (``Fraction``, sympy rationals, object arrays)
        with rational masks give exact results.
    closed, boundary
        As in :func:`subdiv.surface.refine`.
    exact : bool, optional
        ``None`` (default): exact when possible. ``True``: require it (raises when a mask or
        the net is not rational). ``False``: floats.

    Raises
    ------
    LimitError
        A direction without a continuous limit.
    NetError
        A bad net (shape, NaN), or an ``"interior"`` direction too short for the stencil.

    Examples
    --------
    >>> import numpy as np
    >>> i, j = np.meshgrid(np.arange(5), np.arange(6), indexing="ij")
    >>> net = np.stack([i, j, i * j], axis=-1)            # the saddle z = x y
    >>> lim = limit_surface("b-spline", net, closed=False)
    >>> [str(x) for x in lim.tangent_u[2, 3]], [str(x) for x in lim.normals[2, 3]]
    (['1', '0', '3'], ['-3', '-2', '1'])
    """
    masks = as_mask_pair(scheme)
    closed_u, closed_v = pair(closed, "closed", (bool, np.bool_))
    if not all(isinstance(c, bool | np.bool_) for c in (closed_u, closed_v)):
        raise InvalidArgumentError(f"closed must be True/False or a pair, got {closed!r}")
    modes = pair(boundary, "boundary", (str,))
    for mode in modes:
        if mode not in BOUNDARY_MODES:
            raise InvalidArgumentError(f"unknown boundary {mode!r}; choose one of "
                                       f"{', '.join(BOUNDARY_MODES)}")
    if exact not in (None, True, False):
        raise InvalidArgumentError(f"exact must be None, True or False, got {exact!r}")
    floats = validate_net(net)
    if floats.ndim != 3:
        raise NetError(f"limit_surface takes one net of shape (m, n, d), got {floats.shape}")
    rational = _rational_mask(masks[0]) and _rational_mask(masks[1])
    exact_net = _exact_net(net) if rational and exact is not False else None
    if exact and exact_net is None:
        why = "a mask is not rational" if not rational else "the net has float entries"
        raise InvalidArgumentError(f"exact=True needs rational masks and an integer or "
                                   f"fraction net; {why}")
    if exact_net is not None and exact_net.size > MAX_EXACT_ENTRIES:
        if exact:
            raise InvalidArgumentError(
                f"the net has {exact_net.size:,} numbers, more than the "
                f"{MAX_EXACT_ENTRIES:,} evaluated exactly; pass exact=False for floats")
        exact_net = None
    use_exact = exact_net is not None
    values = exact_net if use_exact else floats
    for axis, c in enumerate((closed_u, closed_v)):
        if not c and values.shape[axis] < 2:
            raise NetError(f"an open direction needs at least 2 control points; axis {axis} "
                           f"has {values.shape[axis]}")
    regs = [hoelder_regularity(s) for s in pair(scheme, "scheme", (str, Scheme, Mask))]
    for name, reg in zip("uv", regs, strict=True):
        if reg.lower is None or reg.upper <= 0:
            raise LimitError(f"the {name}-direction scheme has no continuous limit "
                             f"({reg.message})")
    st = [[limit_stencil(mask, 0, check=False)] for mask in masks]
    for stencils, reg, mask in zip(st, regs, masks, strict=True):
        stencils.append(limit_stencil(mask, 1, check=False) if reg.upper > 1 else None)
    reach = []
    for stencils in st:
        offsets = [o for s in stencils if s is not None for o in s.offsets]
        reach.append((max(0, -min(offsets)), max(0, max(offsets))))

    def along(order_u: int, order_v: int) -> tuple[np.ndarray, tuple[int, int]] | None:
        s_u, s_v = st[0][order_u], st[1][order_v]
        if s_u is None or s_v is None:
            return None
        first_pass, i0 = _apply_axis(s_u, values, 0, bool(closed_u), modes[0], use_exact,
                                     reach[0])
        result, j0 = _apply_axis(s_v, first_pass, 1, bool(closed_v), modes[1], use_exact,
                                 reach[1])
        return result, (i0, j0)

    pos = along(0, 0)
    assert pos is not None
    tu, tv = along(1, 0), along(0, 1)
    tan_u = None if tu is None else tu[0]
    tan_v = None if tv is None else tv[0]
    normals = None
    if tan_u is not None and tan_v is not None and values.shape[-1] == 3:
        normals = _cross(tan_u, tan_v)
    return LimitSurface(pos[0], tan_u, tan_v, normals, use_exact, pos[1],
                        (regs[0].label, regs[1].label))
