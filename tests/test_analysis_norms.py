"""Norm criterion and certificates."""

from __future__ import annotations

from fractions import Fraction

import pytest

from subdiv.analysis import LMAX_CAP, LmaxError, certify, lstep_norm
from subdiv.core.catalog import scheme
from subdiv.core.errors import SubdivError
from subdiv.core.mask import Mask


def test_four_point_classic() -> None:
    mask = scheme("four-point", w="1/16").mask
    assert lstep_norm(mask, 0, 1) == Fraction(5, 8)
    assert lstep_norm(mask, 1, 1) == 1  # L = 1 fails for C^1 ...
    assert lstep_norm(mask, 1, 2) == Fraction(3, 4)  # ... L = 2 proves it
    cert = certify(mask, lmax=4)
    assert cert.smoothness == 1 and (cert.witness.n, cert.witness.levels) == (1, 2)
    assert cert.to_dict()["sufficient_condition_only"] is True


@pytest.mark.parametrize("degree", [2, 3, 5])
def test_bspline_certified_degree_minus_one(degree: int) -> None:
    cert = certify(scheme("b-spline", degree=degree).mask, lmax=3)
    assert cert.smoothness == degree - 1
    assert all(w.norm == Fraction(1, 2) for w in cert.witnesses)


def test_ternary_exact() -> None:
    cert = certify(scheme("b-spline", degree=3, arity=3).mask, lmax=2)
    assert cert.smoothness == 2 and cert.witness.norm == Fraction(1, 3)


def test_float_masks_give_float_norms() -> None:
    value = lstep_norm(scheme("wang-li-2018", t=0.5).mask, 3, 2)
    assert isinstance(value, float) and abs(value - 0.75) < 1e-12


def test_non_convergent_certificate() -> None:
    cert = certify(Mask.from_text("[1, 2, 3]/4"))
    assert cert.smoothness is None and cert.convergent is False
    assert "sum rules fail" in cert.reason


def test_lmax_cap() -> None:
    with pytest.raises(LmaxError, match="cap"):
        certify(scheme("chaikin").mask, lmax=LMAX_CAP + 1)
    with pytest.raises(LmaxError):
        certify(scheme("chaikin").mask, lmax=0)
    assert issubclass(LmaxError, SubdivError)
