"""Catalogue masks at exact rational parameter values, without sympy.

``subdiv refine four-point -i small.csv`` should start in well under half a second, and
importing sympy alone takes about 0.35 s. For that case, a catalogue name whose parameters
are given as plain integers, fractions or decimals (``-p w=1/16``, ``-p t=0.5``) or left at
the family's defaults, the command line builds a :class:`RationalMask` from
:data:`subdiv.core._catalogue_masks.TABLE`: each family's mask coefficients as exact
polynomials in its parameters, generated from the sympy masks (``python -m
subdiv.core.rational_mask`` rewrites it). ``tests/test_rational_mask.py`` checks that the
table equals what the sympy masks give, and that every member built here equals the
:class:`~subdiv.core.mask.Mask` the full path builds, in every property refinement uses.
Everything else (``--mask``, expressions such as ``-p w=sqrt(2)/20``, integer options,
analysis) goes through :class:`~subdiv.core.mask.Mask` as before.

Examples
--------
>>> member = catalogue_member("four-point", [("w", "1/16")])
>>> member.label, member.mask.coefficients[0], member.mask.support
('four-point(w=1/16)', Fraction(-1, 16), (-3, 3))
>>> catalogue_member("four-point", [("w", "sqrt(2)/20")]) is None  # the full path's job
True
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from subdiv.core.errors import MaskError

# Nothing here is public: the command line's fast path, called by
# subdiv.cli.options.resolve_member_fast with text it has split, and by refine/make_plan,
# which take the masks it builds. Users build schemes with subdiv.scheme and subdiv.Mask.
__all__: list[str] = []

_LITERAL = re.compile(r"-?\d{1,15}(?:/\d{1,15}|\.\d{1,15})?", re.ASCII)
"""The parameter values taken here: integers, fractions and decimals of at most 15 digits
a part (the grammar of :func:`subdiv.parse_expression` reads them the same way, exactly)."""


def exact_literal(text: str) -> Fraction | None:
    """The exact value of an integer, fraction or decimal literal, or None for anything else.

    None means "not handled here", never "invalid": the full parser then reads the text and
    reports any error.

    Examples
    --------
    >>> exact_literal("-0.05"), exact_literal("2/4"), exact_literal("1/0"), exact_literal("t")
    (Fraction(-1, 20), Fraction(1, 2), None, None)
    """
    text = text.strip()
    if not _LITERAL.fullmatch(text):
        return None
    if "/" in text:
        numerator, denominator = text.split("/")
        if int(denominator) == 0:
            return None
        return Fraction(int(numerator), int(denominator))
    return Fraction(text)


class MaskLayout:
    """Where a mask's coefficients sit: ``start``, ``stop``, ``support`` and ``arity``, from
    the ``_start``, ``_coefficients`` and ``_arity`` of :class:`~subdiv.core.mask.Mask` and
    :class:`RationalMask` (one definition for both; this module imports no sympy).
    """

    __slots__ = ()
    _arity: int
    _coefficients: tuple[Any, ...]
    _start: int

    @property
    def start(self) -> int:
        """Lowest exponent with a non-zero coefficient."""
        return self._start

    @property
    def stop(self) -> int:
        """Highest exponent with a non-zero coefficient."""
        return self._start + len(self._coefficients) - 1

    @property
    def support(self) -> tuple[int, int]:
        """``(start, stop)``: the exponents of the first and last non-zero coefficient."""
        return self._start, self.stop

    @property
    def arity(self) -> int:
        """The dilation factor m."""
        return self._arity


class RationalMask(MaskLayout):
    """A bound mask with Fraction coefficients: the numeric interface of
    :class:`~subdiv.core.mask.Mask` that refinement uses, without sympy.

    Leading and trailing zeros are dropped, as :class:`~subdiv.core.mask.Mask` does.
    ``label`` (the catalogue member's, e.g. ``four-point(w=5)``) names it in a warning;
    it takes no part in equality.

    Examples
    --------
    >>> mask = RationalMask([Fraction(1, 4), Fraction(3, 4), Fraction(3, 4), Fraction(1, 4)],
    ...                     start=-2, arity=2)
    >>> mask.rules()
    {0: {1: Fraction(1, 4), 0: Fraction(3, 4)}, 1: {1: Fraction(3, 4), 0: Fraction(1, 4)}}
    >>> mask.grid_shift(), mask.submask_sums()
    (Fraction(-1, 2), (Fraction(1, 1), Fraction(1, 1)))
    """

    __slots__ = ("_arity", "_coefficients", "_floats", "_hash", "_start", "label")

    def __init__(self, coefficients: Sequence[Fraction], start: int, arity: int,
                 label: str | None = None) -> None:
        values = [Fraction(c) for c in coefficients]
        nonzero = [i for i, c in enumerate(values) if c != 0]
        if not nonzero:
            raise MaskError("a mask needs at least one non-zero coefficient")
        if isinstance(arity, bool) or not isinstance(arity, int) or arity < 2:
            raise MaskError(f"arity must be an integer >= 2, got {arity!r}")
        self._coefficients = tuple(values[nonzero[0]: nonzero[-1] + 1])
        self._start = int(start) + nonzero[0]
        self._arity = arity
        self._hash = hash((arity, self._start, self._coefficients))
        self._floats: Any = None
        self.label = label

    @property
    def coefficients(self) -> tuple[Fraction, ...]:
        """The coefficients ``a_start .. a_stop``."""
        return self._coefficients

    @property
    def parameters(self) -> tuple[str, ...]:
        """Always empty: every parameter is bound."""
        return ()

    def items(self) -> list[tuple[int, Fraction]]:
        """``(exponent, coefficient)`` pairs over the support."""
        return [(self._start + i, c) for i, c in enumerate(self._coefficients)]

    def rules(self) -> dict[int, dict[int, Fraction]]:
        """``rules()[r][l]``: the weight of ``p^k_{i+l}`` in ``p^{k+1}_{m i + r}``."""
        m = self._arity
        out: dict[int, dict[int, Fraction]] = {r: {} for r in range(m)}
        for e, c in self.items():
            if c != 0:
                r = e % m
                out[r][(r - e) // m] = c
        return out

    def submask_sums(self) -> tuple[Fraction, ...]:
        """Sum of each sub-mask ``sum_j a_{r + m j}``, r = 0..m-1."""
        sums = [Fraction(0)] * self._arity
        for e, c in self.items():
            sums[e % self._arity] += c
        return tuple(sums)

    def satisfies_sum_rules(self) -> bool:
        """True when every sub-mask sums to 1."""
        return all(s == 1 for s in self.submask_sums())

    def grid_shift(self) -> Fraction:
        """``mu = a'(1) / (m (m - 1))``, as :meth:`subdiv.core.mask.Mask.grid_shift`."""
        moment = sum((e * c for e, c in self.items()), Fraction(0))
        return moment / (self._arity * (self._arity - 1))

    def require_bound(self) -> None:
        """Nothing to check: a rational mask has no free parameters."""

    def to_fractions(self) -> list[Fraction]:
        """The coefficients as a list."""
        return list(self._coefficients)

    def to_numpy(self, dtype: Any = None) -> Any:
        """Coefficients as a float array (float64 unless ``dtype`` is float32)."""
        import numpy as np

        kind = np.dtype(np.float64 if dtype is None else dtype)
        if kind.name not in ("float64", "float32"):
            raise MaskError(f"dtype must be float64 or float32, got {dtype!r}")
        if self._floats is None:
            floats = []
            for position, c in enumerate(self._coefficients):
                try:
                    value = float(c)
                except OverflowError:
                    value = math.inf
                if not math.isfinite(value):
                    raise MaskError(f"coefficient {position} (a_{{{self._start + position}}}) "
                                    "is beyond the float range (about 1.8e308); scale it down")
                floats.append(value)
            array = np.array(floats, dtype=np.float64)
            array.flags.writeable = False
            self._floats = array
        return self._floats.astype(kind)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, RationalMask):
            return NotImplemented
        return (self._arity, self._start, self._coefficients) == (
            other._arity, other._start, other._coefficients)

    def __hash__(self) -> int:
        return self._hash

    def __len__(self) -> int:
        return len(self._coefficients)

    def __repr__(self) -> str:
        coeffs = ", ".join(str(c) for c in self._coefficients)
        return f"RationalMask([{coeffs}], start={self._start}, arity={self._arity})"


@dataclass(frozen=True)
class CatalogueMember:
    """A catalogue scheme with every parameter bound: its label, mask and the default values
    that were used (in the order :func:`subdiv.core.catalog.scheme` and the command line's
    default member bind them)."""

    label: str
    mask: RationalMask
    defaults_used: tuple[tuple[str, str], ...]


def catalogue_member(name: str, given: Sequence[tuple[str, str]],
                     use_defaults: bool = True) -> CatalogueMember | None:
    """The member of catalogue family ``name`` at the ``(parameter, text)`` values given,
    the family's defaults filling the rest (with ``use_defaults``), or None when this fast
    path does not handle it.

    None whenever the sympy path must decide: an unknown name, a name or value that is not
    one of the family's parameters or not a plain literal (:func:`exact_literal`), a value
    given twice, an integer option, a parameter left free.

    Examples
    --------
    >>> member = catalogue_member("wang-li", [])
    >>> member.label, member.defaults_used
    ('wang-li-2018(t=1/2)', (('t', '1/2'),))
    >>> catalogue_member("b-spline", [("degree", "4")]) is None
    True
    """
    from subdiv.core._catalogue_masks import TABLE
    from subdiv.core.catalog import entry
    from subdiv.core.errors import UnknownSchemeError

    try:
        family = entry(name)
    except UnknownSchemeError:
        return None
    stored = TABLE.get(family.name)
    if stored is None:
        return None
    arity, start, names, polynomials = stored
    values: dict[str, Fraction] = {}
    for key, text in given:
        value = exact_literal(text)
        if key not in names or key in values or value is None:
            return None
        values[key] = value
    defaults_used = tuple((k, v) for k, v in family.default_values().items()
                          if k not in values) if use_defaults else ()
    for key, text in defaults_used:
        value = exact_literal(text)
        if value is None:  # pragma: no cover - catalogue defaults are plain literals
            return None
        values[key] = value
    if set(values) != set(names):
        return None
    point = [values[n] for n in names]
    coefficients = [sum((Fraction(c) * math.prod(x**e for x, e in zip(point, exps, strict=True))
                         for exps, c in terms), Fraction(0)) for terms in polynomials]
    if not any(coefficients):
        return None
    bound = [f"{o.name}={o.default}" for o in family.options]
    bound += [f"{k}={values[k]}" for k, _ in given]
    bound += [f"{k}={values[k]}" for k, _ in defaults_used]
    label = f"{family.name}({', '.join(bound)})" if bound else family.name
    return CatalogueMember(label, RationalMask(coefficients, start, arity, label),
                           defaults_used)


def build_table() -> dict[str, tuple[int, int, tuple[str, ...],
                                     tuple[tuple[tuple[tuple[int, ...], str], ...], ...]]]:
    """The catalogue's masks (default options) as exact polynomials, from the sympy masks.

    ``name -> (arity, start, parameter names, coefficients)``, each coefficient a tuple of
    ``(exponents, rational text)`` terms. Imports sympy; ``python -m subdiv.core.rational_mask``
    writes it to :mod:`subdiv.core._catalogue_masks`.

    Examples
    --------
    >>> build_table()["four-point"][3][0]  # a_{-3} = -w
    (((1,), '-1'),)
    """
    import sympy

    from subdiv.core.catalog import entries

    table = {}
    for family in entries():
        mask = family.make().mask
        names = family.parameter_names()
        symbols = [sympy.Symbol(n) for n in names]
        polynomials = []
        for c in mask.coefficients:
            poly = sympy.Poly(c, *symbols) if symbols else None
            terms = poly.terms() if poly is not None else [((), c)]
            for _, value in terms:
                if not value.is_Rational:
                    raise MaskError(f"{family.name}: coefficient {c} is not a polynomial "
                                    "with rational coefficients")
            polynomials.append(tuple((tuple(int(e) for e in exps), str(value))
                                     for exps, value in sorted(terms) if value != 0))
        table[family.name] = (mask.arity, mask.start, names, tuple(polynomials))
    return table


def _write_table() -> None:  # pragma: no cover - run by hand when the catalogue changes
    from pathlib import Path

    def text(value: object) -> str:  # double quotes, as the rest of the code
        return repr(value).replace("'", '"')

    lines = ['"""The catalogue\'s masks as exact polynomials in their parameters (generated).',
             "",
             "``name: (arity, start, parameter names, coefficients)``, each coefficient a tuple",
             "of ``(exponents, rational)`` terms. Written by ``python -m",
             "subdiv.core.rational_mask`` from the sympy masks; do not edit:",
             "``tests/test_rational_mask.py`` checks it equals a fresh build.",
             '"""', "", "TABLE = {"]
    for name, (arity, start, names, polynomials) in build_table().items():
        lines.append(f"    {name!r}: ({arity}, {start}, {text(names)}, (".replace("'", '"'))
        lines += [f"        {text(terms)}," for terms in polynomials]
        lines.append("    )),")
    lines.append("}")
    target = Path(__file__).with_name("_catalogue_masks.py")
    target.write_text("\n".join(lines) + "\n", encoding="utf-8")
    print(f"wrote {target}")


if __name__ == "__main__":  # pragma: no cover
    _write_table()
