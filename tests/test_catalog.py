"""Every catalogue entry: its special-case claims (exact mask comparison, as corrected in
ERRATA) and a property its source states (interpolation, symmetry, sum rules, reproduction).
"""

from __future__ import annotations

from math import comb

import pytest
import sympy

import subdiv
from conftest import is_symmetric, reproduces_degree, reproduction_degree
from subdiv.core.catalog import entries, entry, scheme
from subdiv.core.errors import ParameterError, UnknownSchemeError
from subdiv.core.mask import Mask
from subdiv.core.scheme import Scheme


def bspline_mask(degree: int, start: int) -> Mask:
    return Mask([sympy.Rational(comb(degree + 1, k), 2**degree) for k in range(degree + 2)],
                start=start)


# Wang & Li 2018 -----------------------------------------------------------------------

def test_wang_li_t0_is_dubuc() -> None:
    assert scheme("wang-li-2018", t=0).mask == scheme("dubuc-deslauriers", n=2).mask


def test_wang_li_t1_is_the_quartic_bspline() -> None:
    # ERRATA WL-2: t = 1 (not t = 1/2) gives (1+z)^5/16; the paper's ref [9] rules agree
    wl1 = scheme("wang-li-2018", t=1)
    assert wl1.mask == bspline_mask(4, start=-4)
    printed_ref9 = Scheme.from_rules(
        "P_{2i} = 5/16 P_i + 10/16 P_{i+1} + 1/16 P_{i+2},"
        "P_{2i+1} = 1/16 P_i + 10/16 P_{i+1} + 5/16 P_{i+2}"
    )
    assert wl1.mask == printed_ref9.mask


def test_wang_li_t_half_is_not_a_bspline() -> None:
    half = scheme("wang-li-2018", t="1/2").mask
    assert len(half) == 9
    assert any(c < 0 for c in half.coefficients)
    assert all(half != bspline_mask(4, start=s) for s in range(-6, 2))
    # ...but it is what the paper prints for t = 1/2
    printed = Scheme.from_rules(
        "P_{2i} = -1/64 P_{i-2} + 1/8 P_{i-1} + 25/32 P_i + 1/8 P_{i+1} - 1/64 P_{i+2},"
        "P_{2i+1} = -1/32 P_{i-1} + 17/32 P_i + 17/32 P_{i+1} - 1/32 P_{i+2}"
    )
    assert half == printed.mask


def test_wang_li_sum_rules_for_every_t() -> None:
    assert scheme("wang-li-2018").mask.satisfies_sum_rules()


# Tan, Wang & Shi 2017 ------------------------------------------------------------------

def test_tws_origin_is_the_dlg_dubuc_scheme() -> None:
    assert scheme("tan-wang-shi-2017", u=0, v=0).mask == scheme("four-point", w="1/16").mask


def test_tws_u1_v0_is_scheme_5() -> None:
    assert scheme("tan-wang-shi-2017", u=1, v=0).mask == scheme("tws-four-point").mask


def test_tws_u0_v1_is_the_degree_8_bspline() -> None:
    # ERRATA TWS-1: exactly (1+z)^9 / 2^8 up to a shift
    assert scheme("tan-wang-shi-2017", u=0, v=1).mask == bspline_mask(8, start=-4)


def test_tws_sum_rules_for_all_u_v() -> None:
    assert scheme("tan-wang-shi-2017").mask.satisfies_sum_rules()


def test_tws_four_point_reproduces_linear_functions() -> None:
    # the paper states degree-one reproduction; we pin the true degree
    mask = scheme("tws-four-point").mask
    assert reproduces_degree(mask, 1)
    assert reproduction_degree(mask) == 1


def test_cao_tan_reconstruction_contains_its_stated_special_cases() -> None:
    ct = scheme("cao-tan-2013")
    assert ct.parameters == ("v",)
    assert ct.bind(v=1).mask == scheme("tan-wang-shi-2017", u=0, v=1).mask
    assert ct.bind(v=0).mask == scheme("dubuc-deslauriers", n=2).mask
    assert "not available" in entry("cao-tan").note


# classical families ---------------------------------------------------------------------

def test_dlg_four_point() -> None:
    four = scheme("four-point")
    assert four.bind(w="1/16").mask == scheme("dubuc-deslauriers", n=2).mask
    assert four.is_interpolatory
    assert is_symmetric(four.mask)
    assert reproduction_degree(four.bind(w="1/16").mask) == 3
    assert reproduction_degree(four.bind(w="1/20").mask) == 1


@pytest.mark.parametrize("arity", [2, 3, 4])
@pytest.mark.parametrize("n", [1, 2, 3, 4])
def test_dubuc_deslauriers_reproduces_degree_2n_minus_1(n: int, arity: int) -> None:
    dd = scheme("dubuc-deslauriers", n=n, arity=arity)
    assert dd.is_interpolatory
    assert dd.mask.satisfies_sum_rules()
    assert reproduction_degree(dd.mask) == 2 * n - 1


@pytest.mark.parametrize("degree", [1, 2, 3, 4, 5, 8])
def test_bsplines(degree: int) -> None:
    bs = scheme("b-spline", degree=degree)
    assert bs.mask.sum_factor_multiplicity() == degree + 1
    assert all(c > 0 for c in bs.mask.coefficients)
    assert reproduction_degree(bs.mask) == 1
    assert bs.mask.coefficients == bspline_mask(degree, 0).coefficients


def test_chaikin_is_the_quadratic_bspline() -> None:
    assert scheme("chaikin").mask == bspline_mask(2, start=-2)
    assert scheme("chaikin").kind == "approximating"


def test_ternary_bspline() -> None:
    cubic3 = scheme("b-spline", degree=3, arity=3)
    assert cubic3.mask.sum_factor_multiplicity() == 4
    assert cubic3.mask.satisfies_sum_rules()


def test_dyn_floater_hormann_fourth_order() -> None:
    dfh = scheme("dyn-floater-hormann-2005")
    assert is_symmetric(dfh.mask)
    assert reproduction_degree(dfh.mask) == 3  # "fourth order accuracy": cubics reproduced
    assert dfh.kind == "approximating"


def test_weissman_six_point() -> None:
    six = scheme("six-point")
    assert six.bind(w="3/256").mask == scheme("dubuc-deslauriers", n=3).mask
    assert six.bind(w=0).mask == scheme("dubuc-deslauriers", n=2).mask
    assert six.is_interpolatory
    assert reproduction_degree(six.bind(w="3/256").mask) == 5


def test_hids_ternary_four_point() -> None:
    hids = scheme("ternary-four-point")
    assert hids.arity == 3 and hids.is_interpolatory
    assert hids.mask.satisfies_sum_rules()
    assert is_symmetric(hids.mask)
    assert hids.bind(mu="1/27").mask == scheme("dubuc-deslauriers", n=2, arity=3).mask
    assert reproduction_degree(hids.bind(mu="1/15").mask) == 2  # quadratics for every mu
    assert reproduction_degree(hids.bind(mu="1/27").mask) == 3


# the catalogue as a whole ---------------------------------------------------------------

@pytest.mark.parametrize("e", entries(), ids=lambda e: e.name)
def test_every_entry_has_metadata_and_converges_formally(e) -> None:
    built = e.make()
    assert built.citation and built.description and built.name == e.name
    assert built.mask.satisfies_sum_rules()
    assert scheme(e.name).mask == built.mask
    for alias in e.aliases:
        assert scheme(alias).mask == built.mask


@pytest.mark.parametrize("e", entries(), ids=lambda e: e.name)
def test_listing_metadata_is_what_the_built_scheme_says(e) -> None:
    # `subdiv schemes` lists the plain metadata without building (no sympy); it must say
    # exactly what the sympy masks say, so the two cannot drift apart
    built = e.make()
    assert e.parameter_names() == built.parameters == built.mask.parameters
    assert e.arity == built.arity == built.mask.arity
    row = e.summary()
    assert row["name"] == built.name == e.name
    assert row["description"] == built.description and row["citation"] == built.citation
    assert row["aliases"] == list(built.aliases)
    assert row["default"] == e.default_values()
    assert set(row["default"]) == set(built.parameters)  # a default for every parameter
    assert row["parameters"] == [*built.parameters,
                                 *(f"{o.name}={o.default}" for o in e.options)]
    arity_option = [o for o in e.options if o.name == "arity"]
    if arity_option:  # listed as "any": every allowed arity really builds with that arity
        assert row["arity"] == "any"
        for m in (arity_option[0].minimum, 3, arity_option[0].maximum):
            assert e.make(arity=m).arity == m
    else:
        assert row["arity"] == built.arity


def test_required_names_exist() -> None:
    required = {"wang-li-2018", "tan-wang-shi-2017", "tan-wang-shi-2017-four-point",
                "four-point", "dubuc-deslauriers", "b-spline", "chaikin", "cao-tan-2013",
                "dyn-floater-hormann-2005", "six-point", "ternary-four-point"}
    assert required <= set(subdiv.scheme_names())


def test_unknown_names_and_parameters() -> None:
    with pytest.raises(UnknownSchemeError, match=r"did you mean.*wang-li"):
        scheme("wang-lee")
    with pytest.raises(ParameterError, match="no parameter"):
        scheme("wang-li-2018", w=1)
    with pytest.raises(ParameterError, match="out of range"):
        scheme("b-spline", degree=101)
    with pytest.raises(ParameterError, match="integer"):
        scheme("dubuc-deslauriers", n="2.5")
