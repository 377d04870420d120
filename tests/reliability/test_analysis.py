"""Analysis results say nothing unreal (issue 11, audit W5): ``two_parameter_regions`` reported
special-value curves such as ``u = -sqrt(-16*v^2 - 47)/4``, which have no real points."""

from __future__ import annotations

from fractions import Fraction

import pytest
import sympy

import subdiv
from subdiv.analysis.ranges import two_parameter_regions
from subdiv.analysis.symbols import _real_where, _special_curve, analyse_symbol

U, V = sympy.symbols("u v")


def _family(w: str) -> subdiv.Scheme:
    """The seven-tap four-point family with its weight w replaced by an expression of u, v;
    the factor multiplicity rises to 4 where w = 1/16."""
    return subdiv.Scheme.from_mask(f"[-({w}), 0, 1/2+({w}), 1, 1/2+({w}), 0, -({w})]",
                                   params=["u", "v"])


def _multiplicity_at(scheme: subdiv.Scheme, u: object, v: object) -> int:
    return scheme.mask.subs({"u": u, "v": v}).sum_factor_multiplicity(8)


def test_w5_a_curve_without_real_points_is_not_reported() -> None:
    scheme = _family("u^2+v^2+3")  # w = 1/16 needs u^2 + v^2 = -47/16: no real (u, v)
    assert analyse_symbol(scheme.mask).higher == ()  # sympy's two branches, both unreal
    regions = two_parameter_regions(scheme.mask, lmax=1, grid=(5, 5))
    assert regions.special == ()
    assert "S_4" not in str(regions)


def test_a_curve_real_on_part_of_the_line_is_kept_with_its_domain() -> None:
    scheme = _family("u^2+v^2-15/16")  # w = 1/16 on the unit circle
    regions = two_parameter_regions(scheme.mask, lmax=1, grid=(5, 5))
    notes = [note for _, note in regions.special]
    assert len(notes) == 2 and all("v in [-1, 1]" in note for note in notes), notes
    # independent: on the circle the multiplicity is 4, off it the generic 2
    assert _multiplicity_at(scheme, Fraction(3, 5), Fraction(4, 5)) == 4
    assert _multiplicity_at(scheme, Fraction(3, 5), Fraction(1, 5)) == 2


def test_a_curve_real_at_one_point_only_is_kept_as_that_point() -> None:
    scheme = _family("u^2+v^2+v^4+1/16")  # w = 1/16 only at (0, 0)
    regions = two_parameter_regions(scheme.mask, lmax=1, grid=(5, 5))
    notes = [note for _, note in regions.special]
    assert len(notes) == 1 and "where u = 0, v = 0 " in notes[0], notes  # two branches meet
    assert _multiplicity_at(scheme, 0, 0) == 4


@pytest.mark.parametrize("expr", [
    sympy.sqrt(1 - V**2), -sympy.sqrt(-16 * V**2 - 47) / 4, V * sympy.sqrt(-V**2 - 1),
    sympy.sqrt(V) + 1 / (V - 1), (1 + sympy.sqrt(V)) / (2 - sympy.sqrt(V)),
    sympy.sqrt(2) * V + sympy.sqrt(V - 3), sympy.sqrt(V**2 - 2) / 3, 1 + V, V**2 / (V + 2),
])
def test_the_real_domain_matches_evaluation(expr: sympy.Expr) -> None:
    """Against numeric evaluation on a grid of rationals (the points a set boundary could
    share with the grid are decided exactly by sympy at that rational)."""
    domain = _real_where(expr, V)
    assert domain is not None
    for k in range(-40, 41):
        t = sympy.Rational(k, 8)
        value = expr.subs(V, t)
        if value.has(sympy.zoo, sympy.nan):
            assert t not in domain, (expr, t)
            continue
        real = abs(complex(sympy.N(value, 30)).imag) < 1e-20
        assert (t in domain) == real, (expr, t, value)


@pytest.mark.parametrize("expr", [sympy.cbrt(V), sympy.I * sympy.sqrt(V),
                                  sympy.sqrt(V) + sympy.sqrt(V + 1),
                                  sympy.sqrt(1 + sympy.sqrt(V))])
def test_undecided_curves_are_kept(expr: sympy.Expr) -> None:
    assert _real_where(expr, V) is None
    assert _special_curve([("u", expr)], ("u", "v")) == (True, None, None)


def test_a_curve_of_constants_is_kept() -> None:
    assert _special_curve([("u", sympy.Rational(1, 2)), ("v", sympy.Integer(0))],
                          ("u", "v")) == (True, None, None)


@pytest.mark.parametrize("order", [1.5, "1", True, -1])
def test_limit_stencil_order_must_be_an_integer(order: object) -> None:
    """Wrong error type: `limit_stencil("chaikin", order=1.5)` raised TypeError."""
    from subdiv.analysis.limit import LimitError, limit_stencil

    with pytest.raises(LimitError, match="order"):
        limit_stencil("chaikin", order=order)


def test_analyze_lists_no_unreal_curve_and_states_the_domain_of_a_partial_one() -> None:
    from click.testing import CliRunner

    from subdiv.cli.main import main

    w = "u^2+v^2+3"
    mask = f"[-({w}), 0, 1/2+({w}), 1, 1/2+({w}), 0, -({w})]"
    result = CliRunner().invoke(main, ["analyze", "--mask", mask, "--mask-params", "u,v"])
    assert result.exit_code == 0 and "higher at" not in result.output
    assert "sqrt(-16*v^2 - 47)" not in result.output
    info = analyse_symbol(_family("u^2+v^2-15/16").mask)
    assert len(info.higher) == 2 and all(s.domain == "v in [-1, 1]" for s in info.higher)
    assert all("(v in [-1, 1])" in str(s) for s in info.higher)
    assert all(s.to_dict()["domain"] == "v in [-1, 1]" for s in info.higher)


@pytest.mark.parametrize(("w", "domains"), [
    ("(u-v)^2+1+1/16", []),           # u = v -+ I: no real point
    ("u^2*v^2+1+1/16", []),           # u = -+ I/v: no real point
    ("u^2+v^2+1/16", ["u = 0, v = 0: multiplicity 4"]),  # u = -+ I v: real at (0, 0) only
])
def test_curves_with_i_are_real_only_where_the_imaginary_part_vanishes(w, domains) -> None:
    scheme = _family(w)  # w = 1/16, the multiplicity-4 member, on the curve e = 0
    info = analyse_symbol(scheme.mask)
    assert [str(s) for s in info.higher] == domains
    if domains:  # independent: the point (0, 0) does give multiplicity 4, (1, 0) does not
        assert _multiplicity_at(scheme, 0, 0) == 4 and _multiplicity_at(scheme, 1, 0) == 2
    regions = two_parameter_regions(scheme.mask, lmax=1, grid=(5, 5))
    assert "I" not in " ".join(note for _, note in regions.special)
