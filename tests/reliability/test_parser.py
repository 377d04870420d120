"""Reliability of the parser and of exact values (issue 11, audit findings W1, E1-E3, E6, E7,
H1, H2, H5 grid_shift, K5): every input ends in a value or a SubdivError, bound values and
coefficients stay real and finite, and expansion work is capped before it starts."""

from __future__ import annotations

import math
import sys
from contextlib import AbstractContextManager, suppress
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import sympy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import subdiv
from subdiv.core.errors import (
    MAX_MESSAGE_LENGTH,
    MaskError,
    ParameterError,
    ParseError,
    SubdivError,
    WorkLimitError,
)
from subdiv.core.mask import MAX_MASK_ARITY, MAX_MASK_SPAN, MAX_MASK_START, Mask
from subdiv.core.parse import (
    MAX_EXPANSION_TERMS,
    MAX_RULE_ARITY,
    expansion_terms,
    parse_assignment,
    parse_expression,
    parse_mask,
    parse_rules,
)
from subdiv.core.scheme import Scheme

from .isolated import run_isolated

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "fuzz"))
from _harness import time_cap


def hang_guard(seconds: int = 20) -> AbstractContextManager[None]:
    """Fail (a HangError, instead of hanging the suite) when a call runs far past any cap."""
    return time_cap(seconds)

CORPUS = Path(__file__).resolve().parents[2] / "fuzz" / "corpus" / "parsers"
RADICALS_32 = "(sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7))^32"


@pytest.fixture
def expand_calls(monkeypatch: pytest.MonkeyPatch) -> list[sympy.Basic]:
    """Every expression handed to sympy.expand while the test runs."""
    calls: list[sympy.Basic] = []
    real = sympy.expand

    def spy(expr: sympy.Basic, *args: object, **kwargs: object) -> sympy.Basic:
        calls.append(expr)
        return real(expr, *args, **kwargs)

    monkeypatch.setattr(sympy, "expand", spy)
    return calls


# W1: exact values stay real and finite ------------------------------------------------

def test_zero_denominator_after_binding_is_refused_with_the_position() -> None:
    family = Scheme.from_mask("[1/w, 1, 1]", params=["w"])
    with pytest.raises(MaskError, match=r"coefficient 0 \(a_\{-1\}\) is zoo.*not finite") as err:
        family.bind(w="0")
    assert "w=0" in str(err.value)


@pytest.mark.parametrize("value", [sympy.I, sympy.sqrt(-2), 1 + sympy.I, "sqrt(-1)"])
def test_complex_parameter_values_are_refused(value: object) -> None:
    with pytest.raises(SubdivError, match=r"parameter w|square root") as err:
        subdiv.scheme("four-point").bind(w=value)
    assert isinstance(err.value, ParameterError | ParseError)


@pytest.mark.parametrize("value", [sympy.nan, sympy.oo, -sympy.oo, sympy.zoo,
                                   sympy.Float("1e400"), float("nan"), float("inf")])
def test_non_finite_parameter_values_are_refused(value: object) -> None:
    with pytest.raises(ParameterError, match=r"parameter w"):
        subdiv.scheme("four-point").bind(w=value)


def test_square_root_of_a_negative_bound_value_is_refused() -> None:
    family = Scheme.from_mask("[sqrt(w), 1, 1]", params=["w"])
    with pytest.raises(MaskError, match=r"coefficient 0 .* not real"):
        family.bind(w="-1")
    assert family.bind(w="4").mask.coefficients[0] == 2  # a real root is fine


def test_hidden_zero_denominator_in_a_mask_is_refused() -> None:
    # (1+sqrt(2))^2 - 3 - 2 sqrt(2) is 0, which only the expansion shows
    with pytest.raises(MaskError, match=r"coefficient 0 .* not finite"):
        Scheme.from_mask("[1/((1+sqrt(2))^2-3-2sqrt(2)), 1]")


def test_imaginary_sympy_coefficients_are_refused_but_real_ones_with_i_cancel() -> None:
    with pytest.raises(MaskError, match=r"coefficient 1 .* not real"):
        Mask([1, sympy.I, 1])
    assert Mask([(1 + sympy.I) * (1 - sympy.I)]).coefficients == (2,)


def test_every_catalogue_scheme_still_builds_and_binds() -> None:
    from subdiv.core.catalog import names

    for name in names():
        s = subdiv.scheme(name)
        assert s.mask.arity >= 2
        if s.parameters:  # 1/3 is inside every family's parameter window
            bound = s.bind({p: "1/3" for p in s.parameters})
            assert all(c.is_real for c in bound.mask.coefficients)


# E1, E2: huge integers and coefficients beyond float range --------------------------

@pytest.mark.parametrize("start", [2**63, -(2**70), MAX_MASK_START + 1])
def test_huge_start_is_a_mask_error(start: int) -> None:
    with pytest.raises(MaskError, match=r"start"):
        Mask([1, 1], start=start)
    with pytest.raises(MaskError, match=r"start"):
        Scheme.from_mask("[1, 1]", offset=start)


@pytest.mark.parametrize("arity", [2**31, 2**70, MAX_MASK_ARITY + 1])
def test_huge_arity_is_a_mask_error(arity: int) -> None:
    with pytest.raises(MaskError, match="arity"):
        Mask([1, 1], arity=arity)
    with pytest.raises(MaskError, match="arity"):
        Scheme.from_mask("[1, 1]", arity=arity)
    assert Mask([1] * 3, arity=3).submask_sums() == (1, 1, 1)


def test_huge_rules_offset_is_a_subdiv_error() -> None:
    with pytest.raises(SubdivError):
        Scheme.from_rules("P_{2i} = P_i, P_{2i+1} = P_i", offset=2**64)
    with pytest.raises(SubdivError):
        Scheme.from_rules("P_{2i} = P_i, P_{2i+1} = P_i", offset=1.5)


def test_largest_start_allowed_still_refines_the_same() -> None:
    pts = np.eye(4, 2)
    near = Mask([1, 1], start=-2)  # the same scheme as start 0 up to an index shift
    assert subdiv.refine(near, pts, 1).shape == subdiv.refine(Mask([1, 1]), pts, 1).shape


@pytest.mark.parametrize("make", [
    lambda: Scheme.from_mask("[(10^64)^5, 1, 1]"),
    lambda: subdiv.scheme("four-point").bind(w=10**400),
    lambda: subdiv.scheme("four-point").bind(w=Fraction(10**400, 3)),
])
def test_coefficients_beyond_float_range_are_a_mask_error_in_refine(make) -> None:
    scheme = make()  # exact values: fine to build and print
    assert str(scheme)
    with pytest.raises(MaskError, match=r"beyond the float range"):
        subdiv.refine(scheme, np.eye(4, 2))


def test_huge_exact_parameter_is_refused_by_its_bit_size() -> None:
    with pytest.raises(ParameterError, match=r"bits"):
        subdiv.scheme("four-point").bind(w=10**4000)


# E3, H2, K5: rule text --------------------------------------------------------------

@pytest.mark.parametrize("text", ["P^{", "P_{2i}^{", "P_{2i}^{k", "P_{2i} = P_i^{", "P_"])
def test_unclosed_rule_text_is_a_parse_error(text: str) -> None:
    with pytest.raises(ParseError):
        parse_rules(text)
    with pytest.raises(ParseError):
        Scheme.from_rules(text)


def test_point_inside_an_index_is_a_parse_error() -> None:
    # found by fuzz/fuzz_parsers.py (corpus: crash-point-inside-an-index): a TypeError before
    text = ("P_{2i} = P_i, P_{2i+1} = -1/16 P_{i -1/16 P_{i-1} + 9/16 P_{i+1}i+1} - "
            "1/_{i+2}")
    with pytest.raises(ParseError, match=r"unknown name 'P'"):
        parse_rules(text)
    with pytest.raises(ParseError, match=r"unknown name .w."):
        parse_rules("P_{2i} = P_{i+w}, P_{2i+1} = P_i", params=["w"])


@pytest.mark.parametrize("index", ["2/i", "1/(i+1)", "sqrt(i)", "i^-1", "(i+1)/(i-1)"])
def test_non_polynomial_index_is_a_parse_error(index: str) -> None:
    # found by fuzz/fuzz_parsers.py (corpus: crash-division-by-i-in-an-index)
    with pytest.raises(ParseError, match="linear in i"):
        parse_rules(f"P_{{{index}}} = P_i")


@pytest.mark.parametrize("text", ["P_{10^9 i} = P_i", "P_{10^6 i} = P_i",
                                  f"P_{{{MAX_RULE_ARITY + 1} i}} = P_i"])
def test_huge_rule_arity_is_refused_before_listing_residues(text: str) -> None:
    with hang_guard(), pytest.raises(ParseError, match=f"at most {MAX_RULE_ARITY}") as err:
        parse_rules(text)
    assert len(str(err.value)) < 200


def test_missing_residues_message_is_short() -> None:
    with pytest.raises(ParseError, match=r"1023 residue\(s\) \(1, 2, .*\.\.\.\)") as err:
        parse_rules("P_{1024 i} = P_i")
    assert len(str(err.value)) < 300


@pytest.mark.parametrize("text", ["P_{2i} = P_{i+10^64}, P_{2i+1} = P_i",
                                  "P_{2i+10^9} = P_i, P_{2i+1} = P_i"])
def test_huge_rule_indices_are_refused(text: str) -> None:
    with hang_guard(), pytest.raises(ParseError, match=r"offset"):
        parse_rules(text)


def test_dense_span_from_sparse_rules_is_refused_before_it_is_built() -> None:
    with hang_guard(), pytest.raises(WorkLimitError, match=f"at most {MAX_MASK_SPAN}"):
        Mask.from_rules({0: {0: 1, 10**7: 1}, 1: {0: 1}}, arity=2)
    # the widest index rule text allows still builds, and exactly
    s = Scheme.from_rules("P_{2i} = P_{i+10000}, P_{2i+1} = P_i")
    assert s.mask.coefficient(-20000) == 1 and len(s.mask) == 20002


# H1: the cost of symbolic expansion is estimated first --------------------------------

def test_radical_power_is_refused_before_expansion(expand_calls: list) -> None:
    with hang_guard(), pytest.raises(WorkLimitError, match=r"parameter t.*terms"):
        subdiv.scheme("wang-li-2018").bind(t=RADICALS_32)
    assert not any(isinstance(e, sympy.Pow) and e.exp >= 32 for e in expand_calls)


@pytest.mark.parametrize("text, params", [
    ("[(a+b+c+d)^32, 1, 1]", "abcd"),
    ("[(a+b+c+d+e+f+g+h)^64, 1, 1]", "abcdefgh"),
    ("[(t+u+v+w)^24, 1, 1]", "tuvw"),
    ("[(a+b+c)^64, 1, 1]", "abc"),
    ("[1, (sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7)+sqrt(11)+sqrt(13))^64]", ""),
])
def test_multinomial_masks_are_refused_before_expansion(expand_calls: list, text: str,
                                                        params: str) -> None:
    with hang_guard(), pytest.raises(WorkLimitError, match=r"coefficient .*terms"):
        Scheme.from_mask(text, params=list(params))
    assert expand_calls == []


def test_bound_value_expanding_inside_a_coefficient_is_refused(expand_calls: list) -> None:
    # t^2 with t = (sum of 4 radicals)^16 becomes a 64th power only after binding
    with hang_guard(), pytest.raises(WorkLimitError):
        Scheme.from_mask("[t^2, 1, 1]", params=["t"]).bind(
            t="(sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7))^8")
    assert not any(isinstance(e, sympy.Pow) and e.exp >= 16 for e in expand_calls)


def test_scaled_mask_text_is_checked_before_expansion(expand_calls: list) -> None:
    with pytest.raises(ParseError, match=r"mask coefficient 0"):
        parse_mask("(a+b+c+d)^8 * [(a+b+c+d)^8, 1]", params=list("abcd"))
    assert expand_calls == []


def test_moderate_powers_are_still_expanded_exactly() -> None:
    w = sympy.Symbol("w")
    mask = Scheme.from_mask("[(1+w)^64, 1]", params=["w"]).mask
    assert sympy.Poly(mask.coefficients[0], w).all_coeffs() == [
        math.comb(64, k) for k in range(65)]
    assert Scheme.from_mask("[(1+sqrt(2))^64, 1]").mask.coefficients[0] == sympy.expand(
        (1 + sympy.sqrt(2)) ** 64)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.sampled_from(list("abcdw")), min_size=1, max_size=4),
       st.integers(1, 9), st.integers(0, 3))
def test_expansion_terms_bounds_the_terms_sympy_builds(names: list, power: int,
                                                       extra: int) -> None:
    """Independent check: the estimate is at least the number of terms of the expansion."""
    symbols = [sympy.Symbol(n) for n in names]
    expr = (sum(symbols) + sympy.sqrt(2) * extra) ** power * (symbols[0] + 1)
    expanded = sympy.expand(expr)
    assert expansion_terms(expr, cap=10**9) >= len(sympy.Add.make_args(expanded))


def test_expansion_terms_matches_the_multinomial_count() -> None:
    a, b, c, d = sympy.symbols("a b c d")
    for power in (2, 5, 9):
        out_terms = len(sympy.Add.make_args(sympy.expand((a + b + c + d) ** power)))
        assert out_terms == math.comb(power + 3, 3)
        assert expansion_terms((a + b + c + d) ** power, cap=10**9) == 4 + out_terms
    assert expansion_terms((a + b + c + d) ** 32) == MAX_EXPANSION_TERMS + 1


# K5: error messages are capped ---------------------------------------------------------

def test_error_messages_are_capped() -> None:
    err = SubdivError("x" * 8_000_000)
    assert len(str(err)) < MAX_MESSAGE_LENGTH + 100
    assert "characters omitted" in str(err)
    long_name = "a" * 19_000
    with pytest.raises(ParseError) as caught:
        parse_expression(f"1 + {long_name}")
    assert len(str(caught.value)) < MAX_MESSAGE_LENGTH + 100
    assert str(SubdivError("short")) == "short"


# H5: grid_shift is linear time and equals the first moment ---------------------------

@pytest.mark.parametrize("kind", ["rational", "float", "symbolic"])
def test_grid_shift_equals_the_first_moment(kind: str) -> None:
    rng = np.random.default_rng(7)
    if kind == "rational":
        coeffs = [Fraction(int(p), int(q)) for p, q in zip(rng.integers(-9, 9, 400),
                                                            rng.integers(1, 12, 400),
                                                            strict=True)]
    elif kind == "float":
        coeffs = list(rng.standard_normal(400))
    else:
        coeffs = [f"{k}/7 + w/{k % 5 + 1}" for k in range(40)]
    mask = Mask(coeffs, start=-17, arity=3, params=["w"] if kind == "symbolic" else None)
    naive = sympy.Integer(0)
    for e, c in mask.items():
        naive += e * c
    expected = naive / 6
    got = mask.grid_shift()
    if kind == "float":
        assert float(got) == pytest.approx(float(expected), rel=1e-12, abs=1e-12)
    else:
        assert sympy.expand(got - expected) == 0


def test_grid_shift_of_a_long_float_mask_makes_few_sympy_objects(
        monkeypatch: pytest.MonkeyPatch) -> None:
    mask = Mask(np.random.default_rng(1).random(20_000), start=-10_000)
    calls = []
    real_add = sympy.Add.__new__
    monkeypatch.setattr(sympy.Add, "__new__", staticmethod(
        lambda cls, *a, **k: calls.append(1) or real_add(cls, *a, **k)))
    mask.grid_shift()
    assert len(calls) < 10  # the old running sum built one Add a coefficient


# E6: an unusable SUBDIV_MEMORY_LIMIT does not stop the import -----------------------

@pytest.mark.parametrize("text, expected", [("abc", 2 * 1024**3), ("nan", 2 * 1024**3),
                                            ("-5", 2 * 1024**3), ("1e9", 10**9),
                                            ("123456789", 123456789)])
def test_memory_limit_environment_variable(text: str, expected: int) -> None:
    out = run_isolated("""
        import warnings
        assert subdiv.DEFAULT_MEMORY_LIMIT == EXPECTED, subdiv.DEFAULT_MEMORY_LIMIT
        subdiv.refine('chaikin', np.eye(4, 2))
    """.replace("EXPECTED", str(expected)), env={"SUBDIV_MEMORY_LIMIT": text})
    assert out["outcome"] == "ok", out


# E7: ranges on irrational coefficients ------------------------------------------------

def test_ranges_on_irrational_coefficients_is_a_range_error() -> None:
    from subdiv.analysis.errors import RangeError
    from subdiv.analysis.ranges import one_parameter_ranges

    mask = Scheme.from_mask("[-w*sqrt(2)/32, 0, 1/2+w*sqrt(2)/32, 1, 1/2+w*sqrt(2)/32, 0, "
                            "-w*sqrt(2)/32]", params=["w"]).mask
    with pytest.raises(RangeError, match=r"rational coefficients"):
        one_parameter_ranges(mask, "w", lmax=1)
    # the same family written rationally (w = s/sqrt(2)) works
    rational = Scheme.from_mask("[-s/16, 0, 1/2+s/16, 1, 1/2+s/16, 0, -s/16]",
                                params=["s"]).mask
    assert one_parameter_ranges(rational, "s", lmax=1, nmax=0).orders


# property tests: text -> value or ParseError --------------------------------------------

_ATOMS = st.sampled_from(["0", "1", "2", "10", "0.5", "1e3", "w", "t", "sqrt(2)", "sqrt(w)",
                          "P_i", "P_{i+1}", "P_{2i}", "i"])
_OPS = st.sampled_from(["+", "-", "*", "/", "^", "(", ")", "[", "]", ",", "=", " ", "^{",
                        "}", "_", ";", "\n"])
_TEXT = st.one_of(
    st.lists(st.one_of(_ATOMS, _OPS), max_size=30).map("".join),
    st.text(max_size=40),
    st.builds(lambda b, e: f"({b})^{e}", st.lists(_ATOMS, min_size=1, max_size=6).map(
        "+".join), st.integers(-70, 70)),
)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_TEXT)
def test_parsers_return_a_value_or_a_parse_error(text: str) -> None:
    with hang_guard():
        for parse in (lambda s: parse_expression(s, ["w", "t"]),
                      lambda s: parse_mask(s, ["w", "t"]),
                      lambda s: parse_rules(s, ["w", "t"]),
                      lambda s: parse_assignment(s, ["w", "t"])):
            with suppress(ParseError):
                parse(text)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_TEXT)
def test_text_to_scheme_gives_a_scheme_or_a_subdiv_error(text: str) -> None:
    with hang_guard():
        for build in (lambda s: Scheme.from_mask(s, params=["w", "t"]),
                      lambda s: Scheme.from_rules(s, params=["w", "t"]),
                      lambda s: subdiv.scheme("wang-li-2018").bind(t=s)):
            with suppress(SubdivError):
                build(text)


def test_fuzz_corpus_replays() -> None:
    """Inputs the fuzzer (fuzz/fuzz_parsers.py) found, replayed through its target."""
    import importlib.util

    spec = importlib.util.spec_from_file_location("fuzz_parsers",
                                                  CORPUS.parents[1] / "fuzz_parsers.py")
    assert spec is not None and spec.loader is not None
    fuzz_parsers = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fuzz_parsers)
    files = sorted(CORPUS.glob("*"))
    assert files, "the corpus holds at least the seed inputs"
    with hang_guard(60):
        for path in files:
            fuzz_parsers.check_one(path.read_bytes())
