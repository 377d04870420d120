"""Tests of refine(): geometry (affine invariance, rotation equivariance, reproduction),
boundary modes, parameters, batches, agreement of backends, and bad input."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import subdiv
from conftest import TEST_SCHEMES, make_scheme
from subdiv.core.errors import (
    BoundaryError,
    InvalidArgumentError,
    InvalidPointsError,
    MemoryBudgetError,
    ParameterError,
)
from subdiv.refinement.plan import make_plan, minimum_points

NAMES = TEST_SCHEMES


def make(name: str) -> subdiv.Scheme:
    return make_scheme(name)


def random_polygon(n: int, d: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).normal(size=(n, d))


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("mode", ["closed", *subdiv.BOUNDARY_MODES])
def test_affine_invariance(name: str, mode: str) -> None:
    s = make(name)
    P = random_polygon(12, 3)
    A = np.array([[2.0, 0.5, 0.0], [-1.0, 1.0, 0.3], [0.2, 0.0, 0.7]])
    b = np.array([3.0, -2.0, 0.5])
    closed = mode == "closed"
    boundary = "reflect" if closed else mode
    left = subdiv.refine(s, P @ A.T + b, 2, closed=closed, boundary=boundary)
    right = subdiv.refine(s, P, 2, closed=closed, boundary=boundary) @ A.T + b
    np.testing.assert_allclose(left, right, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("name", NAMES)
def test_closed_rotation_equivariance(name: str) -> None:
    s = make(name)
    P = random_polygon(7, 2, seed=3)
    out = subdiv.refine(s, P, 2)
    rolled = subdiv.refine(s, np.roll(P, 1, axis=0), 2)
    np.testing.assert_allclose(rolled, np.roll(out, s.arity**2, axis=0), rtol=1e-12,
                               atol=1e-13)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("mode", ["closed", *subdiv.BOUNDARY_MODES])
def test_rust_and_numpy_agree(name: str, mode: str) -> None:
    if not subdiv.rust_available():
        pytest.skip("Rust kernel not built")
    s = make(name)
    P = random_polygon(11, 2, seed=5) * 100
    closed = mode == "closed"
    kw = {"closed": closed, "boundary": "reflect" if closed else mode}
    a = subdiv.refine(s, P, 3, backend="numpy", **kw)
    b = subdiv.refine(s, P, 3, backend="rust", **kw)
    np.testing.assert_allclose(b, a, rtol=1e-12, atol=1e-12 * np.abs(a).max())


@pytest.mark.parametrize("name", NAMES)
def test_parameters_of_linear_data(name: str) -> None:
    """Every scheme here reproduces linear functions, so refined samples of x = j equal
    the documented parameter of each refined point, for every boundary mode."""
    s = make(name)
    line = np.arange(14.0)[:, None]
    for mode in ("reflect", "linear", "interior"):
        out, params = subdiv.refine(s, line, 2, closed=False, boundary=mode,
                                    return_parameters=True)
        np.testing.assert_allclose(out[:, 0], params, atol=1e-12)
        if mode != "interior":  # the extent [0, n-1] is kept
            assert params.min() >= -1e-12 and params.max() <= 13 + 1e-12
            assert params.min() <= 0.5 and params.max() >= 12.5


def test_interpolatory_reflect_keeps_the_control_points() -> None:
    s = make("four-point")
    P = random_polygon(6, 2)
    out = subdiv.refine(s, P, 3, closed=False, boundary="reflect")
    np.testing.assert_allclose(out[::8], P, atol=1e-14)
    assert out.shape == (41, 2)


def test_interior_mode_shrinks_and_uses_only_given_points() -> None:
    s = make("chaikin")
    P = random_polygon(5, 2)
    out = subdiv.refine(s, P, 1, closed=False, boundary="interior")
    assert out.shape == (8, 2)
    np.testing.assert_allclose(out[0], 0.75 * P[0] + 0.25 * P[1])


def test_batches_equal_single_curves() -> None:
    s = make("wang-li-2018")
    batch = np.stack([random_polygon(9, 3, seed=k) for k in range(4)])
    for closed in (True, False):
        out = subdiv.refine(s, batch, 2, closed=closed)
        for k in range(4):
            np.testing.assert_allclose(out[k], subdiv.refine(s, batch[k], 2, closed=closed),
                                       rtol=1e-14, atol=1e-14)


def test_input_is_not_mutated_and_levels_zero_copies() -> None:
    P = random_polygon(5, 2)
    keep = P.copy()
    out = subdiv.refine("chaikin", P, 0)
    assert out is not P and np.array_equal(out, P)
    subdiv.refine("chaikin", P, 3)
    assert np.array_equal(P, keep)


def test_one_dimensional_and_high_dimensional_points() -> None:
    for d in (1, 5):
        out = subdiv.refine("chaikin", random_polygon(6, d), 2)
        assert out.shape == (24, d)


@settings(max_examples=40, deadline=None)
@given(hnp.arrays(np.float64, st.tuples(st.integers(6, 15), st.integers(1, 3)),
                  elements=st.floats(-1e3, 1e3)),
       st.sampled_from(NAMES), st.integers(0, 3), st.booleans(),
       st.sampled_from(subdiv.BOUNDARY_MODES))
def test_refine_equals_matrix_product(P: np.ndarray, name: str, levels: int, closed: bool,
                                      mode: str) -> None:
    s = make(name)
    try:
        out = subdiv.refine(s, P, levels, closed=closed, boundary=mode, backend="numpy")
    except BoundaryError:
        return
    S = subdiv.subdivision_matrix(s, P.shape[0], closed=closed, levels=levels, boundary=mode)
    np.testing.assert_allclose(S @ P, out, rtol=1e-12, atol=1e-9)


# bad input --------------------------------------------------------------------------

@pytest.mark.parametrize(
    ("points", "message"),
    [
        ([[0.0, np.nan], [1.0, 2.0], [3.0, 4.0]], "NaN"),
        ([[0.0, np.inf], [1.0, 2.0], [3.0, 4.0]], "infinite"),
        ([[0.0, 1.0], [1.0]], "numeric array"),
        ([1.0, 2.0, 3.0], "points\\[:, None\\]"),
        (np.zeros((2, 2, 2, 2)), "shape"),
        (np.zeros((0, 2)), "empty"),
        ([["a", "b"], ["c", "d"]], "numeric"),
    ],
)
def test_bad_points(points, message: str) -> None:
    with pytest.raises(InvalidPointsError, match=message):
        subdiv.refine("chaikin", points)


def test_too_short_open_polygons_say_what_is_needed() -> None:
    s = make("wang-li-2018")
    need = minimum_points(s.mask, 3, "interior")
    assert need > 2
    with pytest.raises(BoundaryError, match=f"needs at least {need} points"):
        subdiv.refine(s, random_polygon(need - 1, 2), 3, closed=False, boundary="interior")
    subdiv.refine(s, random_polygon(need, 2), 3, closed=False, boundary="interior")
    with pytest.raises(BoundaryError, match="at least 2"):
        subdiv.refine(s, random_polygon(1, 2), 1)


def test_bad_boundary_levels_and_unbound_parameters() -> None:
    with pytest.raises(BoundaryError, match="unknown boundary mode"):
        subdiv.refine("chaikin", random_polygon(5, 2), closed=False, boundary="mirror")
    with pytest.raises(InvalidArgumentError, match="non-negative"):
        subdiv.refine("chaikin", random_polygon(5, 2), levels=-1)
    with pytest.raises(ParameterError, match="not bound"):
        subdiv.refine("wang-li-2018", random_polygon(5, 2))


def test_memory_budget_is_checked_before_allocating() -> None:
    P = random_polygon(1000, 3)
    with pytest.raises(MemoryBudgetError, match="over the memory budget"):
        subdiv.refine("chaikin", P, levels=40)  # 10^15 points: must not try
    with pytest.raises(MemoryBudgetError):
        subdiv.refine("chaikin", P, levels=5, memory_limit=1024)
    plan = make_plan(subdiv.scheme("chaikin").mask, 1000, 40)
    assert plan.output_size == 1000 * 2**40


def test_to_limit_puts_points_on_the_limit_curve() -> None:
    """Independent check: a level-12 refinement is within ~4^-12 of the limit curve."""
    from subdiv.analysis.limit import LimitError, project_to_limit

    P = random_polygon(7, 2, seed=11)
    for name in ("b-spline", "four-point", "wang-li-2018"):
        s = make(name)
        projected = project_to_limit(s, subdiv.refine(s, P, 2), 2)
        fine = subdiv.refine(s, P, 12)
        step = 2**10
        if float(s.mask.grid_shift()) == 0:  # primal: level-2 point i is level-12 i * 2^10
            np.testing.assert_allclose(projected, fine[::step], atol=1e-6)
        plain = subdiv.refine(s, P, 2)
        if s.is_interpolatory:  # refined points already lie on the limit curve
            np.testing.assert_allclose(projected, plain, atol=1e-12)
        else:
            assert not np.allclose(projected, plain, atol=1e-3)
    with pytest.raises(LimitError):
        project_to_limit(subdiv.Scheme.from_mask("[1, 1, 1]/2"), P, 1)


def test_loose_arguments_are_refused() -> None:
    P = random_polygon(5, 2)
    with pytest.raises(InvalidPointsError, match="real numbers"):
        subdiv.refine("chaikin", P + 1j)
    with pytest.raises(InvalidPointsError, match="real numbers"):
        subdiv.refine("chaikin", P > 0)
    with pytest.raises(InvalidArgumentError, match="closed must be"):
        subdiv.refine("chaikin", P, closed="yes")
    with pytest.raises(InvalidArgumentError, match="memory_limit"):
        subdiv.refine("chaikin", P, memory_limit=-5)


def test_plans_are_memoised_and_read_only() -> None:
    mask = subdiv.scheme("four-point", w="1/16").mask
    plan = make_plan(mask, 10, 3, closed=False, boundary="linear")
    assert make_plan(mask, np.int64(10), 3, closed=False, boundary="linear") is plan
    assert make_plan(mask, 10, 3, closed=False, boundary="reflect") is not plan
    rows = plan.as_array()
    assert rows is plan.as_array()
    with pytest.raises(ValueError, match="read-only"):
        rows[0, 0] = 99
    with pytest.raises(ValueError):  # nor can writing be switched back on
        rows.flags.writeable = True
    assert plan.as_array()[0].tolist() == [1, 1, 0, *rows[0, 3:].tolist()]
    for bad_n in (5.9, "5", True):
        with pytest.raises(InvalidArgumentError, match="n must be an integer"):
            make_plan(mask, bad_n, 1)
    # a refused plan is refused again, not served from the cache
    for _ in range(2):
        with pytest.raises(BoundaryError, match="too short"):
            make_plan(mask, 2, 3, closed=False, boundary="interior")


@pytest.mark.filterwarnings("error")
def test_non_finite_points_found_even_when_the_sum_overflows() -> None:
    big = np.full((6, 2), 1e308)  # the sum overflows to inf, yet every entry is finite
    np.testing.assert_allclose(subdiv.refine("chaikin", big, 1), 1e308)  # accepted
    bad = big.copy()
    bad[4, 1] = np.nan
    with pytest.raises(InvalidPointsError, match=r"first at index \(4, 1\)"):
        subdiv.refine("chaikin", bad, 1)


# a mask without a limit: refined as asked, with a warning -------------------------------

@pytest.mark.parametrize(("text", "says"), [("[1, 4, 6, 4, 1]", "not normalised"),
                                           ("[1, 1, 1]", "fails the sum rules")])
def test_refining_with_a_non_convergent_mask_warns(text: str, says: str) -> None:
    import subdiv
    from subdiv.refinement.refine import convergence_warning

    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    with pytest.warns(subdiv.SubdivWarning, match=says):
        out = subdiv.refine(text, square, levels=1)
    assert out.shape == (8, 2)
    assert convergence_warning(text) is not None
    assert convergence_warning("[1, 4, 6, 4, 1]/8") is None


def test_refining_with_a_convergent_mask_is_silent() -> None:
    import warnings

    import subdiv

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        subdiv.refine("chaikin", np.eye(4, 2), levels=2)
        subdiv.refine(subdiv.scheme("four-point", w=0.1), np.eye(4, 2), levels=2)
