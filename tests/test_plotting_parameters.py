"""Plots over parameters that do not mislead (issue 20 item 5): alpha sampled at every exact
special value and marked there; the certified-order map in a window fitted to the region,
with a legend and title that say what is certified."""

from __future__ import annotations

import numpy as np
import pytest
import sympy

pytest.importorskip("matplotlib")

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

import subdiv
from subdiv.analysis.windows import special_values
from subdiv.plotting import parameters
from subdiv.plotting.parameters import (
    alpha_samples,
    fit_region_window,
    plot_alpha,
    plot_certified_orders,
)

WANG_LI_ENDS = {  # the finite ends of Theorem 4's (exact L = 1) ranges
    (3 - 2 * sympy.sqrt(11)) / 7, (1 + sympy.sqrt(89)) / 8, sympy.Integer(0),
    (3 + sympy.sqrt(89)) / 10, (-1 + sympy.sqrt(33)) / 4, sympy.Rational(1, 2),
    (-3 + sympy.sqrt(57)) / 4}


def test_special_values_of_wang_li_are_its_members_and_range_ends() -> None:
    found = special_values("wang-li-2018", "t")
    assert [p.value for p in found if p.member] == [sympy.Rational(1, 2), 1]
    ends = {sympy.simplify(p.value) for p in found if any("range" in r for r in p.reasons)}
    assert ends == {sympy.simplify(v) for v in WANG_LI_ENDS}
    floats = [float(p.value) for p in found]
    assert floats == sorted(floats)
    half = next(p for p in found if p.value == sympy.Rational(1, 2))
    assert any("difference order 6" in r for r in half.reasons)
    assert any("C^3" in r for r in half.reasons)


def test_the_samples_contain_every_special_value_in_the_window() -> None:
    values, special = alpha_samples("wang-li-2018", "t", ("-1", "5/2"), 41)
    grid = set(subdiv.analysis.regularity.exact_grid("-1", "5/2", 41))
    assert grid <= set(values)
    for p in special:
        assert p.value in values
    assert {sympy.simplify(p.value) for p in special} >= {sympy.simplify(v)
                                                          for v in WANG_LI_ENDS}
    # a 41-point grid on [-1, 5/2] steps over t = 1/2 and t = 1 (why they are added)
    assert sympy.Rational(1, 2) not in grid and sympy.Integer(1) not in grid
    assert [float(v) for v in values] == sorted(float(v) for v in values)
    narrow, inside = alpha_samples("wang-li-2018", "t", ("0.6", "0.9"), 5)
    assert inside == () and len(narrow) == 5  # nothing special in there


def test_plotted_maximum_is_the_exact_alpha_at_the_special_members() -> None:
    _, ax = plt.subplots()
    drawn = plot_alpha("wang-li-2018", "t", ("-1", "5/2"), 41, ax=ax)
    ys = np.asarray(drawn["alpha"].get_ydata(), dtype=float)
    xs = np.asarray(drawn["alpha"].get_xdata(), dtype=float)
    assert float(np.nanmax(ys)) == pytest.approx(4.0, abs=1e-9)  # alpha(1/2) = alpha(1) = 4
    for t in (0.5, 1.0):
        assert ys[np.flatnonzero(np.isclose(xs, t))[0]] == pytest.approx(4.0, abs=1e-9)
    members = drawn["members"]
    assert list(members.get_xdata()) == [0.5, 1.0]
    assert np.allclose(members.get_ydata(), 4.0)
    texts = [n.get_text() for n in drawn["notes"]]
    assert texts == ["t = 1/2\n$\\alpha$ = 4", "t = 1\n$\\alpha$ = 4"]
    assert len(drawn["ends"].get_xdata()) == len(WANG_LI_ENDS) - 1  # 1/2 is a member
    labels = [t.get_text() for t in ax.legend().get_texts()]
    assert any("special member" in t for t in labels)
    assert any("end of an exact $L = 1$ $C^k$ range" in t for t in labels)
    assert any("the line joins the samples" in t for t in labels)
    # the annotations fit: the axes reach above the highest point
    assert ax.get_ylim()[1] > 4.5


def test_region_window_fits_the_certified_region_with_a_margin() -> None:
    (u0, u1), (v0, v1) = fit_region_window("tan-wang-shi-2017", ("u", "v"))
    assert (u0, u1) != (v0, v1)  # each axis its own range, not a fixed square
    drawn = plot_certified_orders("tan-wang-shi-2017", ("u", "v"), points=41)
    ax = drawn["mesh"].axes
    assert ax.get_xlim() == pytest.approx((u0, u1)) and ax.get_ylim() == pytest.approx((v0, v1))
    orders = np.asarray(drawn["mesh"].get_array()).reshape(41, 41)
    ok = orders >= 0
    us, vs = np.linspace(u0, u1, 41), np.linspace(v0, v1, 41)
    # the region is inside, clear of every edge (the margin) ...
    assert not ok[0].any() and not ok[-1].any() and not ok[:, 0].any() and not ok[:, -1].any()
    # ... and fills most of the window: no wide empty border
    cu, cv = us[ok.any(axis=0)], vs[ok.any(axis=1)]
    assert (cu.max() - cu.min()) > 0.7 * (u1 - u0)
    assert (cv.max() - cv.min()) > 0.7 * (v1 - v0)


def test_region_window_grows_until_the_region_is_inside() -> None:
    """Started in a window the region overflows, the fit pushes the sides out."""
    (u0, u1), (v0, v1) = fit_region_window("tan-wang-shi-2017", ("u", "v"),
                                           start=((-0.5, 0.5), (0.0, 1.0)))
    assert u0 < -2 and u1 > 3 and v0 < -1 and v1 > 3
    assert parameters.GROW_STEPS >= 1


def test_region_legend_and_title_say_what_is_certified() -> None:
    drawn = plot_certified_orders("tan-wang-shi-2017", ("u", "v"), points=21)
    ax = drawn["mesh"].axes
    assert ax.get_title() == ("tan-wang-shi-2017: $C^k$ by the L-step norm criterion, "
                              "$L \\leq 2$")
    legend = drawn["legend"]
    assert legend.get_title().get_text() == (
        "certified: $\\|((1/2) S_{k+1})^L\\| < 1$\nfor some $L \\leq 2$ (sufficient)")
    texts = [t.get_text() for t in legend.get_texts()]
    assert texts[0] == "none certified (may still be smooth)"
    assert texts[1:] == [f"$C^{{{k}}}$ certified" for k in range(len(texts) - 1)]
