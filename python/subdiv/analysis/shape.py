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

This module holds the data checks (question 1); the induction argument is in
:mod:`.shape_induction` and the verification by refinement in :mod:`.shape_verify` (their
names are importable from here too).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import sympy

from subdiv.analysis.shape_induction import (
    InductionBound,
    _exact_dict,
    difference_mask,
    induction_bound,
)
from subdiv.core.convert import as_mask
from subdiv.core.display import Display, Table
from subdiv.core.errors import ShapeDataError
from subdiv.core.mask import Mask
from subdiv.core.scheme import Scheme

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

# the verification by refinement (:mod:`.shape_verify`), which imports this module: loaded
# on first use (PEP 562)
_LATER: dict[str, str] = dict.fromkeys(
    ("PreservationBound", "VERIFY_MAX_POINTS", "Verification", "preservation_bound",
     "verify"), "subdiv.analysis.shape_verify")


def __getattr__(name: str) -> Any:
    if name in _LATER:
        import importlib

        value = getattr(importlib.import_module(_LATER[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    """The public names (``__all__``, those loaded on first use) and the dunders: not the
    imports (``np``, ``Any``) a module's globals also hold."""
    dunders = {n for n in globals() if n.startswith("__") and n.endswith("__")}
    return sorted(set(__all__) | set(_LATER) | dunders)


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


if TYPE_CHECKING:  # static checkers see the names loaded on first use
    from subdiv.analysis.shape_verify import (
        PreservationBound,
        Verification,
        preservation_bound,
        verify,
    )
