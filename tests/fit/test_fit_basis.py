"""The limit-curve basis of subdiv.fit against scipy's B-splines and exact limit values."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.interpolate as si

import subdiv
from subdiv.fit.basis import design_matrix, limit_basis


def test_cubic_bspline_basis_equals_scipy() -> None:
    basis = limit_basis(subdiv.scheme("b-spline", degree=3))
    u = np.linspace(-2.5, 2.5, 20001)
    ref = np.nan_to_num(si.BSpline.basis_element([-2, -1, 0, 1, 2], extrapolate=False)(u))
    assert np.max(np.abs(basis(u) - ref)) < 1e-14
    assert basis.kind == "hermite" and basis.error < 1e-14


@pytest.mark.parametrize("scheme", [subdiv.scheme("wang-li-2018", t="1/2"),
                                    subdiv.scheme("ternary-four-point", mu="1/27"),
                                    subdiv.scheme("chaikin")], ids=lambda s: s.label)
def test_basis_at_m_adic_points_equals_the_exact_basic_limit_function(scheme) -> None:
    x, exact = subdiv.basic_limit_function(scheme, level=3)  # rational arithmetic
    basis = limit_basis(scheme)
    assert np.max(np.abs(basis(x) - exact)) < 1e-12
    assert basis.error < 1e-6


def test_measured_error_is_an_honest_bound_between_samples() -> None:
    scheme = subdiv.scheme("dubuc-deslauriers")
    basis = limit_basis(scheme)
    x, exact = subdiv.basic_limit_function(scheme, level=basis.level + 1)
    assert np.max(np.abs(basis(x) - exact)) <= basis.error * (1 + 1e-9) + 1e-15


def test_design_matrix_rows_are_partitions_of_unity_and_open_ghosts_fold_in() -> None:
    basis = limit_basis("chaikin")
    t = np.linspace(0, 9, 101)
    for closed, boundary in [(True, None), (False, "reflect"), (False, "linear")]:
        A = design_matrix(basis, t, 10, closed, boundary)
        assert A.shape == (101, 10)
        assert np.allclose(np.asarray(A.sum(axis=1)).ravel(), 1.0, atol=1e-12)
