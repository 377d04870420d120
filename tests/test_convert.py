"""One conversion: every analysis entry point takes a Scheme, a Mask, a name or mask text.

Each result from a Scheme, a name or mask text is compared with the result from the bare
Mask (the path that worked before), so the test fails if a conversion changes the answer.
"""

from __future__ import annotations

import pytest

import subdiv
from subdiv.analysis import (
    analyse_symbol,
    certify,
    difference_mask,
    lstep_norm,
    one_parameter_ranges,
    two_parameter_regions,
)
from subdiv.core.convert import as_mask, as_scheme, label_of
from subdiv.core.errors import SchemeError, SubdivError


def test_analysis_takes_a_scheme_like_a_mask():
    wl = subdiv.scheme("wang-li-2018")
    assert analyse_symbol(wl).multiplicity == analyse_symbol(wl.mask).multiplicity
    assert str(difference_mask(wl, 1)) == str(difference_mask(wl.mask, 1))
    bound = wl.bind(t="1/2")
    assert certify(bound).smoothness == certify(bound.mask).smoothness == 3
    assert lstep_norm(bound, 1, 2) == lstep_norm(bound.mask, 1, 2)


def test_mask_text_and_names_are_accepted():
    # (1 + z)^4 / 8: the cubic B-spline, C^2 by the norm criterion, alpha = 3
    assert certify("[1, 4, 6, 4, 1]/8").smoothness == certify(
        subdiv.Mask.from_text("[1, 4, 6, 4, 1]/8")).smoothness
    reg = subdiv.hoelder_regularity("[1, 4, 6, 4, 1]/8")
    assert reg.alpha == pytest.approx(3.0) and reg.label == "custom"
    assert reg.alpha == subdiv.hoelder_regularity(subdiv.scheme("b-spline", degree=3)).alpha
    assert subdiv.hoelder_regularity("chaikin").label == "chaikin"


def test_ranges_report_the_schemes_own_label():
    wl = subdiv.scheme("wang-li-2018")
    r = one_parameter_ranges(wl, "t", lmax=1, nmax=0)
    assert r.label == "wang-li-2018"
    assert str(r.orders[0].exact[0]) == str(
        one_parameter_ranges(wl.mask, "t", lmax=1, nmax=0).orders[0].exact[0])
    mine = subdiv.Scheme.from_mask("[-w, 0, 1/2+w, 1, 1/2+w, 0, -w]", params=["w"],
                                   name="my-four")
    assert one_parameter_ranges(mine, lmax=1, nmax=0).label == "my-four"
    tws = subdiv.scheme("tan-wang-shi-2017")
    two = two_parameter_regions(tws, lmax=1, grid=(3, 3))
    assert two.label == "tan-wang-shi-2017"
    assert two.polygon(0).vertices == two_parameter_regions(
        tws.mask, lmax=1, grid=(3, 3)).polygon(0).vertices


def test_conversion_errors_are_subdiv_errors():
    with pytest.raises(SchemeError):
        as_scheme(3.5)
    for bad in (None, object(), 1j):
        with pytest.raises(SubdivError):
            certify(bad)
        with pytest.raises(SubdivError):
            analyse_symbol(bad)
    assert as_mask("[1, 2, 1]/2").arity == 2
    assert label_of(subdiv.Mask.from_text("[1, 2, 1]/2")) == "custom"
