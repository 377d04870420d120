"""Exact masks: Laurent polynomials a(z) = sum_i a_i z^i of an m-ary subdivision scheme.

Convention (used everywhere in subdiv): one refinement step of arity ``m`` maps control
points ``p^k`` to

    p^{k+1}_i = sum_j a_{i - m j} p^k_j .

So the rule for the points ``p^{k+1}_{m i + r}`` (``r = 0 .. m-1``) reads
``p^{k+1}_{m i + r} = sum_l a_{r - m l} p^k_{i + l}``; its coefficients form the r-th
*sub-mask*. The symbol is ``a(z) = sum_i a_i z^i``. A convergent scheme has every sub-mask
summing to 1 (the sum rules), equivalently ``a(z)`` divisible by ``1 + z + ... + z^{m-1}``
with ``a(1) = m``.

Coefficients are exact (sympy rationals, algebraic numbers, or expressions in named
parameters); floats appear only when the caller supplies floats.

Examples
--------
>>> from subdiv.core.mask import Mask
>>> dubuc = Mask(["-1/16", 0, "9/16", 1, "9/16", 0, "-1/16"], start=-3)
>>> dubuc.sum_rules()
(1, 1)
>>> dubuc.symbol()
-z**3/16 + 9*z/16 + 1 + 9/(16*z) - 1/(16*z**3)
"""

from __future__ import annotations

import math
import sys
from collections.abc import Iterable, Mapping, Sequence
from fractions import Fraction
from numbers import Integral
from typing import Any

import mpmath
import numpy as np
import sympy

from subdiv.core._checks import check_int, check_names
from subdiv.core.errors import MaskError, ParameterError, ParseError, WorkLimitError
from subdiv.core.parse import (
    MAX_EXPANSION_TERMS,
    MAX_NUMBER_BITS,
    expansion_terms,
    parse_expression,
    parse_number,
    to_text,
)
from subdiv.core.rational_mask import MaskLayout

__all__ = ["MAX_MASK_ARITY", "MAX_MASK_SPAN", "MAX_MASK_START", "Mask", "bound_value",
           "exact_value", "to_coefficient"]

MAX_MASK_START = 2**31 - 1
"""Largest absolute exponent of a mask's first coefficient (``start``, ``offset``): far
beyond any real mask, and small enough that index arithmetic fits in 64-bit integers."""
MAX_MASK_ARITY = 65_536
"""Largest arity m of a mask: the refinement kernel's cap, and small enough that the m
sub-masks (``rules()``, ``submask_sums()``) are cheap to list."""
MAX_MASK_SPAN = 100_000
"""Most coefficients a mask built from sparse rules may span (zeros included)."""
_NOT_FINITE = (sympy.nan, sympy.zoo, sympy.oo, -sympy.oo)

Z = sympy.Symbol("z")
"""The indeterminate of every symbol a(z)."""

Value = str | int | Fraction | float | sympy.Expr


def exact_value(value: Value) -> sympy.Expr:
    """Convert a parameter value to sympy: text and rationals exactly, floats as floats.

    Parameters
    ----------
    value : str, int, Fraction, float or sympy.Expr
        ``"2/5"``, ``"sqrt(2)/4"`` and ``Fraction(2, 5)`` are exact; ``0.25`` stays a float.

    Examples
    --------
    >>> exact_value("2/5"), exact_value(0.25)
    (2/5, 0.25000000000000000)
    """
    if isinstance(value, bool):
        raise ParameterError(f"a parameter value cannot be a bool ({value!r})")
    if isinstance(value, str):
        parsed = parse_number(value)
        _check_real_finite(parsed, f"the value {_brief(value)!r}", ParameterError)
        return parsed
    if isinstance(value, Integral):
        _check_bits(int(value), 1)
        return sympy.Integer(int(value))
    if isinstance(value, Fraction):
        _check_bits(value.numerator, value.denominator)
        return sympy.Rational(value.numerator, value.denominator)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise ParameterError(f"a parameter value must be finite, got {value!r}")
        return sympy.Float(float(value), 17)  # a plain float: sympy converts numpy slowly
    if isinstance(value, sympy.Expr):
        if value.free_symbols:
            raise ParameterError(f"a parameter value must be a constant, got {value}")
        if isinstance(value, sympy.Rational):
            _check_bits(int(value.p), int(value.q))
        _check_real_finite(value, "the value", ParameterError)
        return value
    raise ParameterError(
        f"unsupported parameter value {value!r} of type {type(value).__name__}; "
        "use text such as '1/16', an int, a Fraction, a float or a sympy number"
    )


def bound_value(name: str, value: Value) -> sympy.Expr:
    """:func:`exact_value` for parameter ``name``; an error message names the parameter.

    Examples
    --------
    >>> bound_value("w", "1/16")
    1/16
    """
    try:
        return exact_value(value)
    except ParseError as err:
        raise ParameterError(f"parameter {name}: {err}") from None
    except (ParameterError, WorkLimitError) as err:
        raise type(err)(f"parameter {name}: {err}") from None


def _check_bits(numerator: int, denominator: int) -> None:
    bits = max(abs(numerator).bit_length(), abs(denominator).bit_length())
    if bits > MAX_NUMBER_BITS:
        raise ParameterError(f"a parameter value has a {bits}-bit numerator or denominator; "
                             f"at most {MAX_NUMBER_BITS} bits allowed")


def _check_real_finite(value: sympy.Expr, what: str,
                       error: type[Exception] = MaskError, expanded: bool = False) -> None:
    """Raise ``error`` unless ``value`` (after canonical expansion) is real and finite.

    Constants are decided exactly where sympy can, else numerically to 30 digits; an
    expression in parameters is refused when it contains ``I``, ``nan`` or an infinity.
    ``expanded`` says ``value`` is canonical already.
    """
    if value.is_Rational:
        return
    if isinstance(value, sympy.Float):  # the common float mask: no sympy queries
        if math.isfinite(_to_float(value, overflow=math.inf)):
            return
        raise error(f"{what} is the float {_brief(value)}, beyond the float range")
    canonical = value if expanded else _canonical(value)
    if canonical.has(*_NOT_FINITE):
        raise error(f"{what} is {_brief(canonical)}, which is not finite "
                    "(a division by zero?)")
    if canonical.has(sympy.I):
        raise error(f"{what} is {_brief(canonical)}, which is not real "
                    "(the square root of a negative number?)")
    if canonical.free_symbols:
        return
    if isinstance(canonical, sympy.Float) and abs(canonical) > sys.float_info.max:
        raise error(f"{what} is the float {_brief(canonical)}, beyond the float range")
    if canonical.is_extended_real is False:
        raise error(f"{what} is {_brief(canonical)}, which is not real")
    if canonical.is_extended_real is None:  # sympy cannot decide: look at 30 digits
        approx = complex(canonical.evalf(30))
        if abs(approx.imag) > 1e-25 * max(1.0, abs(approx)):
            raise error(f"{what} is {_brief(canonical)}, which is not real")


def _to_float(value: sympy.Expr, overflow: float | None = None) -> float:
    """``float(value)`` without sympy's per-call overhead for plain numbers (about 15 us a
    sympy Float otherwise). Beyond the float range: ``overflow``, or OverflowError."""
    try:
        if isinstance(value, sympy.Float):
            return mpmath.libmp.to_float(value._mpf_, strict=True)
        if isinstance(value, sympy.Rational):
            return int(value.p) / int(value.q)  # correctly rounded
        return float(value)
    except OverflowError:
        if overflow is None:
            raise
        return overflow


def _brief(value: sympy.Basic) -> str:
    text = to_text(value)
    return text if len(text) <= 80 else text[:60] + " ..."


def _canonical(expr: sympy.Expr) -> sympy.Expr:
    """Expanded form; rational functions are cancelled. Refuses, before starting, an
    expansion that would build more than :data:`~subdiv.core.parse.MAX_EXPANSION_TERMS`
    terms (:class:`~subdiv.core.errors.WorkLimitError`)."""
    if expr.is_Atom:
        return expr
    if expansion_terms(expr) > MAX_EXPANSION_TERMS:
        raise WorkLimitError(
            f"expanding {_brief(expr)} would build more than {MAX_EXPANSION_TERMS} terms "
            "(a power of a long sum, e.g. (a+b+c+d)^32, or such a value bound into a "
            "parameter); use fewer terms or a lower power"
        )
    expr = sympy.expand(expr)
    if expr.free_symbols and not expr.is_polynomial():  # cancel only rational functions
        expr = sympy.cancel(expr)
        expr = sympy.expand(expr) if expr.is_polynomial() else expr
    return expr


def to_coefficient(value: Any, params: Sequence[str]) -> sympy.Expr:
    """Convert one mask coefficient (text, number or sympy expression) to canonical sympy.

    Examples
    --------
    >>> to_coefficient("1/2 + w", ["w"])
    w + 1/2
    """
    params = check_names(params, "params", error=MaskError)
    if isinstance(value, str):
        return _canonical(parse_expression(value, params))
    if isinstance(value, sympy.Expr):
        unknown = {s.name for s in value.free_symbols} - set(params)
        if unknown:
            raise ParameterError(
                f"coefficient {_brief(value)} uses undeclared names {sorted(unknown)}; "
                f"declared parameters: {list(params)}"
            )
        return _canonical(value)
    if isinstance(value, sympy.Basic):
        raise MaskError(f"coefficient {value!r} is not a sympy expression")
    return exact_value(value)


class Mask(MaskLayout):
    """An exact mask of arity ``m`` (immutable, hashable, exact ``==``).

    Parameters
    ----------
    coefficients : sequence
        ``a_start, a_{start+1}, ...``: text (parsed by :mod:`subdiv.parse`), ints,
        Fractions, floats or sympy expressions.
    start : int
        Exponent of the first coefficient.
    arity : int
        The dilation factor m >= 2.
    params : sequence of str, optional
        Parameter names the coefficients may use. Default: the names found in sympy
        coefficients (text coefficients then may use only those).

    Examples
    --------
    >>> Mask(["-w", 0, "1/2+w", 1, "1/2+w", 0, "-w"], start=-3, params=["w"]).parameters
    ('w',)
    """

    __slots__ = ("_arity", "_coefficients", "_hash", "_memo", "_parameters", "_start")

    def __init__(
        self,
        coefficients: Iterable[Any],
        start: int = 0,
        arity: int = 2,
        params: Sequence[str] | None = None,
    ) -> None:
        if isinstance(arity, bool) or not isinstance(arity, Integral) or arity < 2:
            raise MaskError(f"arity must be an integer >= 2, got {arity!r}")
        if isinstance(coefficients, str | bytes) or not isinstance(coefficients, Iterable):
            raise MaskError("coefficients must be a sequence of numbers or expressions, "
                            f"got {type(coefficients).__name__}")
        if params is not None:
            params = check_names(params, "params", error=MaskError)
        if arity > MAX_MASK_ARITY:
            raise MaskError(f"arity {arity} is above the largest supported, {MAX_MASK_ARITY}")
        if isinstance(start, bool) or not isinstance(start, Integral):
            raise MaskError(f"start must be an integer exponent, got {start!r}")
        if abs(int(start)) > MAX_MASK_START:
            raise MaskError(f"start (the exponent of the first coefficient) is {int(start)}; "
                            f"at most {MAX_MASK_START} in size is allowed")
        if isinstance(coefficients, str):
            raise MaskError("coefficients must be a sequence; parse mask text with "
                            "Mask.from_text or Scheme.from_mask")
        raw = list(coefficients)
        if params is None:
            found: set[str] = set()
            for c in raw:
                if isinstance(c, sympy.Expr):
                    found |= {s.name for s in c.free_symbols}
            params = sorted(found)
        params = list(params)
        coeffs = []
        for position, c in enumerate(raw):
            what = f"coefficient {position} (a_{{{int(start) + position}}})"
            try:
                value = to_coefficient(c, params)
                _check_real_finite(value, what, expanded=True)
            except (WorkLimitError, ParseError) as err:  # say which coefficient
                raise type(err)(f"{what}: {err}") from None
            coeffs.append(value)
        first = next((i for i, c in enumerate(coeffs) if c != 0), None)
        if first is None:
            raise MaskError("a mask needs at least one non-zero coefficient")
        last = max(i for i, c in enumerate(coeffs) if c != 0)
        self._coefficients: tuple[sympy.Expr, ...] = tuple(coeffs[first : last + 1])
        self._start = int(start) + first
        if abs(self._start) > MAX_MASK_START or abs(self.stop) > MAX_MASK_START:
            raise MaskError(f"the mask's exponents {self._start}..{self.stop} exceed "
                            f"{MAX_MASK_START} in size")
        self._arity = int(arity)
        used: set[str] = set()
        for c in self._coefficients:
            used |= {s.name for s in c.free_symbols}
        self._parameters: tuple[str, ...] = tuple(sorted(used))
        self._hash = hash((self._arity, self._start, self._coefficients))
        # Derived values a refinement asks for on every call (masks are immutable).
        self._memo: dict[str, Any] = {}

    # construction ----------------------------------------------------------------------
    @classmethod
    def from_text(
        cls, text: str, start: int | None = None, arity: int = 2, params: Sequence[str] = ()
    ) -> Mask:
        """Parse ``[c0, c1, ...]/d``; ``start`` defaults to centring the mask.

        Examples
        --------
        >>> Mask.from_text("[1, 3, 3, 1]/4").support
        (-1, 2)
        """
        from subdiv.core.parse import parse_mask

        params = check_names(params, "params", error=MaskError)
        coeffs = parse_mask(text, params)
        if start is None:
            start = -((len(coeffs) - 1) // 2)
        return cls(coeffs, start=start, arity=arity, params=params)

    @classmethod
    def from_rules(
        cls,
        rules: Mapping[int, Mapping[int, Any]],
        arity: int,
        params: Sequence[str] | None = None,
    ) -> Mask:
        """Build a mask from sub-mask rules ``rules[r][l]`` = coefficient of ``p_{i+l}``.

        The rule for ``p^{k+1}_{m i + r}`` puts its coefficient of ``p^k_{i+l}`` at
        ``a_{r - m l}``.

        Examples
        --------
        >>> Mask.from_rules({0: {0: 1}, 1: {0: "1/2", 1: "1/2"}}, arity=2).coefficients
        (1/2, 1, 1/2)
        """
        if isinstance(arity, bool) or not isinstance(arity, Integral) or arity < 2:
            raise MaskError(f"arity must be an integer >= 2, got {arity!r}")
        if not isinstance(rules, Mapping):
            raise MaskError("rules must map each residue r to {offset: coefficient}, got "
                            f"{type(rules).__name__}")
        if params is not None:
            params = check_names(params, "params", error=MaskError)
        entries: dict[int, Any] = {}
        for r, rule in rules.items():
            if isinstance(r, bool) or not isinstance(r, Integral) or not 0 <= r < arity:
                raise MaskError(f"rule residue {r!r} is not an integer in 0..{arity - 1}")
            if not isinstance(rule, Mapping):
                raise MaskError(f"the rule for residue {r} must map offsets to "
                                f"coefficients, got {type(rule).__name__}")
            for offset, coeff in rule.items():
                if isinstance(offset, bool) or not isinstance(offset, Integral):
                    raise MaskError(f"rule offsets must be integers, got {offset!r}")
                entries[r - arity * int(offset)] = coeff
        if not entries:
            raise MaskError("no rules given")
        lo, hi = min(entries), max(entries)
        if hi - lo + 1 > MAX_MASK_SPAN:  # checked before the dense list is built
            raise WorkLimitError(f"the rules span {hi - lo + 1} mask coefficients (exponents "
                                 f"{lo}..{hi}); at most {MAX_MASK_SPAN} allowed")
        return cls([entries.get(e, 0) for e in range(lo, hi + 1)], start=lo, arity=arity,
                   params=params)

    # basic properties ------------------------------------------------------------------
    @property
    def coefficients(self) -> tuple[sympy.Expr, ...]:
        """The coefficients ``a_start .. a_stop`` (no leading or trailing zeros)."""
        return self._coefficients

    @property
    def parameters(self) -> tuple[str, ...]:
        """Names of the free parameters, sorted."""
        return self._parameters

    @property
    def is_exact(self) -> bool:
        """True when no coefficient contains a floating-point number."""
        return not any(c.atoms(sympy.Float) for c in self._coefficients)

    def coefficient(self, exponent: int) -> sympy.Expr:
        """``a_exponent`` (zero outside the support)."""
        i = check_int(exponent, "exponent", error=MaskError) - self._start
        if 0 <= i < len(self._coefficients):
            return self._coefficients[i]
        return sympy.Integer(0)

    def items(self) -> list[tuple[int, sympy.Expr]]:
        """``(exponent, coefficient)`` pairs over the support."""
        return [(self._start + i, c) for i, c in enumerate(self._coefficients)]

    def symbol(self, z: sympy.Symbol = Z) -> sympy.Expr:
        """The Laurent polynomial ``a(z)``."""
        if not isinstance(z, sympy.Expr):
            raise MaskError(f"z must be a sympy symbol or expression, got {type(z).__name__}")
        return sympy.Add(*[c * z**e for e, c in self.items()])

    def rules(self) -> dict[int, dict[int, sympy.Expr]]:
        """Sub-masks: ``rules()[r][l]`` is the weight of ``p^k_{i+l}`` in ``p^{k+1}_{m i + r}``.

        Examples
        --------
        >>> Mask.from_text("[1, 3, 3, 1]/4").rules()
        {0: {0: 3/4, -1: 1/4}, 1: {1: 1/4, 0: 3/4}}
        """
        m = self._arity
        out: dict[int, dict[int, sympy.Expr]] = {r: {} for r in range(m)}
        for e, c in self.items():
            if c != 0:
                r = e % m
                out[r][(r - e) // m] = c
        return out

    def submask_sums(self) -> tuple[sympy.Expr, ...]:
        """Sum of each sub-mask ``sum_j a_{r + m j}``, r = 0..m-1 (exact, maybe symbolic)."""
        sums = [sympy.Integer(0)] * self._arity
        for e, c in self.items():
            sums[e % self._arity] += c
        return tuple(_canonical(s) for s in sums)

    def sum_rules(self) -> tuple[sympy.Expr, ...]:
        """Alias of :meth:`submask_sums`: all equal to 1 for a convergent scheme."""
        return self.submask_sums()

    def satisfies_sum_rules(self) -> bool:
        """True when every sub-mask sums to exactly 1 (identically in the parameters)."""
        return all(_canonical(s - 1) == 0 for s in self.submask_sums())

    def grid_shift(self) -> sympy.Expr:
        """The shift mu placing refined points on the parameter line.

        With control point ``j`` at parameter ``j``, point ``i`` of level ``k`` sits at
        ``(i + mu) / m^k - mu`` where ``mu = a'(1) / (m (m - 1))``. This is the centre of
        the basic limit function; it is 0 for masks symmetric about 0.

        Examples
        --------
        >>> Mask.from_text("[1, 3, 3, 1]/4").grid_shift()
        1/2
        """
        if "grid_shift" not in self._memo:
            self._memo["grid_shift"] = self._first_moment() / (self._arity * (self._arity - 1))
        return self._memo["grid_shift"]

    def _first_moment(self) -> sympy.Expr:
        """``a'(1) = sum_e e a_e``, in time linear in the number of coefficients."""
        coeffs = self._coefficients
        start = self._start
        if all(isinstance(c, sympy.Rational) for c in coeffs):
            # integer arithmetic over the common denominator: no object per term
            denominator = math.lcm(*(int(c.q) for c in coeffs))
            numerator = sum((start + i) * int(c.p) * (denominator // int(c.q))
                            for i, c in enumerate(coeffs))
            return sympy.Rational(numerator, denominator)
        if all(isinstance(c, sympy.Float | sympy.Rational) for c in coeffs):
            return sympy.Float(math.fsum((start + i) * _to_float(c)
                                         for i, c in enumerate(coeffs)), 17)
        # one n-ary Add (a running sum would rebuild it for every term: quadratic)
        return _canonical(sympy.Add(*[(start + i) * c for i, c in enumerate(coeffs)]))

    # algebra ---------------------------------------------------------------------------
    def _same_arity(self, other: Mask) -> None:
        if not isinstance(other, Mask):
            raise MaskError(f"expected a Mask, got {type(other).__name__}")
        if other.arity != self.arity:
            raise MaskError(f"arities differ: {self.arity} and {other.arity}")

    def __mul__(self, other: Mask) -> Mask:
        """Product of symbols ``a(z) b(z)`` (same arity)."""
        if not isinstance(other, Mask):
            return NotImplemented
        self._same_arity(other)
        a, b = self._coefficients, other._coefficients
        prod = [sympy.Integer(0)] * (len(a) + len(b) - 1)
        for i, x in enumerate(a):
            for j, y in enumerate(b):
                prod[i + j] += x * y
        return Mask(prod, self._start + other._start, self._arity, self._param_union(other))

    def _param_union(self, other: Mask) -> list[str]:
        return sorted(set(self._parameters) | set(other._parameters))

    def shift(self, k: int) -> Mask:
        """``z^k a(z)``: the same scheme with the fine indices shifted by k."""
        k = check_int(k, "the shift k", error=MaskError)
        return Mask(self._coefficients, self._start + k, self._arity, self._parameters)

    def scale(self, factor: Value) -> Mask:
        """``factor * a(z)``."""
        f = to_coefficient(factor, self._parameters)
        return Mask([f * c for c in self._coefficients], self._start, self._arity,
                    self._parameters)

    def divides_by_sum_factor(self) -> bool:
        """True when ``1 + z + ... + z^{m-1}`` divides ``a(z)`` identically in the parameters."""
        try:
            self.divide_by_sum_factor()
        except MaskError:
            return False
        return True

    def divide_by_sum_factor(self) -> Mask:
        """Exact quotient ``a(z) / (1 + z + ... + z^{m-1})``.

        Raises
        ------
        MaskError
            When the factor does not divide ``a(z)`` (for every parameter value).

        Examples
        --------
        >>> Mask.from_text("[1, 3, 3, 1]/4").divide_by_sum_factor().coefficients
        (1/4, 1/2, 1/4)
        """
        m = self._arity
        remaining = list(self._coefficients)
        n = len(remaining)
        if n < m:
            raise MaskError(f"a(z) has fewer than {m} coefficients; "
                            f"1+z+...+z^{m - 1} cannot divide it")
        quotient = [sympy.Integer(0)] * (n - m + 1)
        for i in range(n - m, -1, -1):  # long division from the top degree down
            q = remaining[i + m - 1]
            quotient[i] = q
            for k in range(m):
                remaining[i + k] = remaining[i + k] - q
        if any(_canonical(r) != 0 for r in remaining[: m - 1]):
            raise MaskError(f"1+z+...+z^{m - 1} does not divide a(z): the sub-mask sums "
                            f"{[to_text(s) for s in self.submask_sums()]} are not all equal")
        return Mask(quotient, self._start, m, self._parameters)

    def sum_factor_multiplicity(self, limit: int = 64) -> int:
        """Largest k with ``(1 + ... + z^{m-1})^k`` dividing ``a(z)`` identically."""
        limit = check_int(limit, "limit", lo=0, error=MaskError)
        k, mask = 0, self
        while k < limit:
            try:
                mask = mask.divide_by_sum_factor()
            except MaskError:
                break
            k += 1
        return k

    def power_step(self, levels: int) -> Mask:
        """The ``levels``-step mask ``a(z) a(z^m) ... a(z^{m^{L-1}})`` of arity ``m^L``."""
        levels = check_int(levels, "levels", lo=1, hi=64, error=MaskError)
        m = self._arity
        span = (len(self._coefficients) - 1) * (m**levels - 1) // (m - 1) + 1
        if span > MAX_MASK_SPAN:
            raise WorkLimitError(f"the {levels}-step mask would have {span} coefficients, "
                                 f"more than {MAX_MASK_SPAN}; use fewer levels")
        result = self
        for level in range(1, levels):
            step = m**level
            dilated = [sympy.Integer(0)] * ((len(self._coefficients) - 1) * step + 1)
            for i, c in enumerate(self._coefficients):
                dilated[i * step] = c
            result = result * Mask(dilated, self._start * step, m, self._parameters)
        return Mask(result.coefficients, result.start, m**levels, self._parameters)

    # substitution and conversion -----------------------------------------------------
    def subs(self, values: Mapping[str, Value] | None = None, **kwargs: Value) -> Mask:
        """Substitute parameter values; text and rationals exactly, floats as floats.

        Examples
        --------
        >>> w4 = Mask(["-w", 0, "1/2+w", 1, "1/2+w", 0, "-w"], start=-3, params=["w"])
        >>> w4.subs(w="1/16").coefficients[0]
        -1/16
        """
        if values is not None and not isinstance(values, Mapping):
            raise ParameterError("values must be a mapping of parameter names to values, "
                                 f"got {type(values).__name__}")
        given = dict(values or {})
        given.update(kwargs)
        unknown = sorted(set(given) - set(self._parameters))
        if unknown:
            raise ParameterError(f"unknown parameter(s) {unknown}; this mask has "
                                 f"{list(self._parameters) or 'no parameters'}")
        mapping = {sympy.Symbol(k): bound_value(k, v) for k, v in given.items()}
        remaining = [p for p in self._parameters if p not in given]
        try:
            return Mask([c.xreplace(mapping) for c in self._coefficients], self._start,
                        self._arity, remaining)
        except (MaskError, WorkLimitError) as err:
            binding = ", ".join(f"{k}={_brief(v)}" for k, v in mapping.items())
            raise type(err)(f"with {binding}: {err}") from None

    def require_bound(self) -> None:
        """Raise :class:`ParameterError` when any parameter is still free."""
        if self._parameters:
            raise ParameterError(
                f"parameter(s) {list(self._parameters)} are not bound; give values, "
                "e.g. scheme.bind(" + ", ".join(f"{p}='1/2'" for p in self._parameters) + ")"
            )

    def to_numpy(self, dtype: Any = np.float64) -> np.ndarray:
        """Coefficients as a float array (all parameters must be bound)."""
        try:
            kind = np.dtype(dtype)
        except TypeError:
            kind = None
        if kind is None or kind.name not in ("float64", "float32"):
            raise MaskError(f"dtype must be float64 or float32, got {dtype!r}")
        self.require_bound()
        if "floats" not in self._memo:
            floats = np.array([_to_float(c, overflow=np.inf) for c in self._coefficients],
                              dtype=np.float64)
            for position in np.flatnonzero(~np.isfinite(floats))[:1]:
                c = self._coefficients[position]
                raise MaskError(
                    f"coefficient {position} (a_{{{self._start + position}}}) = "
                    f"{_brief(c)} is beyond the float range (about 1.8e308), so this "
                    "mask cannot be used numerically; scale it down"
                )
            floats.flags.writeable = False
            self._memo["floats"] = floats
        return self._memo["floats"].astype(dtype)  # a fresh copy the caller may change

    def to_fractions(self) -> list[Fraction]:
        """Coefficients as Fractions (bound, rational masks only)."""
        self.require_bound()
        out = []
        for c in self._coefficients:
            if not isinstance(c, sympy.Rational):
                raise MaskError(f"coefficient {c} is not rational")
            out.append(Fraction(int(c.p), int(c.q)))
        return out

    # dunder ----------------------------------------------------------------------------
    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Mask):
            return NotImplemented
        return (
            self._arity == other._arity
            and self._start == other._start
            and self._coefficients == other._coefficients
        )

    def __hash__(self) -> int:
        return self._hash

    def __len__(self) -> int:
        return len(self._coefficients)

    def __repr__(self) -> str:
        try:
            parts = []
            for c in self._coefficients:
                if isinstance(c, sympy.Float):
                    parts.append(repr(float(c)))
                elif isinstance(c, sympy.Integer):
                    parts.append(str(int(c)))
                else:
                    parts.append(repr(to_text(c)))
            params = f", params={self._parameters!r}" if self._parameters else ""
            return (f"Mask([{', '.join(parts)}], start={self._start}, "
                    f"arity={self._arity}{params})")
        except Exception:  # a repr must never raise
            return f"<Mask arity={self._arity} start={self._start} len={len(self)}>"

    def __str__(self) -> str:
        return f"a(z) = {sympy.sstr(self.symbol())}"

    def _repr_latex_(self) -> str:
        return f"$a(z) = {sympy.latex(self.symbol())}$"

