"""A small, safe parser for the text users type: expressions, masks, rules, assignments.

The grammar is deliberately tiny. Numbers (integers, decimals such as ``0.05`` and
``1e-3``, all read as *exact* rationals), the operators ``+ - * / ^`` (``**`` is accepted as
``^``), parentheses, ``sqrt(...)`` and the parameter names the caller declares. Juxtaposition
``2w`` or ``3(t+1)`` means multiplication. Nothing is ever handed to ``eval`` or
``sympy.sympify``: the parser builds sympy objects node by node, and caps the input length,
the digits of a literal, exponents and the size of intermediate numbers so that no text can
exhaust memory or time.

Grammar (EBNF)::

    expr    = term { ("+" | "-") term }
    term    = unary { ("*" | "/") unary | unary-starting-with-name-or-"(" }
    unary   = ("+" | "-") unary | power
    power   = primary [ "^" unary ]
    primary = NUMBER | NAME | "sqrt" "(" expr ")" | "(" expr ")"
    mask    = [ factor "*" ] "[" expr { "," expr } "]" { ("*" | "/") power }
    rules   = rule { ("," | ";" | newline) rule }
    rule    = point "=" expr            (expr linear in points P_{i+l})
    point   = ("P" | "p") [ "^" sup ] "_" index [ "^" sup ]
    index   = "{" a*i + b "}" | NAME | NUMBER

Examples
--------
>>> parse_expression("1/2 + w", params=["w"])
w + 1/2
>>> parse_mask("[-1, 0, 9, 16, 9, 0, -1]/16")
[-1/16, 0, 9/16, 1, 9/16, 0, -1/16]
>>> parse_assignment("t=1/2", params=["t"])
('t', 1/2)
"""

from __future__ import annotations

import difflib
import math
import re
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import sympy

from subdiv.core._checks import check_int, check_names
from subdiv.core.errors import ParseError

__all__ = [
    "MAX_DIGITS",
    "MAX_EXPANSION_TERMS",
    "MAX_EXPONENT",
    "MAX_RULE_ARITY",
    "MAX_RULE_INDEX",
    "MAX_TEXT_LENGTH",
    "check_expansion",
    "expansion_terms",
    "parse_assignment",
    "parse_expression",
    "parse_mask",
    "parse_number",
    "parse_rules",
    "to_text",
]

MAX_TEXT_LENGTH = 20_000
"""Longest text accepted, in characters."""
MAX_DIGITS = 200
"""Most digits in one numeric literal."""
MAX_EXPONENT = 64
"""Largest absolute value of an exponent after ``^`` (and of a literal's ``e`` exponent)."""
MAX_NUMBER_BITS = 8192
"""Largest bit length of the numerator or denominator of any intermediate number."""
MAX_DEGREE = 256
"""Largest polynomial degree (in the parameters) any intermediate expression may reach."""
MAX_DEPTH = 64
"""Deepest nesting of parentheses and unary signs."""
MAX_EXPANSION_TERMS = 500
"""Most terms an exact expansion may generate (see :func:`expansion_terms`).

sympy spends about 0.5-1.5 ms a generated term, so this keeps one expansion under about
a second; ``(a+b+c+d)^16`` (969 terms) and ``(sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7))^32``
(6545 terms) are refused before any work starts."""
MAX_RULE_ARITY = 1024
"""Largest arity m in rule text ``P_{m i + r}`` (each of the m rules must be written out)."""
MAX_RULE_INDEX = 10_000
"""Largest absolute offset l in ``P_{i+l}`` and shift in ``P_{m i + r}`` in rule text."""

_DIGITS = frozenset("0123456789")
_RESERVED = {"sqrt"}
_POINT_NAMES = {"P", "p"}
_NAME_RE = re.compile(r"[A-Za-z][A-Za-z0-9]*")
_NUMBER_RE = re.compile(r"(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")


@dataclass(frozen=True)
class _Token:
    kind: str  # "num", "name", "op", "sep", "end"
    text: str
    col: int  # 1-based


def _tokenize(text: str, newline_is_separator: bool) -> list[_Token]:
    if not isinstance(text, str):
        raise ParseError(f"expected text (str), got {type(text).__name__}")
    if len(text) > MAX_TEXT_LENGTH:
        raise ParseError(f"text is {len(text)} characters long; at most {MAX_TEXT_LENGTH} allowed")
    tokens: list[_Token] = []
    i = 0
    n = len(text)
    while i < n:
        ch = text[i]
        col = i + 1
        if ch == "\n" and newline_is_separator:
            tokens.append(_Token("sep", "\n", col))
            i += 1
        elif ch.isspace():
            i += 1
        elif ch in _DIGITS or (ch == "." and i + 1 < n and text[i + 1] in _DIGITS):
            m = _NUMBER_RE.match(text, i)
            assert m is not None
            digits = sum(c in _DIGITS for c in m.group(1))
            if digits > MAX_DIGITS:
                raise ParseError(
                    f"number with {digits} digits; at most {MAX_DIGITS} allowed", text, col
                )
            if m.group(2) and abs(int(m.group(2)[1:])) > MAX_EXPONENT:
                raise ParseError(
                    f"exponent {m.group(2)[1:]} in a number; at most {MAX_EXPONENT} in size",
                    text,
                    col,
                )
            tokens.append(_Token("num", m.group(0), col))
            i = m.end()
        elif ch.isalpha() and ch.isascii():
            m = _NAME_RE.match(text, i)
            assert m is not None
            tokens.append(_Token("name", m.group(0), col))
            i = m.end()
        elif text.startswith("**", i):
            tokens.append(_Token("op", "^", col))
            i += 2
        elif ch in "+-*/^()[]{},=_;":
            tokens.append(_Token("sep" if ch == ";" else "op", ch, col))
            i += 1
        elif ch == "\u2212":  # typographic minus, common in text copied from papers
            tokens.append(_Token("op", "-", col))
            i += 1
        else:
            raise ParseError(
                f"unexpected character {ch!r}",
                text,
                col,
                "a number, a name, an operator + - * / ^, or a parenthesis",
            )
    tokens.append(_Token("end", "", n + 1))
    return tokens


def _check_number(value: sympy.Expr, text: str, col: int) -> None:
    too_big = isinstance(value, sympy.Rational) and (
        max(abs(value.p).bit_length(), abs(value.q).bit_length()) > MAX_NUMBER_BITS
    )
    if too_big:
        raise ParseError(f"an intermediate number exceeds {MAX_NUMBER_BITS} bits", text, col)


def _count_monomials(terms: int, power: int, cap: int) -> int:
    """Terms of ``(x_1 + ... + x_terms)^power`` expanded: C(power + terms - 1, terms - 1),
    or ``cap + 1`` as soon as the count exceeds ``cap`` (so huge counts cost nothing)."""
    k = min(power, terms - 1)
    n = power + terms - 1
    count = 1
    for i in range(1, k + 1):
        count = count * (n - k + i) // i  # exact: a product of i consecutive integers / i!
        if count > cap:
            return cap + 1
    return count


def expansion_terms(expr: sympy.Basic, cap: int = MAX_EXPANSION_TERMS) -> int:
    """Upper bound on the terms ``sympy.expand(expr)`` generates, summed over the tree.

    Every atom (number, parameter, radical such as ``sqrt(2)``) counts as one term; a sum
    has the terms of its parts, a product their product, and an integer power ``B^n`` the
    ``C(n + t - 1, t - 1)`` monomials of a multinomial in the ``t`` terms of ``B``. Equal
    radicals and cancelling terms are not merged, so the bound is what the expansion
    *builds*, which is what costs time. The walk is iterative and stops counting once the
    total passes ``cap`` (it then returns ``cap + 1``).

    Examples
    --------
    >>> a, b, c, d = sympy.symbols("a b c d")
    >>> expansion_terms((a + b + c + d) ** 2)  # the sum (4) and its 10 squared monomials
    14
    >>> expansion_terms((a + b + c + d) ** 32) > MAX_EXPANSION_TERMS
    True
    """
    if not isinstance(expr, sympy.Basic):
        raise ParseError(f"expected a sympy expression, got {type(expr).__name__}")
    cap = check_int(cap, "cap", lo=1, error=ParseError)
    terms: dict[sympy.Basic, int] = {}
    total = 0
    stack: list[tuple[sympy.Basic, bool]] = [(expr, False)]
    while stack:
        node, children_done = stack.pop()
        if node in terms:
            continue
        if not isinstance(node, sympy.Basic) or node.is_Atom or not node.args:
            terms[node] = 1
            continue
        if not children_done:
            stack.append((node, True))
            stack.extend((arg, False) for arg in node.args if arg not in terms)
            continue
        parts = [terms[arg] for arg in node.args]
        if node.is_Add:
            count = sum(parts)
        elif node.is_Mul:
            count = 1
            for part in parts:
                count = min(count * part, cap + 1)
        elif node.is_Pow and node.exp.is_Rational and abs(node.exp) >= 2:
            power = abs(node.exp)
            power = int(power.p // power.q)
            count = _count_monomials(parts[0], power, cap) if parts[0] > 1 else 1
        else:  # sqrt(...), a function: one new atom (its argument was counted)
            count = 1
        terms[node] = min(count, cap + 1)
        if count > 1:  # a node that builds nothing new (an atom-like power) is free
            total += terms[node]
        if total > cap:
            return cap + 1
    return total


def check_expansion(expr: sympy.Basic, what: str = "an expression",
                    cap: int = MAX_EXPANSION_TERMS) -> None:
    """Raise :class:`ParseError` when expanding ``expr`` would build more than ``cap`` terms.

    Examples
    --------
    >>> w = sympy.Symbol("w")
    >>> check_expansion((1 + w) ** 64)
    >>> check_expansion((1 + w + w**2 + w**3) ** 32)
    Traceback (most recent call last):
    ...
    subdiv.core.errors.ParseError: expanding an expression would build more than 500 terms ...
    """
    if not isinstance(expr, sympy.Basic):
        raise ParseError(f"expected a sympy expression, got {type(expr).__name__}")
    cap = check_int(cap, "cap", lo=1, error=ParseError)
    count = expansion_terms(expr, cap)
    if count > cap:
        raise ParseError(
            f"expanding {what} would build more than {cap} terms (a power of a long sum "
            "such as (a+b+c+d)^32); expand it by hand or use fewer terms or a lower power"
        )


def _decimal_to_rational(literal: str) -> sympy.Rational:
    mantissa, _, exponent = literal.lower().partition("e")
    whole, _, frac = mantissa.partition(".")
    value = sympy.Rational(int((whole or "0") + frac), 10 ** len(frac))
    if exponent:
        value *= sympy.Rational(10) ** int(exponent)
    return value


class _Parser:
    """Recursive-descent parser producing sympy expressions and a degree bound per node."""

    def __init__(
        self,
        text: str,
        params: Iterable[str],
        *,
        newline_is_separator: bool = False,
        point_atom: Callable[[_Parser], tuple[sympy.Expr, int]] | None = None,
        extra_names: dict[str, sympy.Symbol] | None = None,
    ) -> None:
        self.text = text
        self.tokens = _tokenize(text, newline_is_separator)
        self.pos = 0
        self.depth = 0
        self.symbols: dict[str, sympy.Symbol] = {}
        params = check_names(params, "params", error=ParseError)
        for name in params:
            _validate_param_name(name)
            self.symbols[name] = sympy.Symbol(name)
        if extra_names:
            self.symbols.update(extra_names)
        self.point_atom = point_atom

    # token helpers -------------------------------------------------------------------
    @property
    def tok(self) -> _Token:
        return self.tokens[min(self.pos, len(self.tokens) - 1)]

    def peek(self, k: int = 1) -> _Token:
        return self.tokens[min(self.pos + k, len(self.tokens) - 1)]

    def advance(self) -> _Token:
        tok = self.tok
        if tok.kind != "end":  # never step past the end token
            self.pos += 1
        return tok

    def error(self, message: str, expected: str = "", tok: _Token | None = None) -> ParseError:
        tok = tok or self.tok
        return ParseError(message, self.text, tok.col, expected)

    def expect(self, text: str) -> _Token:
        if self.tok.text != text or self.tok.kind not in ("op", "sep"):
            found = repr(self.tok.text) if self.tok.kind != "end" else "end of text"
            raise self.error(f"found {found}", f"{text!r}")
        return self.advance()

    def names_hint(self) -> str:
        names = sorted(n for n in self.symbols if not n.startswith("_"))
        listed = ", ".join(names) if names else "no parameters are declared"
        return f"a number, '(', sqrt(...) or a parameter name ({listed})"

    # grammar -------------------------------------------------------------------------
    def expr(self) -> tuple[sympy.Expr, int]:
        value, deg = self.term()
        while self.tok.kind == "op" and self.tok.text in "+-":
            op = self.advance()
            rhs, rdeg = self.term()
            value = value + rhs if op.text == "+" else value - rhs
            deg = max(deg, rdeg)
            _check_number(value, self.text, op.col)
        return value, deg

    def _starts_implicit_factor(self) -> bool:
        tok = self.tok
        if tok.kind == "name":
            return True
        return tok.kind == "op" and tok.text == "("

    def term(self) -> tuple[sympy.Expr, int]:
        value, deg = self.unary()
        while True:
            tok = self.tok
            if tok.kind == "op" and tok.text in "*/":
                if tok.text == "*" and self.peek().text == "[":
                    break  # "factor * [list]" in a mask: the list is not a factor here
                self.advance()
                rhs, rdeg = self.unary()
                if tok.text == "*":
                    value = value * rhs
                else:
                    if rhs == 0:
                        raise self.error("division by zero", tok=tok)
                    value = value / rhs
                deg += rdeg
            elif self._starts_implicit_factor():
                rhs, rdeg = self.unary()
                value = value * rhs
                deg += rdeg
            else:
                break
            if deg > MAX_DEGREE:
                raise self.error(f"expression degree exceeds {MAX_DEGREE}", tok=tok)
            _check_number(value, self.text, tok.col)
        return value, deg

    def unary(self) -> tuple[sympy.Expr, int]:
        if self.tok.kind == "op" and self.tok.text in "+-":
            op = self.advance()
            self._enter(op)
            value, deg = self.unary()
            self.depth -= 1
            return (-value if op.text == "-" else value), deg
        return self.power()

    def _enter(self, tok: _Token) -> None:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise self.error(f"nesting deeper than {MAX_DEPTH}", tok=tok)

    def power(self) -> tuple[sympy.Expr, int]:
        base, deg = self.primary()
        if self.tok.kind == "op" and self.tok.text == "^":
            op = self.advance()
            self._enter(op)
            exponent, edeg = self.unary()
            self.depth -= 1
            if edeg or not exponent.is_Integer:
                raise self.error(
                    "exponent must be an integer number", "an integer exponent; use sqrt()"
                    " for roots", tok=op
                )
            if abs(int(exponent)) > MAX_EXPONENT:
                raise self.error(f"exponent {exponent} exceeds {MAX_EXPONENT} in size", tok=op)
            if base == 0 and exponent < 0:
                raise self.error("division by zero (0 to a negative power)", tok=op)
            deg *= abs(int(exponent))
            if deg > MAX_DEGREE:
                raise self.error(f"expression degree exceeds {MAX_DEGREE}", tok=op)
            if isinstance(base, sympy.Rational):
                bits = max(abs(base.p).bit_length(), abs(base.q).bit_length())
                if bits * abs(int(exponent)) > MAX_NUMBER_BITS:
                    raise self.error(
                        f"an intermediate number exceeds {MAX_NUMBER_BITS} bits", tok=op
                    )
            base = base ** exponent
        return base, deg

    def primary(self) -> tuple[sympy.Expr, int]:
        tok = self.tok
        if tok.kind == "num":
            self.advance()
            return _decimal_to_rational(tok.text), 0
        if tok.kind == "name":
            if tok.text in _POINT_NAMES and self.point_atom is not None and (
                self.peek().text in ("_", "^")
            ):
                return self.point_atom(self)
            if tok.text == "sqrt":
                self.advance()
                self.expect("(")
                self._enter(tok)
                arg, deg = self.expr()
                self.depth -= 1
                self.expect(")")
                if arg.is_number and arg.is_negative:
                    raise self.error("square root of a negative number", tok=tok)
                return sympy.sqrt(arg), (deg + 1) // 2
            if tok.text in self.symbols:
                self.advance()
                return self.symbols[tok.text], 1
            close = difflib.get_close_matches(tok.text, [*self.symbols, "sqrt"], n=3)
            hint = f"; did you mean {', '.join(close)}?" if close else ""
            raise self.error(f"unknown name {tok.text!r}{hint}", self.names_hint())
        if tok.kind == "op" and tok.text == "(":
            self.advance()
            self._enter(tok)
            value, deg = self.expr()
            self.depth -= 1
            self.expect(")")
            return value, deg
        found = repr(tok.text) if tok.kind != "end" else "end of text"
        raise self.error(f"found {found}", self.names_hint())

    def finish(self) -> None:
        if self.tok.kind != "end":
            raise self.error(f"unexpected {self.tok.text!r} after a complete expression",
                             "end of text or an operator")


def _validate_param_name(name: str) -> None:
    if not isinstance(name, str) or not _NAME_RE.fullmatch(name):
        raise ParseError(f"invalid parameter name {name!r}: use letters and digits, "
                         "starting with a letter")
    if name in _RESERVED or name in _POINT_NAMES or name == "i":
        raise ParseError(f"{name!r} is reserved and cannot be a parameter name")


def parse_expression(text: str, params: Iterable[str] = ()) -> sympy.Expr:
    """Parse an arithmetic expression in the declared parameters.

    Parameters
    ----------
    text : str
        The expression, e.g. ``"1/2 + w"`` or ``"(3 - 2 sqrt(11))/7"``.
    params : iterable of str
        Names that may appear; any other name is an error.

    Returns
    -------
    sympy.Expr
        An exact expression (decimals become exact rationals).

    Raises
    ------
    ParseError
        With the column and what was expected.

    Examples
    --------
    >>> parse_expression("2w - 1/16", params=["w"])
    2*w - 1/16
    """
    parser = _Parser(text, params)
    value, _ = parser.expr()
    parser.finish()
    return value


def parse_number(text: str) -> sympy.Expr:
    """Parse a constant expression (no parameters), e.g. ``"-32/329"`` or ``"sqrt(2)/4"``.

    Examples
    --------
    >>> parse_number("-32/329")
    -32/329
    """
    return parse_expression(text, ())


def parse_assignment(text: str, params: Iterable[str] | None = None) -> tuple[str, sympy.Expr]:
    """Parse ``name=value`` where value is a constant expression.

    Parameters
    ----------
    text : str
        For example ``"t=1/2"`` or ``"w = 0.05"``.
    params : iterable of str, optional
        Allowed names; ``None`` allows any valid name.

    Examples
    --------
    >>> parse_assignment("v=-32/329")
    ('v', -32/329)
    """
    if not isinstance(text, str):
        raise ParseError(f"expected text (str), got {type(text).__name__}")
    name, sep, value_text = text.partition("=")
    name = name.strip()
    if not sep:
        raise ParseError(f"{text!r} is not an assignment", text, 1, "name=value, e.g. t=1/2")
    if not _NAME_RE.fullmatch(name):
        raise ParseError(f"invalid parameter name {name!r}", text, 1, "a name such as t or w")
    allowed = None if params is None else list(check_names(params, "params", error=ParseError))
    if allowed is not None and name not in allowed:
        close = difflib.get_close_matches(name, allowed, n=3)
        hint = f"; did you mean {', '.join(close)}?" if close else ""
        listed = ", ".join(allowed) if allowed else "none"
        raise ParseError(f"unknown parameter {name!r}{hint} (parameters: {listed})", text, 1)
    offset = len(text) - len(text.lstrip()) + len(text.partition("=")[0]) + 1
    try:
        value = parse_number(value_text)
    except ParseError as err:
        raise ParseError(
            str(err).split(" at column")[0], text, err.column + offset if err.column else 0,
            err.expected,
        ) from None
    return name, value


def parse_mask(text: str, params: Iterable[str] = ()) -> list[sympy.Expr]:
    """Parse a mask written as a bracketed coefficient list with optional common factor.

    Accepted forms: ``[c0, c1, ...]``, ``[...]/16``, ``[...]*w``, ``1/16*[...]``.

    Examples
    --------
    >>> parse_mask("[-w, 0, 1/2+w, 1, 1/2+w, 0, -w]", params=["w"])
    [-w, 0, w + 1/2, 1, w + 1/2, 0, -w]
    """
    parser = _Parser(text, params)
    factor: sympy.Expr = sympy.Integer(1)
    if not (parser.tok.kind == "op" and parser.tok.text == "["):
        factor, _ = parser.term()
        parser.expect("*")
    if not (parser.tok.kind == "op" and parser.tok.text == "["):
        raise parser.error("a mask must be a bracketed list", "'['")
    parser.advance()
    coeffs = []
    while True:
        value, _ = parser.expr()
        coeffs.append(value)
        if parser.tok.text == ",":
            parser.advance()
            continue
        parser.expect("]")
        break
    while parser.tok.kind == "op" and parser.tok.text in "*/":
        op = parser.advance()
        scale, _ = parser.power()
        if op.text == "/":
            if scale == 0:
                raise parser.error("division by zero", tok=op)
            factor = factor / scale
        else:
            factor = factor * scale
    parser.finish()
    if factor == 1:
        return coeffs
    scaled = []
    for position, c in enumerate(coeffs):
        check_expansion(factor * c, f"mask coefficient {position}")
        scaled.append(sympy.expand(factor * c))
    return scaled


# rules -------------------------------------------------------------------------------

_I = sympy.Symbol("_i")


def _skip_superscript(parser: _Parser) -> None:
    parser.expect("^")
    if parser.tok.text == "{":
        depth = 0
        while True:
            tok = parser.advance()
            if tok.kind == "end":
                raise parser.error("unclosed '{' in a superscript", "'}'")
            depth += tok.text == "{"
            depth -= tok.text == "}"
            if depth == 0:
                return
    if parser.tok.kind in ("name", "num"):
        parser.advance()
        return
    raise parser.error("bad superscript", "a level such as k or {k+1}")


def _parse_index(parser: _Parser) -> tuple[int, int, _Token]:
    """Parse a subscript a*i + b; return (a, b, first token)."""
    parser.expect("_")
    start = parser.tok
    saved, saved_points = parser.symbols, parser.point_atom
    parser.symbols = {"i": _I}
    parser.point_atom = None  # a point inside an index is an unknown name, not a point
    try:
        if parser.tok.text == "{":
            parser.advance()
            value, _ = parser.expr()
            parser.expect("}")
        else:
            value, _ = parser.primary()
    finally:
        parser.symbols, parser.point_atom = saved, saved_points
    if value.free_symbols - {_I}:
        raise parser.error("an index may use only i", "an index such as 2i+1 or i-2",
                           tok=start)
    if expansion_terms(value) > MAX_EXPANSION_TERMS:
        raise parser.error("an index is too complicated", "an index such as 2i+1 or i-2",
                           tok=start)
    expanded = sympy.expand(value)
    if not expanded.is_polynomial(_I):  # e.g. 2/i: Poly would raise PolynomialError
        raise parser.error("an index must be linear in i", "an index such as 2i+1 or i-2",
                           tok=start)
    poly = sympy.Poly(expanded, _I) if expanded.has(_I) else None
    if poly is not None and poly.degree() > 1:
        raise parser.error("an index must be linear in i", "an index such as 2i+1 or i-2",
                           tok=start)
    a = poly.coeff_monomial(_I) if poly is not None else sympy.Integer(0)
    b = sympy.expand(value - a * _I)
    if not (sympy.Integer(a) == a and a.is_Integer and b.is_Integer):
        raise parser.error("an index must have integer coefficients",
                           "an index such as 2i+1 or i-2", tok=start)
    if abs(a) > MAX_RULE_ARITY:
        raise parser.error(f"the factor of i in an index is {_short_int(a)}; at most "
                           f"{MAX_RULE_ARITY} allowed", tok=start)
    if abs(b) > MAX_RULE_INDEX * max(abs(int(a)), 1):
        raise parser.error(f"the offset in an index is {_short_int(b)}; at most "
                           f"{MAX_RULE_INDEX} (times the arity on the left) allowed",
                           tok=start)
    return int(a), int(b), start


def _short_int(value: sympy.Integer) -> str:
    """An integer for a message: written out when short, else by its digit count."""
    text = str(value)
    return text if len(text) <= 20 else f"a {len(text.lstrip('-'))}-digit number"


@dataclass
class _RuleContext:
    atoms: dict[sympy.Symbol, int]


def parse_rules(
    text: str, params: Iterable[str] = ()
) -> tuple[int, dict[int, dict[int, sympy.Expr]]]:
    """Parse refinement rules in the papers' form.

    Each rule reads ``P_{m i + r} = sum_l c_l P_{i + l}``; rules are separated by commas,
    semicolons or new lines. Superscripts such as ``^{k+1}`` are allowed and ignored.

    Returns
    -------
    arity : int
        The common factor m of the left-hand indices.
    rules : dict
        ``rules[r][l] = c_l``: the coefficient of ``P_{i+l}`` in the rule for ``P_{m i + r}``.

    Examples
    --------
    >>> m, rules = parse_rules("P_{2i} = P_i, P_{2i+1} = 1/2 P_i + 1/2 P_{i+1}")
    >>> m, rules[1]
    (2, {0: 1/2, 1: 1/2})
    """
    ctx = _RuleContext(atoms={})

    def point_atom(parser: _Parser) -> tuple[sympy.Expr, int]:
        parser.advance()  # the point name
        if parser.tok.text == "^":
            _skip_superscript(parser)
        a, b, start = _parse_index(parser)
        if parser.tok.text == "^":
            _skip_superscript(parser)
        if a != 1:
            raise parser.error(
                "a point on the right-hand side must be indexed i+l", "an index such as i-1",
                tok=start,
            )
        sym = sympy.Symbol(f"_P{b}")
        ctx.atoms[sym] = b
        return sym, 1

    parser = _Parser(text, params, newline_is_separator=True, point_atom=point_atom)
    arity: int | None = None
    rules: dict[int, dict[int, sympy.Expr]] = {}
    while True:
        while parser.tok.kind == "sep" or parser.tok.text == ",":
            parser.advance()
        if parser.tok.kind == "end":
            break
        lhs = parser.tok
        if lhs.kind != "name" or lhs.text not in _POINT_NAMES:
            raise parser.error("a rule must start with a point", "P_{2i} or P_{2i+1}")
        parser.advance()
        if parser.tok.text == "^":
            _skip_superscript(parser)
        a, r, start = _parse_index(parser)
        if parser.tok.text == "^":
            _skip_superscript(parser)
        if a < 2:
            raise parser.error("the left-hand index must be m*i + r with m >= 2",
                               "an index such as 2i or 2i+1", tok=start)
        if arity is None:
            arity = a
        elif a != arity:
            raise parser.error(f"rules mix arity {arity} and {a}", f"{arity}i + r", tok=start)
        residue, shift = r % a, r // a
        if residue in rules:
            raise parser.error(f"a second rule for P_{{{a}i+{residue}}}", tok=start)
        parser.expect("=")
        ctx.atoms.clear()
        rhs_start = parser.tok
        rhs, _ = parser.expr()
        coefficients: dict[int, sympy.Expr] = {}
        if expansion_terms(rhs) > MAX_EXPANSION_TERMS:
            raise parser.error(f"expanding this right-hand side would build more than "
                               f"{MAX_EXPANSION_TERMS} terms", tok=rhs_start)
        expanded = sympy.expand(rhs)
        remainder = expanded
        for sym, offset in ctx.atoms.items():
            coeff = expanded.coeff(sym)
            if any(coeff.has(other) for other in ctx.atoms):
                raise parser.error("the right-hand side must be linear in the points",
                                   tok=rhs_start)
            remainder -= coeff * sym
            if coeff != 0:
                # P_{m i + r} with r = m*shift + residue reads P_{m (i+shift) + residue}
                coefficients[offset - shift] = coeff
        if sympy.expand(remainder) != 0:
            raise parser.error("the right-hand side has a term without a point",
                               "every term to multiply a point P_{i+l}", tok=rhs_start)
        rules[residue] = coefficients
        if parser.tok.kind not in ("sep", "end") and parser.tok.text != ",":
            raise parser.error(f"unexpected {parser.tok.text!r} after a rule",
                               "',' or a new line between rules")
    if arity is None:
        raise ParseError("no rules found", text, 1, "rules such as P_{2i} = ...")
    if len(rules) < arity:  # rules holds at most one entry a rule, so this loop is short
        missing = [r for r in range(min(arity, len(rules) + 10)) if r not in rules][:10]
        listed = ", ".join(map(str, missing))
        more = "" if len(missing) == arity - len(rules) else ", ..."
        raise ParseError(
            f"rules for {arity - len(rules)} residue(s) ({listed}{more}) of arity {arity} "
            "are missing", text, 1,
            f"one rule for each of P_{{{arity}i}} .. P_{{{arity}i+{arity - 1}}}",
        )
    return arity, rules


def to_text(expr: sympy.Expr) -> str:
    """Write an expression in the grammar this module parses.

    Examples
    --------
    >>> to_text(sympy.Rational(9, 16) + 2 * sympy.Symbol("w"))
    '2*w + 9/16'
    >>> to_text(sympy.Float(0.5, 17) * sympy.Symbol("t"))  # floats as Python prints them
    '0.5*t'
    """
    return _TextPrinter().doprint(expr).replace("**", "^")


class _TextPrinter(sympy.printing.str.StrPrinter):
    """sympy's printer, with floats in Python's shortest form (``0.5``, not
    ``0.50000000000000000``); a float is never exact, so nothing is claimed lost."""

    def _print_Float(self, expr: sympy.Float) -> str:  # noqa: N802 (sympy hook name)
        value = float(expr)
        return repr(value) if math.isfinite(value) else super()._print_Float(expr)
