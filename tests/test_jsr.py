"""Joint spectral radius: bounds, certificates, budgets."""

from __future__ import annotations

import time

import numpy as np
import pytest

from subdiv.analysis.jsr import JSRBudget, JSRError, joint_spectral_radius
from subdiv.core.errors import SubdivError


def test_single_matrix_is_its_spectral_radius() -> None:
    A = np.array([[[2.0, 1.0], [0.0, 0.5]]])
    r = joint_spectral_radius(A)
    assert r.exact and r.lower == pytest.approx(2.0) and r.upper == pytest.approx(2.0)


def test_golden_ratio_pair_is_certified() -> None:
    A = np.array([[[1.0, 1.0], [0.0, 1.0]], [[1.0, 0.0], [1.0, 1.0]]])
    r = joint_spectral_radius(A)
    golden = (1 + 5**0.5) / 2
    assert r.exact and r.method in ("polytope", "norms")
    assert r.lower == pytest.approx(golden, rel=1e-12)
    assert sorted(r.product) == [0, 1]


def test_dubuc_difference_matrices_have_jsr_one_quarter() -> None:
    A = np.array([[[-1.0, 0.0], [-1.0, 4.0]], [[4.0, -1.0], [0.0, -1.0]]]) / 16
    r = joint_spectral_radius(A)
    assert r.exact and r.upper == pytest.approx(0.25, rel=1e-9)


def test_bounds_bracket_random_products() -> None:
    rng = np.random.default_rng(7)
    for _ in range(5):
        A = rng.normal(size=(2, 3, 3))
        r = joint_spectral_radius(A, JSRBudget(max_time=5))
        assert r.lower <= r.upper * (1 + 1e-12)
        # any product gives a lower bound, long norms an upper bound
        P = A[0] @ A[1] @ A[1]
        assert max(abs(np.linalg.eigvals(P))) ** (1 / 3) <= r.upper * (1 + 1e-9)


def test_commuting_diagonal_matrices() -> None:
    A = np.array([np.diag([0.5, 0.2]), np.diag([0.1, 0.7])])
    r = joint_spectral_radius(A)
    assert r.exact and r.upper == pytest.approx(0.7)


def test_time_budget_returns_bounds_not_exact() -> None:
    rng = np.random.default_rng(3)
    A = rng.normal(size=(3, 6, 6))
    start = time.monotonic()
    r = joint_spectral_radius(A, JSRBudget(max_time=0.2, max_length=30))
    assert time.monotonic() - start < 3.0
    assert r.lower <= r.upper
    if not r.exact:
        assert r.budget_hit in {"time", "length", "products", "vertices"}


def test_length_budget_is_respected() -> None:
    A = np.array([[[1.0, 1.0], [0.0, 1.0]], [[1.0, 0.0], [1.0, 1.0]]])
    r = joint_spectral_radius(A, JSRBudget(max_length=3))
    assert r.length <= 3


def test_bad_input_is_a_subdiv_error() -> None:
    with pytest.raises(JSRError):
        joint_spectral_radius(np.zeros((2, 2, 3)))
    with pytest.raises(SubdivError):
        joint_spectral_radius([[[float("nan")]]])
    with pytest.raises(SubdivError):
        JSRBudget(max_length=0)


def test_zero_matrices() -> None:
    r = joint_spectral_radius(np.zeros((2, 2, 2)))
    assert r.exact and r.upper == 0
