"""Symbol analysis: sum rules, factor multiplicity, difference masks for any arity."""

from __future__ import annotations

import pytest
import sympy

from subdiv.analysis import NotConvergentError, analyse_symbol, difference_mask
from subdiv.core.catalog import scheme
from subdiv.core.errors import SubdivError
from subdiv.core.mask import Mask, Z


@pytest.mark.parametrize("arity", [2, 3, 4])
@pytest.mark.parametrize("degree", [1, 2, 3])
def test_bspline_difference_masks_any_arity(arity: int, degree: int) -> None:
    # a(z) = m sigma^{d+1} / m^{d+1}; a^(n) = (m z^{m-1})^n a / sigma^n is again a B-spline
    mask = scheme("b-spline", degree=degree, arity=arity).mask
    info = analyse_symbol(mask)
    assert info.sum_rules_hold and info.multiplicity == degree + 1
    sigma = sum(Z**i for i in range(arity))
    for n in range(1, degree + 2):
        expected = sympy.expand((arity * Z ** (arity - 1)) ** n * mask.symbol() / sigma**n)
        got = difference_mask(mask, n).symbol()
        assert sympy.simplify(got - expected) == 0


def test_difference_mask_matches_binary_formula() -> None:
    mask = scheme("wang-li-2018").mask
    for n in range(1, 5):
        expected = sympy.cancel((2 * Z / (1 + Z)) ** n * mask.symbol())
        assert sympy.simplify(difference_mask(mask, n).symbol() - expected) == 0


def test_difference_mask_missing_is_clear_error() -> None:
    with pytest.raises(NotConvergentError, match="S_5 does not exist"):
        difference_mask(scheme("wang-li-2018").mask, 5)
    assert issubclass(NotConvergentError, SubdivError)


def test_sum_rules_solved_exactly() -> None:
    t = sympy.Symbol("t")
    info = analyse_symbol(Mask([1, t, 1], start=-1, params=["t"]).scale(sympy.Rational(1, 2)))
    assert not info.sum_rules_hold
    assert info.sum_rule_solutions == ((("t", sympy.Integer(2)),),)
    assert "not convergent" in str(info.convergence_reason)


def test_non_convergent_reported_not_raised() -> None:
    info = analyse_symbol(Mask.from_text("[1, 2, 3]/4"))
    assert not info.sum_rules_hold and info.difference_masks == ()
    assert "sum rules fail" in info.convergence_reason
    assert info.to_dict()["not_convergent_reason"]


def test_special_values_ternary() -> None:
    # HIDS ternary 4-point: the generic multiplicity and where it rises
    info = analyse_symbol(scheme("ternary-four-point").mask)
    assert info.multiplicity >= 2
    for s in info.higher:
        bound = scheme("ternary-four-point", **{k: v for k, v in s.values}).mask
        assert bound.sum_factor_multiplicity() == s.multiplicity > info.multiplicity


def test_result_objects_are_immutable() -> None:
    info = analyse_symbol(scheme("chaikin").mask)
    with pytest.raises(AttributeError):
        info.multiplicity = 7  # type: ignore[misc]
    assert "divides a(z) 3 time(s)" in str(info)
    assert info.to_dict()["difference_masks"][0]["mask"] == ["1/2", "1", "1/2"]
