"""Generation and reproduction degrees (Conti-Hormann) against direct checks."""

from __future__ import annotations

import pytest
import sympy

from conftest import reproduction_degree
from subdiv.analysis.reproduction import reproduction_conditions, reproduction_report, tau_of
from subdiv.core.catalog import scheme
from subdiv.core.mask import Mask

CASES = [
    ("b-spline", {"degree": 3}),
    ("b-spline", {"degree": 2, "arity": 3}),
    ("chaikin", {}),
    ("four-point", {"w": "1/16"}),
    ("four-point", {"w": "1/10"}),
    ("dubuc-deslauriers", {"n": 3}),
    ("dubuc-deslauriers", {"n": 2, "arity": 3}),
    ("dyn-floater-hormann-2005", {}),
    ("wang-li-2018", {"t": "1/3"}),
    ("wang-li-2018", {"t": "0"}),
    ("ternary-four-point", {"mu": "1/10"}),
    ("tan-wang-shi-2017-four-point", {}),
]


@pytest.mark.parametrize(("name", "values"), CASES)
@pytest.mark.parametrize("shift", [0, 1, -2])
def test_reproduction_matches_direct_check(name: str, values: dict, shift: int) -> None:
    mask = scheme(name, **values).mask.shift(shift)
    assert reproduction_report(mask).reproduction_degree == reproduction_degree(mask)


def test_b_spline_degrees() -> None:
    r = reproduction_report(scheme("b-spline", degree=3))
    assert (r.generation_degree, r.reproduction_degree, r.approximation_order) == (3, 1, 2)
    assert r.symmetric and r.interpolatory is False
    assert tuple(r.support) == (-2, 2)


def test_tau_and_grid_shift() -> None:
    chaikin = scheme("chaikin").mask
    assert tau_of(chaikin) == sympy.Rational(-1, 2)
    ternary = scheme("b-spline", degree=2, arity=3).mask.shift(1)
    r = reproduction_report(ternary)
    assert r.tau == 1 and r.grid_shift == sympy.Rational(1, 2)


def test_wang_li_jumps_solved_exactly() -> None:
    r = reproduction_report(scheme("wang-li-2018"))
    assert (r.generation_degree, r.reproduction_degree) == (3, 1)
    found = {(j.what, j.degree, str(j.values[0][1])) for j in r.jumps}
    assert ("reproduction", 3, "0") in found  # Dubuc at t = 0
    assert ("generation", 5, "1/2") in found
    assert ("generation", 4, "1") in found  # quartic B-spline
    assert r.interpolatory is None


def test_four_point_reproduces_cubics_only_at_one_sixteenth() -> None:
    r = reproduction_report(scheme("four-point"))
    assert r.reproduction_degree == 1
    assert any(j.what == "reproduction" and j.degree == 3 and
               j.values[0][1] == sympy.Rational(1, 16) for j in r.jumps)


def test_conditions_are_polynomials_in_the_parameters() -> None:
    conds = reproduction_conditions(scheme("four-point").mask, 2)
    assert conds and all(c.free_symbols == {sympy.Symbol("w")} for c in conds)


def test_not_convergent_mask() -> None:
    r = reproduction_report(Mask.from_text("[1, 1, 1]"))
    assert r.generation_degree == -1 and r.approximation_order == 0
