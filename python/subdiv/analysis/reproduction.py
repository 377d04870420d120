r"""Polynomial generation and reproduction (Conti-Hormann), symmetry, support, interpolation.

For an m-ary mask with symbol ``a(z)`` and ``sigma(z) = 1 + z + ... + z^{m-1}``:

* **Generation degree** g: the scheme maps polynomial data of degree <= g to polynomial
  limits of the same degree iff ``sigma(z)^{g+1}`` divides ``a(z)`` (with ``a(1) = m``).
* **Shift** ``tau = a'(1) / m`` (Conti and Hormann). Control point j then sits at
  parameter ``j`` and point i of level k at ``(i + mu)/m^k - mu`` with
  ``mu = tau / (m - 1)`` (the grid shift of :meth:`subdiv.mask.Mask.grid_shift`).
* **Reproduction degree** d <= g: the limit of samples of a polynomial of degree <= d at
  those parameters is the polynomial itself iff, for ``j = 0 .. d``,

      a^{(j)}(1) = m * tau (tau - 1) ... (tau - j + 1)     (derivatives in z),

  (Conti and Hormann 2011, for any arity; ``j = 0`` is ``a(1) = m``, ``j = 1`` holds by
  the definition of tau).
* **Approximation order** ``d + 1`` for a convergent scheme reproducing degree d.
* The **basic limit function** (``p^0 = delta``) is supported on
  ``[start/(m-1), stop/(m-1)]`` in the coordinates where ``phi(x) = sum a_i phi(mx - i)``,
  i.e. ``[start/(m-1) - mu, stop/(m-1) - mu]`` around its control point on the parameter
  line.

For a family, each condition is a polynomial in the parameters; the values where a degree
jumps are solved exactly with sympy.

Examples
--------
>>> from subdiv.core.catalog import scheme
>>> r = reproduction_report(scheme("wang-li-2018"))
>>> r.generation_degree, r.reproduction_degree
(3, 1)
>>> [str(j) for j in r.jumps]
['reproduction degree 3 at t = 0', 'generation degree 5 at t = 1/2', ...]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import sympy

from subdiv.analysis.errors import AnalysisError
from subdiv.core._checks import check_int
from subdiv.core.budget import check_symbolic_size, symbolic
from subdiv.core.convert import SchemeLike, as_mask
from subdiv.core.display import Display, Table, one_line
from subdiv.core.mask import Mask, Z
from subdiv.core.parse import to_text
from subdiv.core.scheme import Scheme

__all__ = ["Jump", "ReproductionReport", "reproduction_conditions", "reproduction_report"]

MAX_DEGREE = 32
"""Highest degree examined."""


def _poly(mask: Mask) -> sympy.Expr:
    return sympy.expand(sum(c * Z**i for i, c in enumerate(mask.coefficients)))


def _generation_conditions(mask: Mask, degree: int) -> list[sympy.Expr]:
    """Expressions vanishing iff sigma^{degree+1} divides a(z) (and a(1) = m)."""
    m = mask.arity
    sigma = sum(Z**i for i in range(m))
    gens = [Z, *[sympy.Symbol(p) for p in mask.parameters]]
    rem = sympy.rem(sympy.Poly(_poly(mask), *gens), sympy.Poly(sigma**(degree + 1), *gens))
    conds = [sympy.expand(c) for c in sympy.Poly(rem.as_expr(), Z).all_coeffs()]
    conds.append(sympy.expand(sum(mask.coefficients) - m))
    return [c for c in conds if c != 0]


def tau_of(mask: Mask) -> sympy.Expr:
    """The Conti-Hormann shift ``tau = a'(1)/m`` (depends on the mask's start).

    Examples
    --------
    >>> tau_of(Mask.from_text("[1, 3, 3, 1]/4"))
    1/2
    """
    return sympy.expand(sum((e * c for e, c in mask.items()), sympy.Integer(0)) / mask.arity)


def _reproduction_conditions(mask: Mask, degree: int) -> list[sympy.Expr]:
    m = mask.arity
    tau = tau_of(mask)
    sym = mask.symbol()
    conds = []
    for j in range(degree + 1):
        lhs = sympy.diff(sym, Z, j).subs(Z, 1)
        rhs = m * sympy.prod([tau - h for h in range(j)]) if j else sympy.Integer(m)
        d = sympy.expand(lhs - rhs)
        if d != 0:
            conds.append(d)
    return conds


def reproduction_conditions(mask: SchemeLike, degree: int) -> list[sympy.Expr]:
    """All polynomial conditions (== 0) for reproducing polynomials of this degree.

    Examples
    --------
    >>> reproduction_conditions(Mask.from_text("[1, 4, 6, 4, 1]/8"), 1)
    []
    """
    mask = as_mask(mask, bound=False)
    degree = check_int(degree, "degree", lo=0, hi=MAX_DEGREE, error=AnalysisError)
    return _generation_conditions(mask, degree) + _reproduction_conditions(mask, degree)


def _degree(mask: Mask, conditions: Any) -> int:
    d = -1
    while d < MAX_DEGREE and not conditions(mask, d + 1):
        d += 1
    return d


@dataclass(frozen=True)
class Jump:
    """A parameter value (or relation) where a degree is higher than generically."""

    what: str
    degree: int
    values: tuple[tuple[str, sympy.Expr], ...]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (exact values as text, floats beside)."""
        return {"what": self.what, "degree": self.degree,
                "at": {k: to_text(v) for k, v in self.values},
                "at_float": {k: float(v) if v.is_number else None for k, v in self.values}}

    def __str__(self) -> str:
        at = ", ".join(f"{k} = {to_text(v)}" for k, v in self.values)
        return f"{self.what} degree {self.degree} at {at}"


def _jumps(mask: Mask, what: str, conditions: Any, generic: int, depth: int = 0
           ) -> list[Jump]:
    if not mask.parameters or depth > 3:
        return []
    conds = conditions(mask, generic + 1)
    if not conds:
        return []
    params = [sympy.Symbol(p) for p in mask.parameters]
    try:
        sols = sympy.solve(conds, params, dict=True)
    except (NotImplementedError, ValueError):
        return []
    out = []
    for sol in sols:
        if any(not v.is_real for v in sol.values() if v.is_number):
            continue
        special = mask.subs({str(k): v for k, v in sol.items() if not v.free_symbols}) \
            if all(not v.free_symbols for v in sol.values()) else None
        if special is None:
            continue
        deg = _degree(special, conditions)
        out.append(Jump(what, deg, tuple((str(k), v) for k, v in sorted(
            sol.items(), key=lambda kv: str(kv[0])))))
    return out


@dataclass(frozen=True, repr=False)
class ReproductionReport(Display):
    """Generation, reproduction, approximation order, symmetry, support, interpolation."""

    label: str
    arity: int
    generation_degree: int
    reproduction_degree: int
    tau: sympy.Expr
    grid_shift: sympy.Expr
    approximation_order: int
    interpolatory: bool | None
    symmetric: bool
    support: tuple[sympy.Expr, sympy.Expr]
    jumps: tuple[Jump, ...] = field(default=())
    special_symmetric: tuple[tuple[tuple[str, sympy.Expr], ...], ...] = field(default=())

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"generation_degree": self.generation_degree,
                "reproduction_degree": self.reproduction_degree,
                "tau": to_text(self.tau), "grid_shift": to_text(self.grid_shift),
                "approximation_order": self.approximation_order,
                "interpolatory": self.interpolatory, "symmetric": self.symmetric,
                "basic_limit_support": [to_text(s) for s in self.support],
                "jumps": [j.to_dict() for j in self.jumps],
                "symmetric_at": [{k: to_text(v) for k, v in s}
                                 for s in self.special_symmetric]}

    def __str__(self) -> str:
        kind = {True: "interpolatory", False: "approximating",
                None: "interpolatory for some parameter values"}[self.interpolatory]
        if self.generation_degree < 0:  # the sum rules fail: tau and degrees say nothing
            degrees = "generates no polynomials (the sum rules fail)"
        else:
            degrees = (f"generates degree {self.generation_degree}, reproduces degree "
                       f"{self.reproduction_degree} (tau = {one_line(to_text(self.tau), 80)})")
        lines = [f"{self.label}: {degrees}, "
                 f"approximation order {self.approximation_order}; {kind}; "
                 f"{'symmetric' if self.symmetric else 'not symmetric'}; basic limit "
                 f"function on [{to_text(self.support[0])}, {to_text(self.support[1])}]"]
        lines += [f"  {j}" for j in self.jumps]
        return "\n".join(lines)

    def _display_summary(self) -> str:
        return (f"{self.label}: generates {self.generation_degree}, reproduces "
                f"{self.reproduction_degree}, approximation order {self.approximation_order}")

    def _display_title(self) -> str:
        return f"{self.label}: polynomial generation and reproduction"

    def _display_table(self) -> Table:
        kind = str(self).split("; ")[1]
        rows = [("generation degree", self.generation_degree),
                ("reproduction degree", self.reproduction_degree), ("tau", self.tau),
                ("grid shift", self.grid_shift),
                ("approximation order", self.approximation_order), ("kind", kind),
                ("symmetric", self.symmetric),
                ("basic limit function on", f"[{to_text(self.support[0])}, "
                                            f"{to_text(self.support[1])}]")]
        return Table(rows + [("higher", str(j)) for j in self.jumps])


def _symmetry(mask: Mask) -> tuple[bool, tuple[tuple[tuple[str, sympy.Expr], ...], ...]]:
    c = mask.coefficients
    conds = [sympy.expand(x - y) for x, y in zip(c, reversed(c), strict=True)]
    conds = [d for d in conds if d != 0]
    if not conds:
        return True, ()
    if not mask.parameters:
        return False, ()
    try:
        sols = sympy.solve(conds, [sympy.Symbol(p) for p in mask.parameters], dict=True)
    except (NotImplementedError, ValueError):
        return False, ()
    return False, tuple(tuple((str(k), v) for k, v in s.items()) for s in sols)


@symbolic("checking polynomial generation and reproduction")
def reproduction_report(scheme: Scheme | Mask | str) -> ReproductionReport:
    """Generation and reproduction degrees and related facts, exactly.

    For a family with free parameters the degrees are the generic ones and ``jumps`` lists
    the parameter values where they are higher.

    Examples
    --------
    >>> from subdiv.core.catalog import scheme
    >>> r = reproduction_report(scheme("four-point", w="1/16"))
    >>> r.reproduction_degree, r.approximation_order, r.interpolatory
    (3, 4, True)
    """
    mask = as_mask(scheme, bound=False)
    check_symbolic_size(mask.coefficients, "checking polynomial reproduction")
    label = scheme.label if isinstance(scheme, Scheme) else (
        scheme if isinstance(scheme, str) else "custom")
    gen = _degree(mask, _generation_conditions)
    rep = _degree(mask, reproduction_conditions)
    jumps = _jumps(mask, "generation", _generation_conditions, gen)
    jumps += _jumps(mask, "reproduction", reproduction_conditions, rep)
    jumps.sort(key=lambda j: (float(j.values[0][1]) if j.values and j.values[0][1].is_number
                              else 0.0, j.what))
    m = mask.arity
    shift = mask.grid_shift()
    sym, special = _symmetry(mask)
    interp = scheme.is_interpolatory if isinstance(scheme, Scheme) else \
        Scheme(mask).is_interpolatory
    support = (sympy.Rational(mask.start, m - 1), sympy.Rational(mask.stop, m - 1))
    return ReproductionReport(label, m, gen, rep, tau_of(mask), shift,
                              rep + 1 if gen >= 0 else 0, interp, sym, support,
                              tuple(jumps), special)
