"""Hoelder regularity against independently known values, and against the norm criterion."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
import sympy
from hypothesis import given, settings
from hypothesis import strategies as st

from subdiv.analysis.jsr import JSRBudget
from subdiv.analysis.regularity import (
    difference_factor,
    exact_grid,
    hoelder_regularity,
    regularity_grid,
    regularity_ranges,
    regularity_sweep,
)
from subdiv.cli.regularity import regularity_summary
from subdiv.core.catalog import scheme
from subdiv.core.errors import ParameterError, SubdivError
from subdiv.core.mask import Mask


@pytest.mark.parametrize(
    ("name", "values", "alpha"),
    [
        ("b-spline", {"degree": 3}, 3.0),
        ("chaikin", {}, 2.0),
        ("b-spline", {"degree": 4}, 4.0),
        ("four-point", {"w": "1/16"}, 2.0),
        ("dubuc-deslauriers", {"n": 2}, 2.0),
        ("b-spline", {"degree": 2, "arity": 3}, 2.0),
        ("b-spline", {"degree": 5, "arity": 4}, 5.0),
        ("wang-li-2018", {"t": "1"}, 4.0),
    ],
)
def test_known_exponents_exact(name: str, values: dict, alpha: float) -> None:
    r = hoelder_regularity(scheme(name, **values))
    assert r.exact
    assert r.lower == pytest.approx(alpha, abs=1e-9)
    assert r.upper == pytest.approx(alpha, abs=1e-9)


def test_dubuc_is_certified_by_a_polytope() -> None:
    r = hoelder_regularity(scheme("four-point", w="1/16"))
    assert r.jsr is not None and r.jsr.method == "polytope" and r.exact
    assert r.smoothness == 1


def test_six_point_deslauriers_dubuc() -> None:
    # known: 3 - log2(1.125...) ~ 2.830 (Daubechies-Lagarias)
    r = hoelder_regularity(scheme("dubuc-deslauriers", n=3))
    assert r.alpha == pytest.approx(2.830075, abs=1e-5)


def test_daubechies_sqrt3_mask() -> None:
    s3 = sympy.sqrt(3)
    d4 = Mask([(1 + s3) / 4, (3 + s3) / 4, (3 - s3) / 4, (1 - s3) / 4])
    r = hoelder_regularity(d4)
    # the floating-point polytope closes the gap, but the mask is irrational: no
    # certificate, so neither certified nor exact (issue 22)
    assert r.tight and not r.certified and not r.exact
    assert "rational" in r.certificate_note and "not certified" in str(r)
    assert r.alpha == pytest.approx(2 - math.log2(1 + math.sqrt(3)), abs=1e-12)
    assert r.order == 2


def test_float_coefficients_work() -> None:
    exact = hoelder_regularity(scheme("wang-li-2018", t="3/10"))
    floats = hoelder_regularity(scheme("wang-li-2018", t=0.3))
    assert floats.alpha == pytest.approx(exact.alpha, abs=1e-8)


def test_no_continuous_limit_is_reported_not_raised() -> None:
    r = hoelder_regularity(Mask.from_text("[1, 1, 1]"))
    assert r.convergent is False and "no continuous limit" in r.message
    # sum rules hold but the differences grow: four-point with a large tension
    big = hoelder_regularity(scheme("four-point", w="1/2"))
    assert big.convergent is False and big.upper <= 0
    assert "no continuous limit" in big.message


def test_difference_factor_of_dubuc() -> None:
    n, b, _ = difference_factor(scheme("four-point", w="1/16").mask)
    assert n == 4 and np.allclose(b, [-1 / 16, 1 / 4, -1 / 16])


def test_wang_li_t_half_has_six_sum_rules() -> None:
    # a(z) = -(1+z)^6 (z^2 - 4z + 1) / (64 z^4): the Dubuc mask times ((1+z)/2)^2
    n, _, _ = difference_factor(scheme("wang-li-2018", t="1/2").mask)
    assert n == 6
    assert hoelder_regularity(scheme("wang-li-2018", t="1/2")).alpha == pytest.approx(4.0)


def test_budget_hit_returns_bounds() -> None:
    r = hoelder_regularity(scheme("wang-li-2018", t="47/20"),
                           JSRBudget(max_time=0.5, max_vertices=20))
    assert not r.exact and r.lower <= r.alpha <= r.upper + 1e-12
    assert r.jsr is not None and r.jsr.budget_hit is not None


def test_sweep_parallel_equals_serial() -> None:
    values = ["-1/2", "0", "1/4", "1/2", "1", "3/2"]
    par = regularity_sweep("wang-li-2018", "t", values, workers=2)
    ser = regularity_sweep("wang-li-2018", "t", values, workers=1)
    assert np.allclose(par.alpha, ser.alpha)
    assert par.alpha[1] == pytest.approx(2.0)  # t = 0: Dubuc
    assert par.alpha[4] == pytest.approx(4.0)  # t = 1: quartic B-spline


def test_exact_grid_hits_special_values() -> None:
    grid = exact_grid("-1", "2.5", 351)
    assert sympy.Rational(1, 2) in grid and sympy.Integer(1) in grid


def test_four_point_true_c1_range() -> None:
    # Hechler-Moessner-Reif: the four-point scheme is C^1 exactly for 0 < w < 0.19273...
    r = regularity_ranges("four-point", "w", ("-1/20", "1/4"), points=13, orders=(1,),
                          workers=2, compare=False)
    (iv,) = r.intervals[1]
    assert abs(iv.lo[0] - 0) <= 1e-6 and abs(iv.lo[1] - 0) <= 1e-6
    assert iv.hi[0] == pytest.approx(0.19273, abs=2e-5)
    assert abs(iv.hi[0] - iv.hi[1]) <= 1e-6


def test_two_parameter_grid() -> None:
    g = regularity_grid("tan-wang-shi-2017", ("u", "v"), ["0", "1"], ["0", "1"], workers=2)
    assert g.alpha.shape == (2, 2)
    assert g.alpha[0, 1] == pytest.approx(8.0)  # degree-8 B-spline
    assert g.alpha[0, 0] == pytest.approx(2.0)  # Dubuc


def test_errors_are_subdiv_errors() -> None:
    with pytest.raises(ParameterError):
        regularity_sweep("wang-li-2018", "s", ["0"])
    with pytest.raises(SubdivError):
        regularity_ranges("wang-li-2018", "t", ("1", "0"))
    with pytest.raises(SubdivError):
        hoelder_regularity(scheme("wang-li-2018"))


def test_summary_has_the_report_fields() -> None:
    d = regularity_summary(scheme("four-point", w="1/16"))
    assert d["alpha"] == pytest.approx(2.0) and d["alpha_exact"]
    rep = d["reproduction"]
    assert rep["reproduction_degree"] == 3 and rep["approximation_order"] == 4
    assert rep["tau"] == "0"


def _norm_certifies(mask: Mask, n: int, lmax: int) -> bool:
    """||((1/m) S_{n+1})^L||_inf < 1 for some L <= lmax (own implementation)."""
    m = mask.arity
    a = mask
    for _ in range(n + 1):
        try:
            a = a.divide_by_sum_factor().scale(m)
        except SubdivError:
            return False
    b = [Fraction(int(c.p), int(c.q)) / m for c in a.coefficients]
    acc = list(b)
    for level in range(1, lmax + 1):
        if level > 1:
            step = m ** (level - 1)
            new = [Fraction(0)] * (len(acc) + (len(b) - 1) * step)
            for j, y in enumerate(b):
                for i, x in enumerate(acc):
                    new[i + j * step] += x * y
            acc = new
        big = m**level
        sums = [Fraction(0)] * big
        for i, c in enumerate(acc):
            sums[i % big] += abs(c)
        if max(sums) < 1:
            return True
    return False


def _certified_orders(mask: Mask, lmax: int) -> list[int]:
    try:
        from subdiv.analysis.norms import lstep_norm
    except ImportError:
        lstep_norm = None
    out = []
    for n in range(4):
        if lstep_norm is not None:
            ok = False
            for L in range(1, lmax + 1):
                try:
                    ok = lstep_norm(mask, n, L) < 1
                except SubdivError:
                    break
                if ok:
                    break
        else:
            ok = _norm_certifies(mask, n, lmax)
        if ok:
            out.append(n)
    return out


@settings(max_examples=25, deadline=None)
@given(st.integers(-100, 250))
def test_norm_criterion_never_contradicts_alpha_wang_li(k: int) -> None:
    t = sympy.Rational(k, 100)
    mask = scheme("wang-li-2018", t=t).mask
    reg = hoelder_regularity(mask, JSRBudget(max_time=2, max_vertices=60))
    for n in _certified_orders(mask, 3):
        assert reg.upper > n - 1e-9, f"norm proves C^{n} at t={t}, alpha <= {reg.upper}"


@settings(max_examples=15, deadline=None)
@given(st.integers(-20, 30), st.integers(-20, 30))
def test_norm_criterion_never_contradicts_alpha_two_parameters(i: int, j: int) -> None:
    mask = scheme("tan-wang-shi-2017", u=sympy.Rational(i, 10), v=sympy.Rational(j, 10)).mask
    reg = hoelder_regularity(mask, JSRBudget(max_time=2, max_vertices=60))
    for n in _certified_orders(mask, 2):
        assert reg.upper > n - 1e-9


def test_cli_regularity_commands() -> None:
    import json

    from click.testing import CliRunner

    from subdiv.cli.main import main

    runner = CliRunner()
    res = runner.invoke(main, ["regularity", "four-point", "-p", "w=1/16"])
    assert res.exit_code == 0 and "alpha = 2" in res.output
    res = runner.invoke(main, ["regularity", "four-point", "--over", "w",
                               "--grid=0:0.25:6", "--orders", "0,1", "--json",
                               "--workers", "2"])
    assert res.exit_code == 0, res.output
    data = json.loads(res.output)
    assert data["true_intervals"]["C^1"][0]["hi_bracket"][0] == pytest.approx(0.19273,
                                                                             abs=2e-5)
    assert "norm_criterion" in data
    res = runner.invoke(main, ["regularity", "tan-wang-shi-2017", "--over", "u,v",
                               "--grid", "0:1:2,0:1:2", "--workers", "1"])
    assert res.exit_code == 0 and "8.0000" in res.output
    bad = runner.invoke(main, ["regularity", "wang-li-2018", "--over", "s"])
    assert bad.exit_code == 2 and "error:" in bad.output


def test_regularity_table_shows_true_norm_and_stated_ranges() -> None:
    from subdiv.analysis.regularity import regularity_ranges
    from subdiv.core.catalog import scheme

    r = regularity_ranges(scheme("four-point"), "w", orders=(1,), window=("-0.1", "0.3"),
                          points=9)
    text = r.table()
    assert "true" in text and "norm" in text
    assert "stated 0 < w < (sqrt(5) - 1)/8" in text  # Dyn-Levin-Gregory's sufficient range


def test_wang_li_sweep_budget_claims_in_the_doc() -> None:
    """docs/regularity.md: with the sweep budget the polytope closes at t = 2.07 and not from
    t = 2.08 on (checked at 2.08 and 2.5), leaving bounds 0.03 to 0.04 wide in alpha;
    the true C^0 set is the whole window [-1, 2.5] (alpha > 0 certified at both edges)."""
    from subdiv.analysis.regularity import DEFAULT_SWEEP_BUDGET

    def at(t: str):
        return hoelder_regularity(scheme("wang-li-2018", t=t), DEFAULT_SWEEP_BUDGET)

    assert at("2.07").exact
    for t in ("2.08", "2.5"):
        r = at(t)
        assert not r.exact and 0.02 < r.upper - r.lower < 0.04
    assert at("-1").lower > 0 and at("2.5").lower > 0


def test_float_mask_near_a_special_value_is_analysed_as_floats() -> None:
    """four-point w = 1/16 - 1e-13 (a float): alpha is 1.999998175, as the exact rational
    with the same value gives; w = 1/16 itself has two more sum-rule factors and alpha 2."""
    from fractions import Fraction

    import subdiv

    w = 0.0625 - 1e-13
    near = hoelder_regularity(subdiv.scheme("four-point", w=w))
    exact = hoelder_regularity(subdiv.scheme("four-point", w=str(Fraction(w))))
    assert exact.alpha == pytest.approx(1.999998175, abs=1e-9)
    assert near.alpha == pytest.approx(exact.alpha, abs=1e-9) and near.alpha < 2 - 1e-6
    assert near.order == exact.order == 2
    assert "analysed as given in floating point, not rounded" in near.message
    assert "tolerance 1e-11" in near.message
    special = hoelder_regularity(subdiv.scheme("four-point", w=0.0625))
    assert special.alpha == 2.0 and special.order == 4 and "tolerance" not in special.message


def test_float_sum_rules_rounded_are_not_labelled_exact() -> None:
    from subdiv.core.mask import Mask

    # Chaikin with 3e-13 added to one coefficient: the sum rules hold only to 3e-13
    r = hoelder_regularity(Mask([0.25, 0.75, 0.75, 0.25 + 3e-13], start=-1))
    assert not r.exact and "rounded to a mask with the sum rules" in r.message
    assert "not certified" in str(r) and not r.certified
