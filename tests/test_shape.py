"""Tests of shape preservation: the paper's numbers, the induction bound (checked against
random sampling of the ratio box), exact and float verification, bad data."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
import sympy

import subdiv
from subdiv.analysis.shape import (
    PAPER_CONVEX_BOUND,
    PAPER_MONOTONE_BOUND,
    check,
    difference_mask,
    induction_bound,
    preservation_bound,
    verify,
)
from subdiv.analysis.shape_induction import _invariance_constraints
from subdiv.core.catalog import scheme
from subdiv.core.errors import ShapeDataError

FIVE = scheme("tan-wang-shi-2017-four-point")


def test_difference_rules_match_the_paper() -> None:
    # (7), (8): D_{2i} = (8, 288, 8)/608, D_{2i+1} = (-15, 167, 167, -15)/608
    rules = difference_mask(FIVE.mask, 1).rules()
    assert sorted(rules[0].values()) == sorted(sympy.Rational(c, 608) for c in (8, 288, 8))
    assert sorted(rules[1].values()) == sorted(
        sympy.Rational(c, 608) for c in (-15, 167, 167, -15))
    # (10), (11) in undivided form: d_{2i} = (-15, 144, 23)/152 up to the factor 1/4
    second = difference_mask(FIVE.mask, 2).rules()
    assert sorted(4 * v for v in second[0].values()) == sorted(
        sympy.Rational(c, 152) for c in (-15, 144, 23))


def test_paper_monotone_bound_is_exactly_the_induction_bound() -> None:
    b = induction_bound(FIVE, order=1)
    assert sympy.simplify(b.bound - PAPER_MONOTONE_BOUND) == 0
    assert sympy.simplify(PAPER_MONOTONE_BOUND - (129 + sympy.sqrt(17121)) / 30) == 0


def test_convexity_induction_goes_beyond_the_paper() -> None:
    b = induction_bound(FIVE, order=2)
    assert sympy.simplify(b.bound - (53 + 2 * sympy.sqrt(646)) / 15) == 0
    assert float(b.bound) > float(PAPER_CONVEX_BOUND)  # the paper's bound is sufficient only


@pytest.mark.parametrize("order", [1, 2])
def test_invariance_by_random_sampling_of_the_box(order: int) -> None:
    """Independent of the vertex argument: sample the ratio box densely at random."""
    bound = float(induction_bound(FIVE, order=order).bound)
    constraints, qs = _invariance_constraints(difference_mask(FIVE.mask, order))
    rng = np.random.default_rng(order)

    def worst(u: float) -> float:
        logs = rng.uniform(-np.log(u), np.log(u), size=(20000, len(qs)))
        logs[:2000] = np.sign(logs[:2000]) * np.log(u)  # include corners
        samples = np.exp(logs)
        excess = -np.inf
        for kind, _name, func, _expr in constraints:
            values = np.asarray(func(*samples.T), dtype=float)
            if kind == "ratio":
                excess = max(excess, float(np.max(np.maximum(values, 1 / values))) / u - 1)
        return excess

    assert worst(bound * (1 - 1e-6)) <= 1e-9
    assert worst(bound * (1 + 1e-3)) > 0


def test_preservation_beyond_the_sufficient_bounds() -> None:
    mono = preservation_bound(FIVE, order=1, levels=5, max_period=4)
    conv = preservation_bound(FIVE, order=2, levels=5, max_period=4)
    assert mono.estimate > float(PAPER_MONOTONE_BOUND)
    assert conv.estimate > float(PAPER_CONVEX_BOUND)
    assert mono.worst_pattern is not None


def test_check_reports_the_deciding_numbers() -> None:
    x = np.arange(6.0)
    f = np.array([0.0, 1.0, 3.0, 4.0, 6.0, 7.0])
    c = check(FIVE, x, f)
    assert c.monotone.applicable and c.monotone.certified
    assert pytest.approx(2.0) == c.Q0 and pytest.approx(1.0) == c.X0
    assert c.differences == (1.0, 2.0, 1.0, 2.0, 1.0)
    steep = check(FIVE, x, [0, 1, 11, 12, 112, 113])
    assert steep.monotone.certified is False and pytest.approx(100.0) == steep.Q0
    convex = check(FIVE, x, x**2)
    assert convex.convex.certified and pytest.approx(1.0) == convex.R0
    assert convex.convex.bound["exact"] == "sqrt(4839)/23 + 72/23"


def test_check_not_applicable_with_reasons() -> None:
    wiggle = check(FIVE, np.arange(5.0), [0, 2, 1, 3, 2])
    assert not wiggle.monotone.applicable and "not strictly monotone" in wiggle.monotone.reason
    uneven = check(FIVE, [0, 1, 3, 4, 7], [0, 1, 9, 16, 49])
    assert not uneven.convex.applicable and "equidistant" in uneven.convex.reason


def test_other_schemes_use_their_own_induction_bound() -> None:
    c = check(scheme("b-spline", degree=3), np.arange(6.0), [0, 1, 3, 4, 6, 7])
    assert any("computed for this scheme" in n for n in c.notes)
    assert c.monotone.certified  # B-splines have positive masks: monotone always


@pytest.mark.parametrize("exact", [False, True])
def test_verify_monotone_and_convex(exact: bool) -> None:
    x = np.arange(7.0)
    ok = verify(FIVE, x, x**2, levels=3, prop="convex", exact=exact)
    assert ok.preserved and ok.points_per_level[0] == 7
    mono = verify(FIVE, x, [0, 1, 3, 4, 6, 7, 9], levels=3, exact=exact)
    assert mono.preserved


def test_verify_finds_the_first_violation() -> None:
    # a monotone step with a huge ratio: the four-point scheme overshoots
    x = np.arange(8.0)
    f = [0.0, 0.0001, 0.0002, 10.0, 10.0001, 10.0002, 10.0003, 10.0004]
    v = verify(FIVE, x, f, levels=3, exact=True)
    assert not v.preserved
    level, _index, value = v.first_violation
    assert level == 1 and value <= 0
    assert verify(scheme("b-spline", degree=3), x, f, levels=3).preserved  # positive mask


@pytest.mark.parametrize(
    ("x", "f", "message"),
    [
        ([0, 1, 2], [0, 1], "different lengths"),
        ([0, 1, 1, 2], [0, 1, 2, 3], "repeated abscissa"),
        ([0, 1], [0, 1], "at least"),
        ([0, 1, 2, np.nan], [0, 1, 2, 3], "finite"),
        ([0, 2, 1, 3], [0, 1, 2, 3], "strictly monotone"),
    ],
)
def test_bad_data(x, f, message: str) -> None:
    with pytest.raises(ShapeDataError, match=message):
        check(FIVE, x, f)


def test_shape_cli(tmp_path) -> None:
    from click.testing import CliRunner

    from subdiv.cli.main import main
    from subdiv.data import data_path

    out = CliRunner().invoke(main, ["shape", "tws-four-point", "-i",
                                    str(data_path("convex-a.csv")), "--exact", "-k", "3"])
    assert out.exit_code == 0, out.output
    assert "convex: certified" in out.output and "convex preserved at every level" in out.output
    bad = tmp_path / "bad.csv"
    bad.write_text("0,1\n1,2\n1,3\n2,4\n")
    err = CliRunner().invoke(main, ["shape", "tws-four-point", "-i", str(bad)])
    assert err.exit_code == 2 and "repeated abscissa" in err.output


@pytest.mark.parametrize("boundary", ["reflect", "linear"])
def test_verify_whole_extent_exact_equals_float(boundary: str) -> None:
    x = np.arange(7.0)
    f = x**2
    exact = verify(FIVE, x, f, levels=3, prop="convex", exact=True, boundary=boundary)
    approx = verify(FIVE, x, f, levels=3, prop="convex", boundary=boundary)
    assert exact.points_per_level == approx.points_per_level
    # the whole extent [0, 6] at spacing 1/8, not a window that narrows each level
    assert exact.points_per_level[-1] >= 6 * 8 - 1
    interior = verify(FIVE, x, f, levels=3, prop="convex",
                      boundary="interior").points_per_level[-1]
    assert interior < exact.points_per_level[-1]
    assert exact.preserved == approx.preserved
    from subdiv.analysis.shape_verify import _exact_levels

    pts = [[Fraction(int(a)), Fraction(int(b))] for a, b in zip(x, f, strict=True)]
    exact_pts = np.array(_exact_levels(FIVE.mask, pts, 3, boundary)[-1], dtype=float)
    float_pts = subdiv.refine(FIVE, np.column_stack([x, f]), 3, closed=False,
                              boundary=boundary)
    np.testing.assert_allclose(exact_pts, float_pts, rtol=1e-13, atol=1e-12)


@pytest.mark.parametrize(("order", "prop", "doc"), [(1, "monotone", 10.56), (2, "convex", 7.59)])
def test_preservation_estimates_in_the_papers_doc(order: int, prop: str, doc: float) -> None:
    """docs/papers.md: levels=6, max_period=5 give about 10.56 (monotone) and 7.59 (convex).
    Independent check with `verify` (refines the data with the scheme itself, exactly): data
    whose order-th differences follow the worst pattern survive 6 levels at 0.999 of the
    estimate and fail at 1.001 of it."""
    from fractions import Fraction

    p = preservation_bound(FIVE, order=order, levels=6, max_period=5)
    assert p.estimate == pytest.approx(doc, abs=0.005)
    signs = [1 if w > 1 else -1 for w in p.worst_pattern]
    for factor, preserved in [(Fraction(999, 1000), True), (Fraction(1001, 1000), False)]:
        u = Fraction(p.estimate) * factor
        d, diffs = Fraction(1), []
        for s in signs * 3:
            diffs.append(d)
            d = d * u if s > 0 else d / u
        f = [Fraction(0)]
        for _ in range(order):
            f = [Fraction(0)]
            total = Fraction(0)
            for x in diffs:
                total += x
                f.append(total)
            diffs = f[:]
        # the estimate is for the bi-infinite pattern: check where the data determine the
        # points (the finite data's ends follow no pattern)
        v = verify(FIVE, np.arange(float(len(f))), [float(x) for x in f], levels=6,
                   prop=prop, exact=True, boundary="interior")
        assert v.preserved == preserved, (factor, v.first_violation)


def test_verify_default_checks_the_whole_data_range() -> None:
    # the README example: 6 points, 6 levels of the dual four-point scheme
    x, f = [0, 1, 2, 3, 4, 5], [0, 1, 4, 9, 16, 25]
    v = verify(FIVE, x, f, levels=6, prop="convex", exact=True)
    assert v.boundary == "linear" and v.points_per_level == (6, 10, 20, 40, 80, 160, 320)
    # dual scheme: the last level's points sit 1/128 inside each end of [0, 5]
    assert v.checked_range == (1 / 128, 5 - 1 / 128) and v.data_range == (0.0, 5.0)
    assert v.coverage == pytest.approx(1 - 2 / 128 / 5)
    assert v.extent() == ("checked x in [0.0078125, 4.99219] = 99.7% of the data range, "
                          "320 points at level 6")
    narrow = verify(FIVE, x, f, levels=6, prop="convex", boundary="interior")
    assert narrow.points_per_level[-1] == 6 and narrow.coverage < 0.02
    assert "1.56% of the data range" in str(narrow)


def test_shape_cli_states_the_checked_extent() -> None:
    from click.testing import CliRunner

    from subdiv.cli.main import main
    from subdiv.data import data_path

    args = ["shape", "wang-li-2018", "-p", "t=1/2", "-i", str(data_path("convex-a.csv"))]
    out = CliRunner().invoke(main, args)
    assert out.exit_code == 0, out.output
    assert ("linear ends; checked x in [0, 6] = 100% of the data range, 385 points at level 6"
            in out.output)
    narrow = CliRunner().invoke(main, [*args, "--boundary", "interior"])
    assert "= 1.56% of the data range, 7 points at level 6" in narrow.output


@pytest.mark.parametrize("order", [1, "monotone"])
def test_order_by_number_or_name(order) -> None:
    assert induction_bound(FIVE, order).bound == induction_bound(FIVE, 1).bound
    with pytest.raises(ShapeDataError):
        induction_bound(FIVE, "concave")
