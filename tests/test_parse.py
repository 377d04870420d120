"""Tests of the safe parser: grammar, exactness, caps, errors with columns, fuzzing."""

from __future__ import annotations

import contextlib

import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from subdiv.core.errors import ParseError
from subdiv.core.parse import (
    MAX_DIGITS,
    MAX_EXPONENT,
    MAX_TEXT_LENGTH,
    parse_assignment,
    parse_expression,
    parse_mask,
    parse_number,
    parse_rules,
    to_text,
)

W, T = sympy.Symbol("w"), sympy.Symbol("t")


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("1/2 + w", sympy.Rational(1, 2) + W),
        ("2w", 2 * W),
        ("3(w+1)", 3 * W + 3),
        ("-2^2", -4),
        ("2^-1", sympy.Rational(1, 2)),
        ("0.05", sympy.Rational(1, 20)),
        ("1e-3", sympy.Rational(1, 1000)),
        (".5", sympy.Rational(1, 2)),
        ("(3 - 2 sqrt(11))/7", (3 - 2 * sympy.sqrt(11)) / 7),
        ("w**2", W**2),
        ("\u22121/16", sympy.Rational(-1, 16)),
        ("9/256 w", sympy.Rational(9, 256) * W),
    ],
)
def test_expressions_are_exact(text: str, expected: sympy.Expr) -> None:
    assert sympy.simplify(parse_expression(text, ["w"]) - expected) == 0


def test_decimals_are_exact_not_floats() -> None:
    value = parse_number("0.1")
    assert value == sympy.Rational(1, 10)
    assert not value.atoms(sympy.Float)


def test_mask_forms() -> None:
    dubuc = [sympy.Rational(c, 16) for c in (-1, 0, 9, 16, 9, 0, -1)]
    assert parse_mask("[-1, 0, 9, 16, 9, 0, -1]/16") == dubuc
    assert parse_mask("1/16*[-1, 0, 9, 16, 9, 0, -1]") == dubuc
    assert parse_mask("[-w, 0, 1/2+w, 1, 1/2+w, 0, -w]", ["w"])[2] == W + sympy.Rational(1, 2)


def test_assignment_values() -> None:
    assert parse_assignment("t=1/2") == ("t", sympy.Rational(1, 2))
    assert parse_assignment("v = -32/329", ["u", "v"]) == ("v", sympy.Rational(-32, 329))
    with pytest.raises(ParseError, match="unknown parameter 'x'"):
        parse_assignment("x=1", ["t"])
    with pytest.raises(ParseError, match="not an assignment"):
        parse_assignment("t")


def test_rules_in_paper_form() -> None:
    m, rules = parse_rules(
        "P_{2i}^{k+1} = P_i^k,\nP^{k+1}_{2i+1} = -1/16 P_{i-1} + 9/16 P_i + 9/16 P_{i+1}"
        " - 1/16 P_{i+2}"
    )
    assert m == 2
    assert rules[0] == {0: 1}
    assert rules[1] == {-1: sympy.Rational(-1, 16), 0: sympy.Rational(9, 16),
                        1: sympy.Rational(9, 16), 2: sympy.Rational(-1, 16)}


def test_rules_with_shifted_left_index_and_parameters() -> None:
    # P_{2i+2} is the even rule of the next coarse index: P_{2(i+1)} = P_{i+1}
    _, rules = parse_rules("P_{2i+2} = P_{i+1}; P_{2i+1} = (1/2 + w) P_i + (1/2 - w) P_{i+1}",
                           ["w"])
    assert rules[0] == {0: 1}
    assert rules[1][0] == W + sympy.Rational(1, 2)


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("P_{2i} = P_i", "missing"),
        ("P_{2i} = P_i, P_{3i+1} = P_i", "mix arity"),
        ("P_{2i} = P_i + 1, P_{2i+1} = P_i", "without a point"),
        ("P_{2i} = P_i P_{i+1}, P_{2i+1} = P_i", "linear"),
        ("P_{2i} = P_{2i}, P_{2i+1} = P_i", "must be indexed i"),
        ("P_{i} = P_i", "m >= 2"),
        ("P_{2i} = P_i, P_{2i} = P_i", "second rule"),
    ],
)
def test_bad_rules(text: str, fragment: str) -> None:
    with pytest.raises(ParseError, match=fragment):
        parse_rules(text)


def test_errors_carry_column_and_expectation() -> None:
    with pytest.raises(ParseError) as info:
        parse_expression("1 + * 2")
    assert info.value.column == 5
    assert "expected" in str(info.value)
    with pytest.raises(ParseError) as info:
        parse_expression("1 + x", ["w"])
    assert info.value.column == 5
    assert "unknown name 'x'" in str(info.value)


@pytest.mark.parametrize(
    "text",
    [
        "__import__('os').system('true')",
        "w.__class__",
        "lambda: 1",
        "exp(1)",
        "1/0",
        "0^-1",
        "sqrt(-1)",
        "2^(1/2)",
        "w^w",
        "(1",
        "[1, 2",
        "",
    ],
)
def test_rejects_everything_outside_the_grammar(text: str) -> None:
    with pytest.raises(ParseError):
        parse_expression(text, ["w"])


def test_caps() -> None:
    with pytest.raises(ParseError, match="characters long"):
        parse_expression("1+" * (MAX_TEXT_LENGTH // 2 + 1))
    with pytest.raises(ParseError, match="digits"):
        parse_number("1" * (MAX_DIGITS + 1))
    with pytest.raises(ParseError, match="exceeds"):
        parse_number(f"2^{MAX_EXPONENT + 1}")
    with pytest.raises(ParseError, match="exponent"):
        parse_number("1e999")
    with pytest.raises(ParseError, match="bits"):
        parse_number("(((9^64)^64)^64)")
    with pytest.raises(ParseError, match="degree"):
        parse_expression("((w^64)^64)", ["w"])
    with pytest.raises(ParseError, match="nesting"):
        parse_number("-" * 500 + "1")
    with pytest.raises(ParseError, match="nesting"):
        parse_number("(" * 300 + "1" + ")" * 300)


def test_parameter_names_are_validated() -> None:
    with pytest.raises(ParseError, match="reserved"):
        parse_expression("1", ["sqrt"])
    with pytest.raises(ParseError, match="invalid parameter name"):
        parse_expression("1", ["2w"])


# round trips -------------------------------------------------------------------------

_atoms = st.one_of(
    st.integers(-50, 50).map(sympy.Integer),
    st.fractions(max_denominator=64).map(lambda f: sympy.Rational(f.numerator, f.denominator)),
    st.sampled_from([W, T, sympy.sqrt(2), sympy.sqrt(11)]),
)
_exprs = st.recursive(
    _atoms,
    lambda sub: st.one_of(
        st.tuples(sub, sub).map(lambda ab: ab[0] + ab[1]),
        st.tuples(sub, sub).map(lambda ab: ab[0] * ab[1]),
        st.tuples(sub, sub).map(lambda ab: ab[0] - ab[1]),
        st.tuples(sub, st.integers(0, 3)).map(lambda be: be[0] ** be[1]),
    ),
    max_leaves=8,
)


@settings(max_examples=150, deadline=None)
@given(_exprs)
def test_to_text_round_trips(expr: sympy.Expr) -> None:
    back = parse_expression(to_text(expr), ["w", "t"])
    assert sympy.simplify(back - expr) == 0


_alphabet = st.sampled_from([*"0123456789.+-*/^()[],=_ {}eEwtPpisqr\n;", "sqrt", "**"])


@settings(max_examples=400, deadline=None)
@given(st.lists(_alphabet, max_size=40).map("".join))
def test_fuzzed_text_raises_only_parse_errors(text: str) -> None:
    for parse in (
        lambda s: parse_expression(s, ["w", "t"]),
        lambda s: parse_mask(s, ["w"]),
        lambda s: parse_rules(s, ["w"]),
        lambda s: parse_assignment(s, ["w", "t"]),
    ):
        with contextlib.suppress(ParseError):
            parse(text)


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=60))
def test_arbitrary_unicode_raises_only_parse_errors(text: str) -> None:
    with contextlib.suppress(ParseError):
        parse_expression(text, ["w"])


def test_to_text_prints_floats_shortest_and_round_trips() -> None:
    import sympy

    from subdiv.core.mask import exact_value
    from subdiv.core.parse import parse_expression, to_text

    for value in (0.5, 0.1, -0.015625, 1e-20, 123456789.123, 2.0**-60):
        text = to_text(exact_value(value))
        assert text == repr(value)
        assert float(parse_expression(text)) == value
    assert to_text(sympy.Float(0.1, 17) + sympy.Symbol("w")) == "w + 0.1"
