"""subdiv.fit.decompose / reconstruct against refine and the subdivision matrix."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

import subdiv
from subdiv.fit import FitDataError, FitError, decompose, reconstruct

SCHEMES = [subdiv.scheme("b-spline", degree=3), subdiv.scheme("chaikin"),
           subdiv.scheme("four-point", w="1/16"), subdiv.scheme("ternary-four-point", mu="1/27")]


@pytest.mark.parametrize("scheme", SCHEMES, ids=lambda s: s.label)
@pytest.mark.parametrize("closed", [True, False])
def test_a_refinement_decomposes_into_its_coarse_polygon_with_zero_details(scheme,
                                                                          closed) -> None:
    coarse = np.random.default_rng(1).standard_normal((9, 2))
    fine = subdiv.refine(scheme, coarse, levels=2, closed=closed)
    dec = decompose(scheme, fine, levels=2, closed=closed)
    assert np.max(np.abs(dec.coarse - coarse)) < 1e-10
    assert all(float(np.max(np.abs(d))) < 1e-10 for d in dec.details)
    assert dec.sizes[-1] == 9


@pytest.mark.parametrize("scheme", SCHEMES[:3], ids=lambda s: s.label)
def test_details_are_orthogonal_to_the_subdivision_range_and_reconstruct(scheme) -> None:
    fine = np.random.default_rng(2).standard_normal((64, 3))
    dec = decompose(scheme, fine, levels=3)
    assert dec.sizes == (64, 32, 16, 8)
    for k, det in enumerate(dec.details):
        S = subdiv.subdivision_matrix(scheme, dec.sizes[k + 1], levels=1)
        assert np.max(np.abs(S.T @ det)) < 1e-10
    assert np.max(np.abs(reconstruct(scheme, dec) - fine)) < 1e-12


@pytest.mark.parametrize("closed", [True, False])
def test_exact_decomposition_reconstructs_exactly(closed) -> None:
    scheme = SCHEMES[0]
    rng = np.random.default_rng(3)
    coarse_n = 6
    n = subdiv.refine(scheme, np.zeros((coarse_n, 1)), levels=2, closed=closed).shape[0]
    fine = [[Fraction(int(v), 5) for v in row] for row in rng.integers(-9, 9, size=(n, 2))]
    dec = decompose(scheme, fine, levels=2, closed=closed)
    assert dec.exact and all(isinstance(v, Fraction) for v in dec.coarse.ravel())
    assert reconstruct(scheme, dec).tolist() == fine
    floats = decompose(scheme, np.array(fine, dtype=float), levels=2, closed=closed)
    assert np.max(np.abs(floats.coarse - dec.coarse.astype(float))) < 1e-12


def test_bad_input() -> None:
    with pytest.raises(FitDataError, match="multiple of 2"):
        decompose("chaikin", np.zeros((9, 2)))
    with pytest.raises(FitDataError, match="possible sizes"):
        decompose("b-spline", np.zeros((10, 2)), closed=False)
    with pytest.raises(FitError, match="levels"):
        decompose("chaikin", np.zeros((8, 2)), levels=0)
    with pytest.raises(FitError):
        reconstruct("chaikin", np.zeros((4, 2)))  # type: ignore[arg-type]


def test_result_object() -> None:
    dec = decompose("chaikin", np.random.default_rng(0).standard_normal((32, 2)), levels=2)
    assert "\n" not in repr(dec) and "32 -> 16 -> 8" in repr(dec)
    assert "level 2" in str(dec)
    d = dec.to_dict()
    assert d["sizes"] == [32, 16, 8] and len(d["details"]) == 2
