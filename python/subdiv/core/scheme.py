"""Subdivision schemes: a mask with its arity, parameters and metadata.

Examples
--------
>>> from subdiv.core.scheme import Scheme
>>> s = Scheme.from_mask("[-w, 0, 1/2+w, 1, 1/2+w, 0, -w]", params=["w"], name="dlg")
>>> s.parameters
('w',)
>>> s.bind(w="1/16").is_interpolatory
True
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import sympy

from subdiv.core._checks import check_int, check_names, check_text
from subdiv.core.display import Display, Table, latex_math
from subdiv.core.errors import ParameterError, SchemeError
from subdiv.core.mask import Mask, Value, bound_value
from subdiv.core.parse import parse_mask, parse_rules, to_text

__all__ = ["Scheme"]


@dataclass(frozen=True, repr=False)
class Scheme(Display):
    """A stationary subdivision scheme.

    Parameters
    ----------
    mask : Mask
        The exact mask (its arity is the scheme's arity).
    name : str
        Short identifier, e.g. ``"wang-li-2018"``.
    aliases : tuple of str
        Other names under which the catalogue knows it.
    citation : str
        Where the scheme comes from.
    description : str
        One line saying what it is.
    bound : tuple of (str, sympy.Expr)
        Parameter values bound so far (for display and provenance).
    parameter_notes : tuple of (str, str)
        One-line meaning of each parameter.

    Examples
    --------
    >>> Scheme.from_mask("[1, 3, 3, 1]/4", name="chaikin").arity
    2
    """

    mask: Mask
    name: str = "custom"
    aliases: tuple[str, ...] = ()
    citation: str = ""
    description: str = ""
    bound: tuple[tuple[str, sympy.Expr], ...] = ()
    parameter_notes: tuple[tuple[str, str], ...] = field(default=(), compare=False)

    def __post_init__(self) -> None:
        if not isinstance(self.mask, Mask):
            raise SchemeError(f"a Scheme needs a Mask, got {type(self.mask).__name__}")

    # constructors ----------------------------------------------------------------------
    @classmethod
    def from_mask(
        cls,
        text: str | Sequence[Any],
        offset: int | None = None,
        arity: int = 2,
        params: Sequence[str] = (),
        **metadata: Any,
    ) -> Scheme:
        """A scheme from mask text such as ``"[-1, 0, 9, 16, 9, 0, -1]/16"``.

        Parameters
        ----------
        text : str or sequence
            The coefficients ``a_offset, a_{offset+1}, ...`` as text or a sequence.
        offset : int, optional
            Exponent of the first coefficient; default centres the mask
            (``-(len - 1) // 2``).
        arity : int
            The dilation factor m.
        params : sequence of str
            Parameter names the text may use.
        **metadata
            ``name``, ``aliases``, ``citation``, ``description``.

        Examples
        --------
        >>> Scheme.from_mask("[-1, 0, 9, 16, 9, 0, -1]/16").mask.support
        (-3, 3)
        """
        params = check_names(params, "params", error=SchemeError)
        if not isinstance(text, str | Sequence):
            raise SchemeError(f"a mask is text such as '[1, 2, 1]/2' or a sequence of "
                              f"coefficients, got {type(text).__name__}")
        coeffs = parse_mask(text, params) if isinstance(text, str) else list(text)
        if offset is None:
            offset = -((len(coeffs) - 1) // 2)
        offset = check_int(offset, "offset", error=SchemeError)
        return cls(Mask(coeffs, start=offset, arity=arity, params=list(params)), **metadata)

    @classmethod
    def from_rules(
        cls, text: str, params: Sequence[str] = (), offset: int = 0, **metadata: Any
    ) -> Scheme:
        """A scheme from rules in the papers' form.

        Parameters
        ----------
        text : str
            Rules like ``"P_{2i} = P_i, P_{2i+1} = -1/16 P_{i-1} + 9/16 P_i + ..."``.
        params : sequence of str
            Parameter names the rules may use.
        offset : int
            Re-indexes the coarse points: ``P_{i+l}`` is read as ``P_{i+l+offset}``.
            This shifts the mask by ``-m * offset`` and does not change the limit curve.

        Examples
        --------
        >>> s = Scheme.from_rules("P_{2i} = 3/4 P_i + 1/4 P_{i+1}, "
        ...                       "P_{2i+1} = 1/4 P_i + 3/4 P_{i+1}")
        >>> s.mask.support
        (-2, 1)
        """
        params = check_names(params, "params", error=SchemeError)
        offset = check_int(offset, "offset", error=SchemeError)
        arity, rules = parse_rules(check_text(text, "rules text", SchemeError), params)
        shifted = {r: {k + offset: c for k, c in rule.items()} for r, rule in rules.items()}
        return cls(Mask.from_rules(shifted, arity, params=list(params)), **metadata)

    # properties ------------------------------------------------------------------------
    @property
    def arity(self) -> int:
        """The dilation factor m."""
        return self.mask.arity

    @property
    def parameters(self) -> tuple[str, ...]:
        """Names of the parameters still free."""
        return self.mask.parameters

    @property
    def label(self) -> str:
        """The name with bound values, e.g. ``wang-li-2018(t=1/2)``."""
        if not self.bound:
            return self.name
        values = ", ".join(f"{k}={to_text(v)}" for k, v in self.bound)
        return f"{self.name}({values})"

    @property
    def is_interpolatory(self) -> bool | None:
        """True if one rule copies the coarse points (``a_{r0} = 1``, ``a_{r0 + m j} = 0``).

        ``None`` when it depends on free parameters.
        """
        m = self.arity
        undecided = False
        for r in range(m):
            entries = [c for e, c in self.mask.items() if e % m == r]
            for k, candidate in enumerate(entries):
                equations = [sympy.expand(candidate - 1)]
                equations += [sympy.expand(c) for j, c in enumerate(entries) if j != k]
                equations = [eq for eq in equations if eq != 0]
                if not equations:
                    return True
                symbols = set().union(*(eq.free_symbols for eq in equations))
                if symbols and sympy.solve(equations, sorted(symbols, key=str), dict=True):
                    undecided = True  # interpolatory only for special parameter values
        return None if undecided else False

    @property
    def kind(self) -> str:
        """``"interpolatory"``, ``"approximating"`` or ``"depends on parameters"``."""
        interp = self.is_interpolatory
        if interp is None:
            return "depends on parameters"
        return "interpolatory" if interp else "approximating"

    # binding ---------------------------------------------------------------------------
    def bind(self, values: Mapping[str, Value] | None = None, **kwargs: Value) -> Scheme:
        """A new scheme with some parameters given values.

        Text and rationals bind exactly (``t="1/2"``); floats bind as floats.

        Examples
        --------
        >>> s = Scheme.from_mask("[-w, 0, 1/2+w, 1, 1/2+w, 0, -w]", params=["w"])
        >>> s.bind(w="1/16").mask.coefficients[0]
        -1/16
        """
        if values is not None and not isinstance(values, Mapping):
            raise ParameterError(f"values must map parameter names to values, e.g. "
                                 f"{{'w': '1/16'}}, got {values!r}")
        given = dict(values or {})
        given.update(kwargs)
        if not given:
            return self
        unknown = sorted(set(given) - set(self.parameters))
        if unknown:
            import difflib

            hints = []
            for name in unknown:
                close = difflib.get_close_matches(name, self.parameters, n=2)
                if close:
                    hints.append(f"{name!r} -> did you mean {close[0]!r}?")
            hint = f" ({'; '.join(hints)})" if hints else ""
            raise ParameterError(
                f"{self.label} has no parameter(s) {unknown}{hint}; its free parameters are "
                f"{list(self.parameters) or 'none'}"
            )
        exact = {k: bound_value(k, v) for k, v in given.items()}
        return replace(self, mask=self.mask.subs(exact), bound=self.bound + tuple(exact.items()))

    # presentation ----------------------------------------------------------------------
    def rules(self) -> dict[int, dict[int, sympy.Expr]]:
        """The sub-mask rules, see :meth:`Mask.rules`."""
        return self.mask.rules()

    def rules_text(self) -> str:
        """Rules in the papers' notation, one per line.

        Examples
        --------
        >>> print(Scheme.from_mask("[1, 2, 1]/2").rules_text())
        P_{2i} = P_{i}
        P_{2i+1} = 1/2 P_{i} + 1/2 P_{i+1}
        >>> print(Scheme.from_mask("[-w, 0, 1/2 + w, 1, 1/2 + w, 0, -w]",
        ...                        params=["w"]).rules_text().splitlines()[1])
        P_{2i+1} = -w P_{i-1} + (w + 1/2) P_{i} + (w + 1/2) P_{i+1} - w P_{i+2}
        """
        m = self.arity
        lines = []
        for r, rule in sorted(self.rules().items()):
            terms = []
            for offset in sorted(rule):
                coeff = rule[offset]
                idx = "i" if offset == 0 else f"i{offset:+d}"
                point = f"P_{{{idx}}}"
                if coeff == 1:
                    terms.append(f"+ {point}")
                elif coeff == -1:
                    terms.append(f"- {point}")
                else:
                    # a leading minus becomes the term's sign: "- w P", never "+ -w P"
                    # (a sum only when every term is negative: "- (3*w + 1/16) P")
                    if isinstance(coeff, sympy.Add):
                        negative = all(t.could_extract_minus_sign() for t in coeff.args)
                    else:
                        negative = bool(coeff.could_extract_minus_sign())
                    sign, size = ("-", -coeff) if negative else ("+", coeff)
                    text = to_text(size)
                    if isinstance(size, sympy.Add):
                        text = f"({text})"
                    terms.append(f"{sign} {text} {point}")
            rhs = " ".join(terms) if terms else "0"
            if rhs.startswith("+ "):
                rhs = rhs[2:]
            elif rhs.startswith("- "):
                rhs = "-" + rhs[2:]
            lhs = f"P_{{{m}i}}" if r == 0 else f"P_{{{m}i+{r}}}"
            lines.append(f"{lhs} = {rhs}")
        return "\n".join(lines)

    def __str__(self) -> str:
        return f"{self.label}: arity {self.arity}, {self.kind}\n{self.rules_text()}"

    # notebooks -------------------------------------------------------------------------
    def factored_symbol(self) -> sympy.Expr:
        """``a(z)`` factorised (:func:`sympy.factor`), as ``subdiv show`` prints it.

        Examples
        --------
        >>> Scheme.from_mask("[1, 2, 1]/2").factored_symbol()
        (z + 1)**2/(2*z)
        """
        return sympy.factor(self.mask.symbol())

    def _repr_latex_(self) -> str:
        return f"$a(z) = {sympy.latex(self.factored_symbol())}$"

    def _display_summary(self) -> str:
        lo, hi = self.mask.support
        free = f", free {', '.join(self.parameters)}" if self.parameters else ""
        return f"{self.label}: arity {self.arity}, support {lo}..{hi}{free}"

    def _display_title(self) -> str:
        return f"{self.label}  ({self.kind}, arity {self.arity})"

    def _display_table(self) -> Table:
        mask = self.mask
        sums = ", ".join(to_text(s) for s in mask.submask_sums())
        verdict = "hold" if mask.satisfies_sum_rules() else "FAIL: not convergent"
        sigma = "(1+z)" if self.arity == 2 else f"(1+z+...+z^{self.arity - 1})"
        rows: list[tuple[str, Any]] = [("description", self.description),
                                        ("source", self.citation),
                                        ("free parameters", ", ".join(self.parameters))]
        rows = [r for r in rows if r[1]]
        rows += [("rules", self.rules_text()),
                 (f"mask (exponents {mask.support[0]}..{mask.support[1]})",
                  "[" + ", ".join(to_text(c) for c in mask.coefficients) + "]"),
                 ("symbol", f"a(z) = {latex_math(self.factored_symbol())}"),
                 ("sub-mask sums", f"{sums} (sum rules {verdict})"),
                 (f"{sigma} divides a(z)", f"{mask.sum_factor_multiplicity()} time(s)")]
        return Table(rows=rows)

    def analyze(self, lmax: int | None = None) -> Any:
        """Symbol analysis, norm certificate, Hoelder regularity and reproduction, together.

        A convenience entry point that forwards to :func:`subdiv.analysis.report.analyze`,
        imported when called: one of the two upward imports of the core, which
        ``tests/test_layers.py`` names as exceptions (``docs/architecture.md``, "Conveniences
        on Scheme"); nothing else in the core depends on the analysis layer. The result
        shows as a table in a notebook and prints what ``subdiv analyze`` prints.

        Examples
        --------
        >>> from subdiv.core.catalog import scheme
        >>> scheme("four-point", w="1/16").analyze().regularity.alpha
        2.0
        """
        from subdiv.analysis.report import analyze  # upward, named in tests/test_layers.py

        return analyze(self) if lmax is None else analyze(self, lmax=lmax)

    def plot(self, points: Any = None, levels: int = 6, ax: Any = None,
             closed: bool = True, **kwargs: Any) -> dict[str, Any]:
        """Draw a control polygon and its refined curve (needs matplotlib).

        A convenience entry point that forwards to :func:`subdiv.plotting.plot_curve`,
        imported when called: the other upward import of the core that
        ``tests/test_layers.py`` names (see ``docs/architecture.md``, "Conveniences on
        Scheme"); the core imports and tests without matplotlib.

        Parameters
        ----------
        points : array_like, shape (n, 2), optional
            The control polygon; default :data:`DEFAULT_POLYGON`.
        levels : int
            Refinement steps.
        ax : matplotlib Axes, optional
            Where to draw; default a new figure.
        closed : bool
            Whether the polygon is closed.
        **kwargs
            Passed to :func:`subdiv.plotting.plot_curve` (``boundary``, ``control``, line
            style).

        Returns
        -------
        dict
            ``{"curve": Line2D, "control": Line2D}``.

        Examples
        --------
        >>> import matplotlib
        >>> matplotlib.use("Agg")
        >>> Scheme.from_mask("[1, 3, 3, 1]/4").plot(levels=2)["curve"].get_xdata().size
        21
        """
        from subdiv.plotting import plot_curve  # upward, named in tests/test_layers.py

        polygon = DEFAULT_POLYGON if points is None else points
        return plot_curve(self, polygon, levels=levels, closed=closed, ax=ax, **kwargs)


DEFAULT_POLYGON: tuple[tuple[float, float], ...] = (
    (0.0, 0.0), (2.0, 0.0), (2.5, 1.5), (1.0, 2.5), (-0.5, 1.5))
"""The control polygon :meth:`Scheme.plot` draws when given none (a closed pentagon)."""
