"""Tan, Wang & Shi 2017: every mask, difference mask and range the paper prints, as corrected
in docs/errata.md, recomputed from rules (4) (the catalogue entry)."""

from __future__ import annotations

from fractions import Fraction

import pytest
import sympy

from conftest import exact_binary_norm
from subdiv.analysis import (
    analyse_symbol,
    certify,
    difference_mask,
    lstep_norm,
    one_parameter_ranges,
    restrict_to_line,
    two_parameter_regions,
)
from subdiv.core.catalog import scheme
from subdiv.core.mask import Z

u, v = sympy.symbols("u v")
R = sympy.Rational
MASK = scheme("tan-wang-shi-2017").mask

PRINTED_A = ((-R(15, 608) * u + v / 256) * Z**-4
             + (-R(1, 16) + R(31, 608) * u + R(25, 256) * v) * Z**-3
             + (R(175, 608) * u + R(9, 64) * v) * Z**-2
             + (R(9, 16) + R(113, 608) * u - R(15, 64) * v) * Z**-1
             + (1 - R(153, 608) * u - R(65, 128) * v)
             + (R(9, 16) - R(167, 608) * u - R(9, 128) * v) * Z
             + (R(21, 64) * v - R(7, 608) * u) * Z**2
             + (-R(1, 16) + R(23, 608) * u + R(13, 64) * v) * Z**3
             + R(9, 256) * v * Z**4 + v / 256 * Z**5)
PRINTED_DIFF = {
    1: ((-R(15, 304) * u + v / 128) * Z**-3 + (-R(1, 8) + R(46, 304) * u + R(24, 128) * v)
        * Z**-2 + (R(1, 8) + R(129, 304) * u + R(12, 128) * v) * Z**-1
        + (1 - R(16, 304) * u - R(72, 128) * v) + (1 - R(137, 304) * u - R(58, 128) * v) * Z
        + (R(1, 8) - R(30, 304) * u + R(40, 128) * v) * Z**2
        + (-R(1, 8) + R(23, 304) * u + R(44, 128) * v) * Z**3 + R(8, 128) * v * Z**4
        + v / 128 * Z**5),
    2: ((-R(15, 152) * u + v / 64) * Z**-2 + (-R(1, 4) + R(61, 152) * u + R(23, 64) * v)
        * Z**-1 + (R(1, 2) + R(68, 152) * u - R(11, 64) * v)
        + (R(3, 2) - R(84, 152) * u - R(61, 64) * v) * Z
        + (R(1, 2) - R(53, 152) * u + R(3, 64) * v) * Z**2
        + (-R(1, 4) + R(23, 152) * u + R(37, 64) * v) * Z**3 + R(7, 64) * v * Z**4
        + v / 64 * Z**5),
    3: ((-R(15, 76) * u + v / 32) * Z**-1 + (-R(1, 2) + u + R(22, 32) * v)
        + (R(3, 2) - R(8, 76) * u - R(33, 32) * v) * Z + (R(3, 2) - u - R(28, 32) * v) * Z**2
        + (-R(1, 2) + R(23, 76) * u + R(31, 32) * v) * Z**3 + R(6, 32) * v * Z**4
        + v / 32 * Z**5),
}
PRINTED_A4_LINE = ((-R(15, 38) + R(139, 304) * v) + (R(53, 38) - R(329, 304) * v) * Z
                   + (R(53, 38) - R(234, 304) * v) * Z**2
                   + (-R(15, 38) + R(310, 304) * v) * Z**3 + R(5, 16) * v * Z**4
                   + v / 16 * Z**5)


def test_printed_a() -> None:
    assert sympy.expand(PRINTED_A - MASK.symbol()) == 0


@pytest.mark.parametrize("n", [1, 2, 3])
def test_printed_difference_masks(n: int) -> None:
    assert sympy.expand(difference_mask(MASK, n).symbol() - PRINTED_DIFF[n]) == 0


def test_a4_on_the_line_and_beyond() -> None:
    line, _ = restrict_to_line(MASK, "u=1-v")
    assert sympy.expand(difference_mask(line, 4).symbol() - PRINTED_A4_LINE) == 0
    # beyond the paper: a^(4) exists for every (u, v); u + v = 1 is where a^(5) exists
    info = analyse_symbol(MASK)
    assert info.multiplicity == 4
    special = {tuple(sorted((k, str(x)) for k, x in s.values)): s.multiplicity
               for s in info.higher}
    assert special == {(("u", "1 - v"),): 5, (("u", "0"), ("v", "1")): 9}


def test_a5_at_0_1_and_bspline() -> None:  # ERRATA TWS 1
    at = MASK.subs(u=0, v=1)
    a5 = difference_mask(at, 5).symbol()
    assert sympy.expand(a5 - (Z / 8 + Z**2 / 2 + R(3, 4) * Z**3 + Z**4 / 2 + Z**5 / 8)) == 0
    assert lstep_norm(at, 4, 1) == Fraction(1, 2)
    assert at.coefficients == scheme("b-spline", degree=8).mask.coefficients
    assert certify(at, lmax=1).smoothness == 7


def test_special_cases_and_four_point() -> None:
    assert MASK.subs(u=0, v=0).coefficients == scheme("four-point", w="1/16").mask.coefficients
    four = scheme("tan-wang-shi-2017-four-point").mask
    assert MASK.subs(u=1, v=0).coefficients == four.coefficients
    assert certify(four, lmax=2).smoothness == 3  # "generate C^3 limit curves"


def test_c3_on_the_line_exact() -> None:
    line, _ = restrict_to_line(MASK, "u=1-v")
    rep = one_parameter_ranges(line, "v", lmax=1, nmax=3)
    (c3,) = rep.order(3).exact
    assert (c3.lo, c3.hi) == (R(-32, 329), R(576, 329))


def test_figure_1_cases() -> None:
    # (u, v) = (1, 0) and (1/2, 1/2): C^3; (0, 1): C^7
    for (uu, vv), n in [((1, 0), 3), ((R(1, 2), R(1, 2)), 3), ((0, 1), 7)]:
        assert certify(MASK.subs(u=uu, v=vv), lmax=2).smoothness >= n


def test_theorem_4_items_1_to_3_regions_are_polygons() -> None:
    regions = two_parameter_regions(MASK, lmax=1, grid=(3, 3))
    for n in range(3):
        poly = regions.polygon(n)
        assert poly is not None and poly.bounded
    # (u, v) = (1, 0) lies inside the C^2 region; item 2/4 norms read as a max (ERRATA 2)
    assert regions.polygon(2).contains((R(1, 2), R(1, 2)))


# ---------------------------------------------------------------------------------------
# Numbers quoted in docs/papers.md, each with an independent check.

def own_norm(mask, n: int, levels: int = 1) -> Fraction:
    """The independent fraction norm of tests/conftest.py."""
    return exact_binary_norm(mask, n, levels)


def test_s4_norm_of_scheme_5() -> None:
    at = MASK.subs(u=1, v=0)
    assert own_norm(at, 3) == lstep_norm(at, 3, 1) == Fraction(17, 19)


def test_c4_on_the_line_exact() -> None:
    line, _ = restrict_to_line(MASK, "u=1-v")
    rep = one_parameter_ranges(line, "v", lmax=1, nmax=4)
    (c4,) = rep.order(4).exact
    assert (c4.lo, c4.hi) == (R(30, 49), R(68, 49))
    # independently: the S_5 norm is exactly 1 at both ends, below 1 between, above outside
    def at(x):
        return MASK.subs(u=1 - x, v=x)
    assert own_norm(at(R(30, 49)), 4) == own_norm(at(R(68, 49)), 4) == 1
    assert own_norm(at(R(1)), 4) < 1
    assert own_norm(at(R(30, 49) - R(1, 100)), 4) > 1 < own_norm(at(R(68, 49) + R(1, 100)), 4)


def test_c3_region_is_an_octagon() -> None:
    """The L = 1 C^3 region has 8 vertices. Independent check: the S_4 norm is a convex
    function, and it is exactly 1 at every vertex and every edge midpoint (so each edge lies
    on the boundary of {norm < 1}) and below 1 at the centroid."""
    poly = two_parameter_regions(MASK, lmax=1, grid=(3, 3)).polygon(3)
    assert poly is not None and poly.bounded and len(poly.vertices) == 8

    def norm(p):
        return own_norm(MASK.subs(u=p[0], v=p[1]), 3)
    vs = poly.vertices
    for a, b in zip(vs, vs[1:] + vs[:1], strict=True):
        assert norm(a) == 1
        assert norm(((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)) == 1
    centroid = (sum(p[0] for p in vs) / 8, sum(p[1] for p in vs) / 8)
    assert norm(centroid) < 1


def printed_theorem_4(n: int, uu: sympy.Expr, vv: sympy.Expr) -> sympy.Expr:
    """Theorem 4 items 1-4 as printed, items 2 and 4 read as a max (ERRATA TWS 2)."""
    if n == 1:
        first = (abs(-R(15, 304) * uu + vv / 128)
                 + abs(R(1, 8) + R(129, 304) * uu + R(12, 128) * vv)
                 + abs(1 - R(137, 304) * uu - R(58, 128) * vv)
                 + abs(-R(1, 8) + R(23, 304) * uu + R(44, 128) * vv) + abs(vv / 128))
        second = (abs(-R(1, 8) + R(46, 304) * uu + R(24, 128) * vv)
                  + abs(1 - R(16, 304) * uu - R(72, 128) * vv)
                  + abs(R(1, 8) - R(30, 304) * uu + R(40, 128) * vv) + abs(R(8, 128) * vv))
    elif n == 2:
        first = (abs(-R(15, 152) * uu + vv / 64) + abs(R(1, 2) + R(68, 152) * uu - R(11, 64) * vv)
                 + abs(R(1, 2) - R(53, 152) * uu + R(3, 64) * vv) + abs(R(7, 64) * vv))
        second = (abs(-R(1, 4) + R(61, 152) * uu + R(23, 64) * vv)
                  + abs(R(3, 2) - R(84, 152) * uu - R(61, 64) * vv)
                  + abs(-R(1, 4) + R(23, 152) * uu + R(37, 64) * vv) + abs(vv / 64))
    elif n == 3:
        first = (abs(-R(15, 76) * uu + vv / 32) + abs(R(3, 2) - R(8, 76) * uu - R(33, 32) * vv)
                 + abs(-R(1, 2) + R(23, 76) * uu + R(31, 32) * vv) + abs(vv / 32))
        second = (abs(-R(1, 2) + uu + R(22, 32) * vv) + abs(R(3, 2) - uu - R(28, 32) * vv)
                  + abs(R(6, 32) * vv))
    else:  # item 4, on u + v = 1 only
        assert uu + vv == 1
        first = (abs(-R(15, 38) + R(139, 304) * vv) + abs(R(53, 38) - R(234, 304) * vv)
                 + abs(R(5, 16) * vv))
        second = (abs(R(53, 38) - R(329, 304) * vv) + abs(-R(15, 38) + R(310, 304) * vv)
                  + abs(vv / 16))
    return max(first, second) / 2


POINTS = [(R(0), R(0)), (R(1), R(0)), (R(1, 2), R(1, 2)), (R(-1, 3), R(2, 5)),
          (R(3, 2), R(-1, 4)), (R(2), R(1)), (R(-2), R(3, 7))]
LINE = [R(-1, 2), R(0), R(1, 3), R(1), R(7, 5), R(2)]


@pytest.mark.parametrize("n", [1, 2, 3])
@pytest.mark.parametrize("point", POINTS)
def test_printed_theorem_4_norms(n: int, point: tuple) -> None:
    uu, vv = point
    at = MASK.subs(u=uu, v=vv)
    assert printed_theorem_4(n, uu, vv) == lstep_norm(at, n - 1, 1) == own_norm(at, n - 1)


@pytest.mark.parametrize("vv", LINE)
def test_printed_theorem_4_item_4_norm(vv: sympy.Expr) -> None:
    at = MASK.subs(u=1 - vv, v=vv)
    assert printed_theorem_4(4, 1 - vv, vv) == lstep_norm(at, 3, 1) == own_norm(at, 3)
