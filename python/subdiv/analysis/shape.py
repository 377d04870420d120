"""Shape preservation of functional data (x_i, f_i): monotonicity and convexity.

Three questions, from the certificate to the truth:

1. :func:`check` -- does the sufficient condition of Tan, Wang & Shi 2017 (Proposition 1 and
   Theorem 5 for monotonicity, Theorem 6 for convexity) certify that the four-point scheme
   (5) preserves the shape of these data? It reports the numbers that decide it: the
   differences ``D_i``, ratios ``q_i``, ``Q^0``, the abscissa ratio ``X^0``, the second divided
   differences ``d_i``, ratios ``r_i`` and ``R^0``, beside the paper's bounds
   ``(129 + sqrt(17121))/30`` and ``(72 + sqrt(4839))/23``.
2. :func:`induction_bound` -- the best bound the paper's *proof method* can give for any
   scheme: the largest ``u`` for which the box ``1/u <= q <= u`` of consecutive difference
   ratios is mapped into itself by one refinement step. Each new ratio is a quotient of
   multi-affine functions of the old ratios, so its extremes over the box are attained at
   the box's vertices; checking the vertices is therefore exact, and the bound is solved
   exactly as an algebraic number at the vertex that binds.
3. :func:`verify` and :func:`preservation_bound` -- what actually happens: refine the data
   (exactly with fractions on request) and report the first violation, and search periodic
   extreme ratio patterns for the largest ratio bound under which refinement keeps the
   differences positive. Preservation can hold well beyond the sufficient bounds (ERRATA
   TWS-4).

Examples
--------
>>> from subdiv.core.catalog import scheme
>>> five = scheme("tan-wang-shi-2017-four-point")
>>> result = check(five, [0, 1, 2, 3, 4, 5], [0, 1, 3, 4, 6, 7])
>>> result.monotone.certified
True
"""

from __future__ import annotations

import itertools
import math
import warnings
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
import sympy

from subdiv.core._checks import check_bool, check_choice, check_int, check_real
from subdiv.core.convert import SchemeLike, as_mask
from subdiv.core.display import Display, Table
from subdiv.core.errors import MemoryBudgetError, ShapeDataError, SubdivError, SubdivWarning
from subdiv.core.mask import Mask
from subdiv.core.parse import to_text
from subdiv.core.scheme import Scheme
from subdiv.refinement.plan import make_plan

__all__ = [
    "PAPER_CONVEX_BOUND",
    "PAPER_MONOTONE_BOUND",
    "InductionBound",
    "PreservationBound",
    "ShapeCheck",
    "Verdict",
    "Verification",
    "check",
    "difference_mask",
    "induction_bound",
    "preservation_bound",
    "verify",
]

PAPER_MONOTONE_BOUND = (129 + sympy.sqrt(17121)) / 30
"""Tan-Wang-Shi Proposition 1 / Theorem 5: ratio bound for monotonicity of scheme (5)."""
PAPER_CONVEX_BOUND = (72 + sympy.sqrt(4839)) / 23
"""Tan-Wang-Shi Theorem 6: ratio bound for convexity of scheme (5)."""
_FOUR_POINT = "tan-wang-shi-2017-four-point"


def _exact_dict(value: sympy.Expr) -> dict[str, Any]:
    return {"exact": to_text(value), "value": float(value)}


# data ---------------------------------------------------------------------------------

def _as_data(x: Any, f: Any, minimum: int = 3) -> tuple[np.ndarray, np.ndarray]:
    try:
        xs = np.asarray(x, dtype=np.float64)
        fs = np.asarray(f, dtype=np.float64)
    except (TypeError, ValueError):
        raise ShapeDataError("x and f must be sequences of numbers") from None
    if xs.ndim != 1 or fs.ndim != 1:
        raise ShapeDataError(f"x and f must be 1-D; got shapes {xs.shape} and {fs.shape}")
    if xs.size != fs.size:
        raise ShapeDataError(f"x and f have different lengths ({xs.size} and {fs.size})")
    if xs.size < minimum:
        raise ShapeDataError(f"at least {minimum} data points are needed, got {xs.size}")
    if not (np.all(np.isfinite(xs)) and np.all(np.isfinite(fs))):
        raise ShapeDataError("x and f must be finite (NaN or inf found)")
    dx = np.diff(xs)
    if np.any(dx == 0):
        i = int(np.argmax(dx == 0))
        raise ShapeDataError(f"repeated abscissa x[{i}] = x[{i + 1}] = {xs[i]}")
    if not (np.all(dx > 0) or np.all(dx < 0)):
        raise ShapeDataError("the abscissae x must be strictly monotone (functional data)")
    return xs, fs


@dataclass(frozen=True, repr=False)
class Verdict(Display):
    """Whether a sufficient condition certifies preservation, and why.

    ``applicable`` is False when the data do not have the shape in question (nothing to
    preserve) or the condition's hypotheses fail (e.g. unequal spacing for convexity).
    ``certified`` is None when not applicable.
    """

    property: str
    applicable: bool
    certified: bool | None
    reason: str
    value: float | None = None
    bound: dict[str, Any] | None = None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"property": self.property, "applicable": self.applicable,
                "certified": self.certified, "reason": self.reason, "value": self.value,
                "bound": self.bound}

    def status(self) -> str:
        """``"certified"``, ``"not certified"`` or ``"not applicable"``."""
        return ("not applicable" if not self.applicable
                else "certified" if self.certified else "not certified")

    def _display_summary(self) -> str:
        return f"{self.property}: {self.status()}"

    def _display_table(self) -> Table:
        return Table([(self.property, self.status(), self.reason)],
                     ("property", "verdict", "why"))


@dataclass(frozen=True, repr=False)
class ShapeCheck(Display):
    """The numbers of Tan-Wang-Shi section 4 for one data set, and the two verdicts."""

    scheme: str
    differences: tuple[float, ...]
    ratios: tuple[float, ...]
    Q0: float | None
    X0: float
    second_differences: tuple[float, ...]
    second_ratios: tuple[float, ...]
    R0: float | None
    monotone: Verdict
    convex: Verdict
    notes: tuple[str, ...] = field(default=())

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "scheme": self.scheme,
            "D": list(self.differences), "q": list(self.ratios), "Q0": self.Q0,
            "X0": self.X0,
            "d": list(self.second_differences), "r": list(self.second_ratios), "R0": self.R0,
            "monotone": self.monotone.to_dict(), "convex": self.convex.to_dict(),
            "notes": list(self.notes),
        }

    def __str__(self) -> str:
        lines = [f"shape check for {self.scheme}"]
        for v in (self.monotone, self.convex):
            status = ("not applicable" if not v.applicable
                      else "certified" if v.certified else "not certified")
            lines.append(f"  {v.property}: {status} -- {v.reason}")
        lines.extend(f"  note: {n}" for n in self.notes)
        return "\n".join(lines)

    def _display_summary(self) -> str:
        return (f"{self.scheme}: {self.monotone._display_summary()}, "
                f"{self.convex._display_summary()}")

    def _display_title(self) -> str:
        return f"shape check for {self.scheme}"

    def _display_table(self) -> Table:
        rows = [(v.property, v.status(), v.reason) for v in (self.monotone, self.convex)]
        rows += [("Q0", self.Q0, ""), ("X0", self.X0, ""), ("R0", self.R0, "")]
        return Table(rows, ("", "verdict", "why"), "; ".join(f"note: {n}" for n in self.notes))


def _ratio_max(values: np.ndarray) -> float:
    return float(np.max(np.maximum(values, 1.0 / values)))


def check(scheme: Scheme | Mask | str, x: Any, f: Any) -> ShapeCheck:
    """Apply the Tan-Wang-Shi sufficient conditions to data ``(x_i, f_i)``.

    For scheme (5) the paper's bounds are used. For any other scheme the paper's bounds do
    not apply; the verdict then uses :func:`induction_bound`, the same proof carried out
    for that scheme.

    Parameters
    ----------
    scheme : Scheme, Mask or str
        A bound binary (or m-ary) scheme.
    x, f : sequence of float
        Abscissae (strictly monotone) and values, at least 4 points.

    Returns
    -------
    ShapeCheck

    Raises
    ------
    ShapeDataError
        Unequal lengths, fewer than 4 points, NaN, repeated or non-monotone abscissae.

    Examples
    --------
    >>> c = check("tan-wang-shi-2017-four-point", [0, 1, 2, 3, 4], [0, 1, 4, 9, 16])
    >>> c.convex.certified, round(c.R0, 6)
    (True, 1.0)
    """
    label = scheme if isinstance(scheme, str) else getattr(scheme, "label", "custom")
    mask = as_mask(scheme)
    xs, fs = _as_data(x, f, minimum=4)
    is_paper_scheme = _is_paper_four_point(mask)
    notes = []
    if xs[0] > xs[-1]:
        xs, fs = xs[::-1].copy(), fs[::-1].copy()
        notes.append("abscissae were decreasing; the data were reversed")
    D = np.diff(fs)
    dx = np.diff(xs)
    X0 = _ratio_max(dx[1:] / dx[:-1])

    if is_paper_scheme:
        mono_bound, conv_bound = PAPER_MONOTONE_BOUND, PAPER_CONVEX_BOUND
        source = "Tan-Wang-Shi 2017"
    else:
        mono_bound = induction_bound(mask, order=1).bound
        conv_bound = induction_bound(mask, order=2).bound
        source = "the paper's induction argument applied to this scheme"
        notes.append("the paper's bounds are for scheme (5); bounds here are computed for "
                     "this scheme by the same argument (induction_bound)")

    strictly_monotone = bool(np.all(D > 0) or np.all(D < 0))
    if strictly_monotone:
        q = D[1:] / D[:-1]
        Q0 = _ratio_max(q)
        limit = float(mono_bound)
        ok = limit >= Q0 and limit >= X0
        reason = (f"Q0 = {Q0:.6g} and X0 = {X0:.6g} against the bound {limit:.6g} "
                  f"({source})")
        monotone = Verdict("monotone", True, ok, reason, Q0, _exact_dict(mono_bound))
    else:
        q, Q0 = np.array([]), None
        monotone = Verdict("monotone", False, None,
                           "the data are not strictly monotone, so there is no "
                           "monotonicity to preserve")

    equidistant = bool(np.allclose(dx, dx[0], rtol=1e-12, atol=0))
    slopes = D / dx
    second = 2.0 * np.diff(slopes) / (dx[1:] + dx[:-1])  # f[x_{i-1}, x_i, x_{i+1}]
    if not np.all(second > 0):
        r, R0 = np.array([]), None
        convex = Verdict("convex", False, None,
                         "the data are not strictly convex (some second divided difference "
                         "is <= 0)")
    elif not equidistant:
        r = second[1:] / second[:-1]
        R0 = _ratio_max(r) if r.size else 1.0
        convex = Verdict("convex", False, None,
                         "Theorem 6 assumes equidistant abscissae; these are not")
    else:
        r = second[1:] / second[:-1]
        R0 = _ratio_max(r) if r.size else 1.0
        limit = float(conv_bound)
        convex = Verdict("convex", True, limit >= R0,
                         f"R0 = {R0:.6g} against the bound {limit:.6g} ({source})", R0,
                         _exact_dict(conv_bound))
    return ShapeCheck(label, tuple(D.tolist()), tuple(q.tolist()), Q0, X0,
                      tuple(second.tolist()), tuple(r.tolist()), R0, monotone, convex,
                      tuple(notes))


def _is_paper_four_point(mask: Mask) -> bool:
    from subdiv.core.catalog import scheme as catalogue_scheme

    paper = catalogue_scheme(_FOUR_POINT).mask
    return mask.arity == 2 and any(mask == paper.shift(2 * k) for k in range(-3, 4))


# the induction argument, for any scheme --------------------------------------------

def _order(order: Any) -> int:
    """1 (monotonicity) or 2 (convexity); the names "monotone" and "convex" are accepted."""
    if isinstance(order, str):
        order = {"monotone": 1, "convex": 2}.get(order, order)
    if isinstance(order, str):
        raise ShapeDataError(f"order must be 1 (monotone) or 2 (convex), got {order!r}")
    return check_int(order, "order (1: monotone, 2: convex)", lo=1, hi=2, error=ShapeDataError)


def difference_mask(mask: SchemeLike, order: int) -> Mask:
    """Mask of the scheme on k-th differences: ``D^{k+1} = S_b D^k`` with
    ``b(z) = z^order a(z) / (1 + z + ... + z^{m-1})^order`` (undivided differences
    ``D_i = p_{i+1} - p_i``; for arity m the factor is the m-term sum).

    Examples
    --------
    >>> from subdiv.core.catalog import scheme
    >>> difference_mask(scheme("chaikin").mask, 1).coefficients
    (1/4, 1/2, 1/4)
    """
    mask = as_mask(mask)
    order = check_int(order, "order", lo=0, hi=64, error=ShapeDataError)
    b = mask
    for _ in range(order):
        b = b.divide_by_sum_factor()
    # (z^{-1} - 1) a(z) / (z^{-m} - 1) = z^{m-1} a(z) / (1 + ... + z^{m-1}) per order
    return b.shift(order * (mask.arity - 1))


@dataclass(frozen=True, repr=False)
class InductionBound(Display):
    """Largest u such that ``1/u <= q <= u`` for consecutive difference ratios is invariant.

    ``bound`` is exact (sympy algebraic number) when the binding vertex constraint could
    be solved, else a float bracketed to 1e-10. ``binding`` names the constraint.
    """

    order: int
    bound: sympy.Expr
    binding: str

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"order": self.order, "binding": self.binding, **_exact_dict(self.bound)}

    def _display_summary(self) -> str:
        return f"order {self.order}: u = {to_text(self.bound)} ~ {float(self.bound):.10g}"

    def _display_table(self) -> Table:
        return Table([("order", self.order), ("bound u", self.bound),
                      ("as float", float(self.bound)), ("binding constraint", self.binding)])


def _ratio_model(b: Mask) -> tuple[list[sympy.Expr], list[sympy.Symbol]]:
    """New differences D'_{m i + r}, r = 0..m, divided by D_i, as functions of the ratios."""
    m = b.arity
    rules = b.rules()
    needed = set()
    for r in range(m):
        needed |= set(rules[r])
    needed |= {offset + 1 for offset in rules[0]}  # D'_{m(i+1)} for the last ratio
    lo, hi = min(needed), max(needed)
    qs = [sympy.Symbol(f"q{j}") for j in range(lo, hi)]  # q_j = D_{j+1}/D_j (relative)

    def relative(offset: int) -> sympy.Expr:  # D_{i+offset} / D_i
        value = sympy.Integer(1)
        if offset > 0:
            for j in range(0, offset):
                value *= qs[j - lo]
        else:
            for j in range(offset, 0):
                value /= qs[j - lo]
        return value

    outputs = []
    for r in range(m + 1):
        rule = rules[r % m]
        shift = r // m
        outputs.append(sympy.Add(*[c * relative(offset + shift) for offset, c in rule.items()]))
    return outputs, qs


def _invariance_constraints(b: Mask) -> list[tuple[str, Any, Any]]:
    outputs, qs = _ratio_model(b)
    funcs = []
    for r, out in enumerate(outputs):
        funcs.append((f"D'_{r} > 0", sympy.lambdify(qs, out, "numpy"), out))
    ratios = []
    for r in range(len(outputs) - 1):
        expr = outputs[r + 1] / outputs[r]
        ratios.append((f"q'_{r}", sympy.lambdify(qs, expr, "numpy"), expr))
    return [("positive", *f) for f in funcs] + [("ratio", *f) for f in ratios], qs


def _vertices(u: float, count: int) -> np.ndarray:
    corners = np.array(list(itertools.product((1.0 / u, u), repeat=count)))
    return corners.reshape(-1, count) if count else np.ones((1, 0))


def _violations(constraints, qs, u: float) -> list[tuple[str, np.ndarray]]:
    bad = []
    verts = _vertices(u, len(qs))
    for kind, name, func, _expr in constraints:
        values = np.asarray(func(*verts.T), dtype=np.float64) * np.ones(len(verts))
        if kind == "positive":
            idx = np.nonzero(values <= 0)[0]
        else:
            idx = np.nonzero((values > u * (1 + 1e-13)) | (values < (1 - 1e-13) / u))[0]
        bad.extend((name, verts[i]) for i in idx)
    return bad


def induction_bound(scheme: Scheme | Mask | str, order: int = 1,
                    search_max: float = 1e4) -> InductionBound:
    """The largest ratio bound the paper's induction proves for this scheme.

    ``order=1`` is monotonicity (ratios of first differences), ``order=2`` convexity
    (ratios of second differences, equidistant data).

    Examples
    --------
    >>> b = induction_bound("tan-wang-shi-2017-four-point", order=2)
    >>> b.bound
    2*sqrt(646)/15 + 53/15
    """
    mask = as_mask(scheme)
    order = _order(order)
    search_max = check_real(search_max, "search_max", lo=1.0, hi=1e12, error=ShapeDataError)
    b = difference_mask(mask, order)
    constraints, qs = _invariance_constraints(b)
    if _violations(constraints, qs, 1.0):
        return InductionBound(order, sympy.Integer(0), "fails already at u = 1")
    lo, hi = 1.0, 1.0
    while hi < search_max:
        hi = min(hi * 1.25, search_max)
        if _violations(constraints, qs, hi):
            break
        lo = hi
    else:
        return InductionBound(order, sympy.oo, f"holds up to u = {search_max:g}")
    for _ in range(200):
        if hi - lo <= 1e-12 * hi:
            break
        mid = 0.5 * (lo + hi)
        if _violations(constraints, qs, mid):
            hi = mid
        else:
            lo = mid
    name, vertex = _violations(constraints, qs, hi)[0]
    return InductionBound(order, _solve_exactly(constraints, qs, name, vertex, hi, lo), name)


def _solve_exactly(constraints, qs, name, vertex, hi, lo) -> sympy.Expr:
    """The algebraic number where the binding vertex constraint becomes active."""
    u = sympy.Symbol("u", positive=True)
    expr = next(e for _k, n, _f, e in constraints if n == name)
    subs = {q: (u if v > 1 else 1 / u) for q, v in zip(qs, vertex, strict=True)}
    at_vertex = sympy.together(expr.xreplace(subs))
    candidates = [sympy.numer(at_vertex)]
    if name.startswith("q'"):
        candidates = [sympy.numer(sympy.together(at_vertex - u)),
                      sympy.numer(sympy.together(at_vertex * u - 1))]
    best = None
    for poly in candidates:
        try:
            roots = sympy.Poly(sympy.expand(poly), u).real_roots()
        except sympy.PolynomialError:
            continue
        for root in roots:
            value = float(root)
            if lo - 1e-8 <= value <= hi + 1e-8 and (best is None or
                                                    abs(value - hi) < abs(float(best) - hi)):
                best = root
    if best is None:
        return sympy.Float(lo, 15)
    return sympy.nsimplify(sympy.radsimp(best)) if best.is_algebraic else best


# what actually happens ------------------------------------------------------------------

@dataclass(frozen=True, repr=False)
class Verification(Display):
    """Shape preserved at every level of a refinement, or the first violation.

    ``checked_range`` is the x interval spanned by the points checked at the last level and
    ``data_range`` that of the data; :attr:`coverage` is the fraction of the data range the
    last level checked (a window that shrinks with the levels shows up here).
    """

    property: str
    levels: int
    exact: bool
    preserved: bool
    first_violation: tuple[int, int, float] | None  # (level, index, value)
    points_per_level: tuple[int, ...]
    boundary: str = "linear"
    checked_range: tuple[float, float] | None = None
    data_range: tuple[float, float] | None = None

    @property
    def coverage(self) -> float | None:
        """Fraction of the data's x range covered by the points checked at the last level."""
        if self.checked_range is None or self.data_range is None:
            return None
        lo, hi = sorted(self.data_range)
        a, b = sorted(self.checked_range)
        width = hi - lo
        return max(0.0, min(b, hi) - max(a, lo)) / width if width > 0 else None

    def extent(self) -> str:
        """``checked x in [a, b] = P% of the data range, N points at level K``."""
        if self.checked_range is None or self.coverage is None:
            return f"{self.points_per_level[-1]} points at level {self.levels}"
        a, b = sorted(self.checked_range)
        return (f"checked x in [{a:.6g}, {b:.6g}] = {100 * self.coverage:.3g}% of the data "
                f"range, {self.points_per_level[-1]} points at level {self.levels}")

    def __str__(self) -> str:
        if self.preserved:
            outcome = "preserved at every level"
        else:
            level, index, value = self.first_violation  # type: ignore[misc]
            outcome = f"violated first at level {level}, index {index} (value {value:.6g})"
        mode = "exact" if self.exact else "float"
        return (f"{self.property} {outcome} ({self.levels} levels, {mode}, {self.boundary} "
                f"ends; {self.extent()})")

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"property": self.property, "levels": self.levels, "exact": self.exact,
                "preserved": self.preserved,
                "first_violation": None if self.first_violation is None else {
                    "level": self.first_violation[0], "index": self.first_violation[1],
                    "value": self.first_violation[2]},
                "points_per_level": list(self.points_per_level),
                "boundary": self.boundary,
                "checked_range": None if self.checked_range is None
                else list(self.checked_range),
                "data_range": None if self.data_range is None else list(self.data_range),
                "coverage": self.coverage}

    def _display_summary(self) -> str:
        what = "preserved" if self.preserved else f"violated at {self.first_violation}"
        return f"{self.property} {what} over {self.levels} levels" + (
            " (exact)" if self.exact else " (floats)")

    def _display_table(self) -> Table:
        bad = self.first_violation
        return Table([("property", self.property), ("preserved", self.preserved),
                      ("levels", self.levels), ("exact arithmetic", self.exact),
                      ("first violation (level, index, value)", bad),
                      ("points per level", ", ".join(map(str, self.points_per_level)))])


def _exact_ghosts(points: list[list[Fraction]], left: int, right: int,
                  boundary: str) -> list[list[Fraction]]:
    """The polygon with ghost points, as :mod:`subdiv.plan` defines them, in fractions."""
    if boundary == "interior" or (left == 0 and right == 0):
        return points

    def combine(a: list[Fraction], b: list[Fraction], wa: int, wb: int) -> list[Fraction]:
        return [wa * x + wb * y for x, y in zip(a, b, strict=True)]

    first, last = points[0], points[-1]
    if boundary == "reflect":  # 2 p_0 - p_g
        lefts = [combine(first, points[g], 2, -1) for g in range(left, 0, -1)]
        rights = [combine(last, points[-1 - g], 2, -1) for g in range(1, right + 1)]
    else:  # p_0 - g (p_1 - p_0)
        lefts = [combine(first, points[1], 1 + g, -g) for g in range(left, 0, -1)]
        rights = [combine(last, points[-2], 1 + g, -g) for g in range(1, right + 1)]
    return [*lefts, *points, *rights]


def _exact_levels(mask: Mask, points: list[list[Fraction]], levels: int,
                  boundary: str) -> list[list[list[Fraction]]]:
    plan = make_plan(mask, len(points), levels, closed=False, boundary=boundary)
    coeffs = [(e, c) for e, c in zip(range(mask.start, mask.stop + 1), mask.to_fractions(),
                                      strict=True) if c]
    m = mask.arity
    out = [points]
    current = points
    for level in plan.levels:
        ext = _exact_ghosts(current, level.ghost_left, level.ghost_right, boundary)
        ext_first = level.in_first - level.ghost_left
        nxt = []
        for i in range(level.out_first, level.out_first + level.out_count):
            acc = [Fraction(0)] * len(current[0])
            for e, c in coeffs:
                if (i - e) % m == 0:
                    row = ext[(i - e) // m - ext_first]
                    acc = [a + c * p for a, p in zip(acc, row, strict=True)]
            nxt.append(acc)
        out.append(nxt)
        current = nxt
    return out


def _float_levels(mask: Mask, points: np.ndarray, levels: int,
                  boundary: str) -> list[np.ndarray]:
    from subdiv.refinement.refine import refine

    return [points] + [refine(mask, points, k, closed=False, boundary=boundary)
                       for k in range(1, levels + 1)]


VERIFY_MAX_POINTS = 10**7
"""Most points :func:`verify` computes at the last level (10^5 with ``exact=True``)."""


def verify(scheme: SchemeLike, x: Any, f: Any, levels: int = 6,
           prop: str = "monotone", exact: bool = False,
           boundary: str = "linear") -> Verification:
    """Refine the curve (x_i, f_i) and check the shape at every level.

    ``boundary`` is the open-polygon mode of :mod:`subdiv.refinement.plan`. The default,
    ``"linear"``, checks the whole extent of the data: ghost points continue the end
    segments, so they add no shape of their own (their first differences repeat the end
    difference, their second differences are 0) and whatever violation is found comes from
    the scheme. ``"reflect"`` also covers the whole extent, but its point-reflected ghosts
    turn convex data concave beyond the ends, which can show a violation the data do not
    cause. ``"interior"`` checks only the points the data determine, a window that narrows
    at each level: the report's :meth:`Verification.extent` says how much was checked.
    ``prop`` is ``"monotone"`` (x and f strictly monotone, the direction of the data) or
    ``"convex"`` (slopes strictly increasing: the piecewise-linear interpolant is strictly
    convex).

    Examples
    --------
    >>> v = verify("tan-wang-shi-2017-four-point", [0, 1, 2, 3, 4, 5], [0, 1, 4, 9, 16, 25],
    ...            levels=3, prop="convex", exact=True)
    >>> v.preserved, v.first_violation
    (True, None)
    >>> v.extent()
    'checked x in [0.0625, 4.9375] = 97.5% of the data range, 40 points at level 3'
    """
    from subdiv.refinement.plan import BOUNDARY_MODES

    prop = check_choice(prop, "prop", ("monotone", "convex"), ShapeDataError)
    boundary = check_choice(boundary, "boundary", BOUNDARY_MODES, ShapeDataError)
    exact = check_bool(exact, "exact", ShapeDataError)
    levels = check_int(levels, "levels", lo=0, hi=40, error=ShapeDataError)
    mask = as_mask(scheme)
    xs, fs = _as_data(x, f, minimum=3)
    cap = 10**5 if exact else VERIFY_MAX_POINTS
    if xs.size * mask.arity ** levels > cap:  # the plan's sizes are cheap to compute
        size = make_plan(mask, xs.size, levels, closed=False, boundary=boundary).sizes[-1]
        if size > cap:
            raise MemoryBudgetError(f"{levels} level(s) would check about {size:,} points, "
                                    f"more than {cap:,}; use fewer levels")
    if exact:
        pts = [[Fraction(a), Fraction(b)] for a, b in zip(xs.tolist(), fs.tolist(),
                                                          strict=True)]
        rows = [np.array(level, dtype=object)
                for level in _exact_levels(mask, pts, levels, boundary)]
    else:
        rows = _float_levels(mask, np.column_stack([xs, fs]), levels, boundary)
    direction = 1 if fs[-1] > fs[0] else -1
    xdir = 1 if xs[-1] > xs[0] else -1
    counts = tuple(len(r) for r in rows)
    last = rows[-1][:, 0]
    extent = {"boundary": boundary,
              "checked_range": (float(min(last)), float(max(last))) if len(last) else None,
              "data_range": (float(xs.min()), float(xs.max()))}
    for k, level in enumerate(rows):
        dx = np.diff(level[:, 0]) * xdir
        df = np.diff(level[:, 1]) * direction
        if prop == "monotone":
            test = np.concatenate([dx, df])
            bad = np.nonzero(test <= 0)[0]
            if bad.size:
                i = int(bad[0]) % len(dx)
                value = float(df[i] if df[i] <= 0 else dx[i])
                return Verification(prop, levels, exact, False, (k, i, value), counts,
                                    **extent)
        else:
            slopes = np.diff(level[:, 1]) / np.diff(level[:, 0])
            ds = np.diff(slopes) * xdir
            bad = np.nonzero(ds <= 0)[0]
            if bad.size:
                i = int(bad[0])
                return Verification(prop, levels, exact, False, (k, i + 1, float(ds[i])),
                                    counts, **extent)
    return Verification(prop, levels, exact, True, None, counts, **extent)


@dataclass(frozen=True, repr=False)
class PreservationBound(Display):
    """Estimated largest ratio bound under which refinement keeps differences positive."""

    order: int
    estimate: float
    levels: int
    max_period: int
    worst_pattern: tuple[float, ...] | None
    induction: InductionBound
    paper: sympy.Expr | None

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"order": self.order, "estimate": self.estimate, "levels": self.levels,
                "max_period": self.max_period,
                "worst_pattern": None if self.worst_pattern is None
                else list(self.worst_pattern),
                "induction_bound": self.induction.to_dict(),
                "paper_bound": None if self.paper is None else _exact_dict(self.paper)}

    def __str__(self) -> str:
        what = "monotonicity" if self.order == 1 else "convexity"
        paper = "" if self.paper is None else f", paper {float(self.paper):.6g}"
        return (f"{what}: preserved up to ratio bound ~{self.estimate:.6g} "
                f"(periodic patterns up to period {self.max_period}, {self.levels} levels); "
                f"induction proves {float(self.induction.bound):.6g}{paper}")

    def _display_summary(self) -> str:
        return (f"order {self.order}: ~{self.estimate:.6g}, "
                f"induction {float(self.induction.bound):.6g}")

    def _display_table(self) -> Table:
        return Table([("order", self.order), ("estimate", self.estimate),
                      ("levels", self.levels), ("longest period", self.max_period),
                      ("worst pattern", self.worst_pattern),
                      ("induction bound", self.induction.bound),
                      ("paper bound", self.paper)], note=str(self))


def _patterns(u: float, max_period: int) -> list[np.ndarray]:
    seen, out = set(), []
    for period in range(1, max_period + 1):
        for signs in itertools.product((-1, 1), repeat=period):
            key = min(signs[k:] + signs[:k] for k in range(period))  # up to rotation
            if key in seen:
                continue
            seen.add(key)
            out.append(np.array([u if s > 0 else 1.0 / u for s in signs]))
    return out


def _pattern_survives(b: Mask, ratios: np.ndarray, levels: int) -> bool:
    from subdiv.refinement.refine import refine

    # A stretch of the bi-infinite difference sequence whose ratios repeat `ratios`: about
    # 24 differences, fewer when the sequence grows so fast that floats would overflow.
    period = len(ratios)
    log_growth = abs(float(np.sum(np.log(ratios))))
    reps = math.ceil(24 / period)
    if log_growth > 0:
        reps = max(1, min(reps, int(600 / log_growth)))
    logs = np.concatenate([[0.0], np.cumsum(np.log(np.tile(ratios, reps)))[:-1]])
    D = np.exp(logs - logs.mean())[:, None]
    try:
        with warnings.catch_warnings():  # b is a difference scheme: not normalised, by design
            warnings.simplefilter("ignore", SubdivWarning)
            out = refine(b, D, levels, closed=False, boundary="interior")
    except SubdivError:  # too short for that many levels: treat as inconclusive
        return True
    return bool(np.all(out > 0))


def preservation_bound(scheme: Scheme | Mask | str, order: int = 1, levels: int = 8,
                       max_period: int = 6, search_max: float = 1e3) -> PreservationBound:
    """Search extreme ratio patterns for the largest ratio bound that keeps
    k-th differences positive under refinement (``order`` 1: monotonicity, 2: convexity).

    The patterns are all periodic sequences of ratios taking the extreme values
    ``u`` and ``1/u`` with period up to ``max_period``; each is refined ``levels`` times
    with the difference scheme. This is an estimate from above of the true bound (a
    pattern outside the search could fail earlier) and is reported as such, beside the
    induction bound and, for scheme (5), the paper's bound.

    Examples
    --------
    >>> p = preservation_bound("tan-wang-shi-2017-four-point", order=1, levels=5,
    ...                        max_period=3)
    >>> p.estimate > float(PAPER_MONOTONE_BOUND)
    True
    """
    mask = as_mask(scheme)
    order = _order(order)
    levels = check_int(levels, "levels", lo=1, hi=12, error=ShapeDataError)
    max_period = check_int(max_period, "max_period", lo=1, hi=12, error=ShapeDataError)
    search_max = check_real(search_max, "search_max", lo=1.0, hi=1e12, error=ShapeDataError)
    b = difference_mask(mask, order)

    def survives(u: float) -> tuple[bool, np.ndarray | None]:
        for pattern in _patterns(u, max_period):
            if not _pattern_survives(b, pattern, levels):
                return False, pattern
        return True, None

    lo, hi, worst = 1.0, 1.0, None
    while hi < search_max:
        hi = min(hi * 1.5, search_max)
        ok, pattern = survives(hi)
        if not ok:
            worst = pattern
            break
        lo = hi
    else:
        lo = search_max
    if worst is not None:
        for _ in range(60):
            if hi - lo <= 1e-9 * hi:
                break
            mid = 0.5 * (lo + hi)
            ok, pattern = survives(mid)
            if ok:
                lo = mid
            else:
                hi, worst = mid, pattern
    paper = None
    if _is_paper_four_point(mask):
        paper = PAPER_MONOTONE_BOUND if order == 1 else PAPER_CONVEX_BOUND
    worst_t = None if worst is None else tuple(float(v) for v in worst)
    return PreservationBound(order, lo, levels, max_period, worst_t,
                             induction_bound(mask, order), paper)
