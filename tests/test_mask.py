"""Tests of the exact Mask: construction, algebra, substitution, conversion, identity."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from subdiv.core.errors import MaskError, ParameterError
from subdiv.core.mask import Mask

W = sympy.Symbol("w")
DUBUC = Mask(["-1/16", 0, "9/16", 1, "9/16", 0, "-1/16"], start=-3)


def test_trailing_zeros_are_trimmed_and_start_adjusted() -> None:
    mask = Mask([0, 0, 1, 2, 1, 0], start=-4)
    assert mask.coefficients == (1, 2, 1)
    assert mask.support == (-2, 0)


def test_rules_follow_the_documented_convention() -> None:
    # p^{k+1}_{2i+1} uses a_{1-2l} for p_{i+l}
    rules = DUBUC.rules()
    assert rules[0] == {0: 1}
    assert rules[1] == {-1: Fraction(-1, 16), 0: Fraction(9, 16), 1: Fraction(9, 16),
                        2: Fraction(-1, 16)}
    assert Mask.from_rules(rules, 2) == DUBUC


def test_symbol_and_sum_rules() -> None:
    z = sympy.Symbol("z")
    assert sympy.expand(DUBUC.symbol() - (-z**3 + 9 * z + 16 + 9 / z - z**-3) / 16) == 0
    assert DUBUC.sum_rules() == (1, 1)
    assert DUBUC.satisfies_sum_rules()
    assert not Mask([1, 1, 1], start=0).satisfies_sum_rules()


def test_product_and_division_by_the_sum_factor() -> None:
    one_plus_z = Mask([1, 1], start=0)
    cubic = Mask(["1/8", "1/2", "3/4", "1/2", "1/8"], start=-2)
    assert (cubic.divide_by_sum_factor() * one_plus_z) == cubic
    assert cubic.sum_factor_multiplicity() == 4
    assert DUBUC.sum_factor_multiplicity() == 4
    with pytest.raises(MaskError, match="does not divide"):
        Mask([1, 2, 4], start=0).divide_by_sum_factor()


def test_ternary_division() -> None:
    ternary = Mask([1, 2, 3, 2, 1], start=-2, arity=3).scale("1/3")
    assert ternary.sum_factor_multiplicity() == 2
    assert ternary.satisfies_sum_rules()


def test_parametric_division_holds_identically() -> None:
    four = Mask(["-w", 0, "1/2+w", 1, "1/2+w", 0, "-w"], start=-3, params=["w"])
    assert four.sum_factor_multiplicity() == 2  # generic w; higher only at w = 1/16
    assert four.subs(w="1/16").sum_factor_multiplicity() == 4


def test_substitution_exact_and_float() -> None:
    four = Mask(["-w", 0, "1/2+w", 1, "1/2+w", 0, "-w"], start=-3, params=["w"])
    exact = four.subs(w="1/16")
    assert exact == DUBUC and exact.is_exact
    floated = four.subs(w=0.0625)
    assert not floated.is_exact
    np.testing.assert_allclose(floated.to_numpy(), DUBUC.to_numpy(), rtol=0, atol=1e-16)
    with pytest.raises(ParameterError, match="unknown parameter"):
        four.subs(t=1)
    with pytest.raises(ParameterError, match="not bound"):
        four.to_numpy()
    with pytest.raises(ParameterError, match="finite"):
        four.subs(w=float("nan"))


def test_power_step_is_the_two_level_mask() -> None:
    chaikin = Mask.from_text("[1, 3, 3, 1]/4")
    two = chaikin.power_step(2)
    assert two.arity == 4
    z = sympy.Symbol("z")
    expected = sympy.expand(chaikin.symbol(z) * chaikin.symbol(z**2))
    assert sympy.expand(two.symbol(z) - expected) == 0


def test_immutable_hashable_equal() -> None:
    a = Mask([Fraction(1, 2), 1, Fraction(1, 2)], start=-1)
    b = Mask(["1/2", "1", "0.5"], start=-1)
    assert a == b and hash(a) == hash(b)
    assert a != a.shift(1)
    assert len({a, b}) == 1
    with pytest.raises(AttributeError):
        a.start = 3  # type: ignore[misc]


def test_repr_is_evaluable_and_latex() -> None:
    four = Mask(["-w", 0, "1/2+w", 1, "1/2+w", 0, "-w"], start=-3, params=["w"])
    for mask in (DUBUC, four, Mask([0.25, 0.5, 0.25], start=-1),
                 Mask(["(1+sqrt(3))/4", "(3+sqrt(3))/4", "(3-sqrt(3))/4", "(1-sqrt(3))/4"])):
        assert eval(repr(mask), {"Mask": Mask}) == mask  # our own repr, not user text
    assert DUBUC._repr_latex_().startswith("$a(z) =")


def test_bad_construction() -> None:
    with pytest.raises(MaskError, match="arity"):
        Mask([1, 1], arity=1)
    with pytest.raises(MaskError, match="non-zero"):
        Mask([0, 0])
    with pytest.raises(MaskError, match="sequence"):
        Mask("[1, 1]")  # type: ignore[arg-type]
    with pytest.raises(ParameterError, match="undeclared"):
        Mask([W, 1], params=["t"])


def test_grid_shift() -> None:
    assert DUBUC.grid_shift() == 0
    cubic = Mask.from_text("[1, 3, 3, 1]/4")
    assert cubic.grid_shift() == sympy.Rational(1, 2)
    assert cubic.grid_shift() == sympy.Rational(1, 2)  # memoised value, same answer


def test_to_numpy_returns_independent_copies() -> None:
    # to_numpy is memoised; a caller changing its array must not change the mask.
    cubic = Mask.from_text("[1, 3, 3, 1]/4")
    first = cubic.to_numpy()
    first[:] = -1.0
    assert cubic.to_numpy().tolist() == [0.25, 0.75, 0.75, 0.25]
    assert cubic.to_numpy(np.float32).dtype == np.float32


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(-9, 9), min_size=1, max_size=6),
       st.lists(st.integers(-9, 9), min_size=1, max_size=6), st.integers(2, 4))
def test_division_inverts_multiplication(quotient: list[int], _unused: list[int],
                                         arity: int) -> None:
    if not any(quotient):
        return
    q = Mask(quotient, start=-1, arity=arity)
    factor = Mask([1] * arity, start=0, arity=arity)
    assert (q * factor).divide_by_sum_factor() == q
