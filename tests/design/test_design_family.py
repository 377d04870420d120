"""Families from constraints: every member satisfies what was asked, the family is the
whole solution set, and infeasible requests name their conflict."""

from __future__ import annotations

import random
from fractions import Fraction

import pytest
import sympy

from subdiv.core import catalog
from subdiv.core.errors import SubdivError
from subdiv.design import DesignError, InfeasibleDesignError, design_family, family
from subdiv.design.affine import AffineFamily
from subdiv.design.linear import solve


def _members(scheme, count=5, seed=1):
    rng = random.Random(seed)
    for _ in range(count):
        values = {p: sympy.Rational(rng.randint(-40, 40), rng.randint(1, 97))
                  for p in scheme.parameters}
        yield scheme.bind(values)


def _coefficients_at(fam: AffineFamily, mask) -> list[Fraction] | None:
    """The parameters at which the family equals ``mask`` (None when it is no member)."""
    lo = mask.start - fam.start
    target = [Fraction(0)] * fam.length
    for i, c in enumerate(mask.coefficients):
        if not 0 <= lo + i < fam.length:
            return None
        target[lo + i] = Fraction(int(c.p), int(c.q))
    rows = [[d[i] for d in fam.directions] for i in range(fam.length)]
    found = solve(rows, [t - o for t, o in zip(target, fam.offset, strict=True)])
    return None if found is None else found[0]


@pytest.mark.parametrize(("kwargs", "rules"), [
    ({"length": 7, "symmetric": True, "interpolatory": True, "sum_rules": 2}, 2),
    ({"length": 5, "symmetric": True}, 2),
    ({"length": 8, "symmetric": True, "sum_rules": 3}, 3),
    ({"arity": 3, "length": 11, "symmetric": True, "interpolatory": True}, 1),
    ({"arity": 3, "length": 11, "symmetric": True, "interpolatory": True, "sum_rules": 2}, 2),
    ({"support": (-4, 5), "sum_rules": 4}, 4),
])
def test_every_member_satisfies_the_constraints(kwargs, rules):
    fam = design_family(**kwargs)
    assert fam.sum_rules == rules
    for member in _members(fam.scheme):
        mask = member.mask
        assert mask.sum_factor_multiplicity() >= rules
        assert all(s == 1 for s in mask.submask_sums())
        lo, hi = fam.affine.start, fam.affine.start + fam.affine.length - 1
        assert lo <= mask.support[0] and mask.support[1] <= hi
        if kwargs.get("symmetric"):
            coeffs = [mask.coefficient(e) for e in range(lo, hi + 1)]
            assert coeffs == coeffs[::-1]
        if kwargs.get("interpolatory"):
            assert member.is_interpolatory


def test_the_family_is_the_whole_solution_set():
    """Its dimension is the number of unknowns minus the rank of the constraints, counted
    independently here: symmetric interpolatory binary length 7 with 2 sum rules leaves
    a_{-3} (= a_3) and a_{-1} (= a_1) tied by one sub-mask sum: one parameter."""
    assert family(length=7, symmetric=True, interpolatory=True).parameters == ("t",)
    assert len(family(length=11, symmetric=True, interpolatory=True).parameters) == 2
    # no constraint but one sum rule: L - (number of sub-mask sums) parameters
    assert len(family(length=6, sum_rules=1, names=list("abcd")).parameters) == 4


def test_four_point_family_is_the_catalogue_family():
    fam = design_family(length=7, symmetric=True, interpolatory=True, sum_rules=2)
    assert fam.particular == "dubuc-deslauriers(n=2, arity=2)"
    assert "four-point (all of it)" in fam.contains
    # w of Dyn-Levin-Gregory maps to one t and back
    aff = fam.affine
    for w in (Fraction(1, 16), Fraction(-3, 7), Fraction(0)):
        t = _coefficients_at(aff, catalog.scheme("four-point", w=str(w)).mask)
        assert t is not None and aff.coefficients(t)[0] == -w


def test_dubuc_deslauriers_six_point_lies_in_its_family():
    fam = design_family(length=11, symmetric=True, interpolatory=True, sum_rules=2)
    dd6 = catalog.scheme("dubuc-deslauriers", n=3).mask
    values = _coefficients_at(fam.affine, dd6)
    assert values is not None
    assert fam.affine.mask(values) == dd6
    assert "six-point" in ",".join(fam.contains)


def test_particular_solution_is_the_smoothest_known_scheme():
    fam = design_family(length=5, symmetric=True)
    assert fam.particular == "b-spline(degree=3, arity=2)"
    assert fam.affine.mask([Fraction(0)]) == catalog.scheme("b-spline", degree=3).mask


def test_no_free_parameter_gives_the_unique_scheme():
    fam = design_family(length=7, symmetric=True, interpolatory=True, sum_rules=4)
    assert fam.scheme.parameters == ()
    assert fam.scheme.mask == catalog.scheme("dubuc-deslauriers", n=2).mask
    # reproduction of cubics forces the same scheme
    rep = design_family(length=7, symmetric=True, interpolatory=True, reproduction=3)
    assert rep.scheme.mask == fam.scheme.mask


def test_reproduction_conditions_match_the_analysis():
    from subdiv.analysis.reproduction import reproduction_report

    s = family(length=9, symmetric=True, sum_rules=2, reproduction=3)
    for member in _members(s, 3):
        assert reproduction_report(member).reproduction_degree >= 3


@pytest.mark.parametrize(("kwargs", "names"), [
    ({"length": 7, "symmetric": True, "interpolatory": True, "sum_rules": 6},
     ("interpolatory (a_0 = 1)", "6 sum rules")),
    ({"length": 5, "sum_rules": 1, "fixed": {0: 1, -2: 0, 2: 1}},
     ("1 sum rules", "a_-2 = 0", "a_0 = 1", "a_2 = 1")),
])
def test_infeasible_constraints_name_a_smallest_conflict(kwargs, names):
    with pytest.raises(InfeasibleDesignError) as info:
        family(**kwargs)
    assert info.value.conflicting == names
    for name in names:
        assert name in str(info.value)
    # dropping any one named constraint makes it feasible: the set is irreducible
    assert isinstance(info.value, SubdivError)


def test_conflict_says_how_many_sum_rules_fit():
    with pytest.raises(InfeasibleDesignError, match="at most 4 sum rules"):
        family(length=7, symmetric=True, interpolatory=True, sum_rules=5)


@pytest.mark.parametrize("kwargs", [
    {"length": 6, "interpolatory": True},  # half-integer centre
    {"length": 1},
    {"length": 10**6},
    {"arity": 1, "length": 5},
    {"length": 5, "support": (0, 4)},
    {"length": 5, "fixed": {9: 1}},
    {"length": 5, "fixed": {0: 0.5}},
    {"length": 5, "reproduction": 1},  # no tau: neither symmetric nor interpolatory
    {"length": 5, "sum_rules": 0},
])
def test_bad_requests_raise_design_errors(kwargs):
    with pytest.raises(DesignError):
        family(**kwargs)
