"""subdiv.surface.refine against an independent tensor computation S_u P S_v^T, built from
subdiv.subdivision_matrix in both directions (hypothesis over masks, arities and shapes),
and against level-by-level curve refinement along each axis; argument checks."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import subdiv
from conftest import TEST_SCHEMES, make_scheme
from subdiv.core.errors import (
    BoundaryError,
    InvalidArgumentError,
    MemoryBudgetError,
    OutputBufferError,
    ParameterError,
)
from subdiv.core.mask import Mask
from subdiv.surface import NetError, refine


def tensor_reference(su, sv, net, levels, closed, boundary):
    """S_u P S_v^T per coordinate, from the sparse subdivision matrices."""
    Su = subdiv.subdivision_matrix(su, net.shape[-3], closed=closed[0], levels=levels[0],
                                   boundary=boundary[0]).toarray()
    Sv = subdiv.subdivision_matrix(sv, net.shape[-2], closed=closed[1], levels=levels[1],
                                   boundary=boundary[1]).toarray()
    return np.einsum("Ii,...ijd,Jj->...IJd", Su, net, Sv)


@st.composite
def masks(draw):
    """A random mask of arity 2..4 whose sub-masks each sum to 1 (an affine scheme)."""
    arity = draw(st.integers(2, 4))
    width = draw(st.integers(1, 4))
    coeffs = np.zeros(arity * width)
    for r in range(arity):
        raw = draw(st.lists(st.integers(-3, 6), min_size=width, max_size=width))
        total = sum(raw)
        if total == 0:
            raw[0] += 1
            total = 1
        coeffs[r::arity] = np.array(raw, dtype=float) / total
    start = draw(st.integers(-arity * width, 0))
    return Mask(coeffs.tolist(), start=start, arity=arity)


@settings(max_examples=60, deadline=None)
@given(st.one_of(masks(), st.sampled_from(TEST_SCHEMES).map(make_scheme)),
       st.one_of(masks(), st.sampled_from(TEST_SCHEMES).map(make_scheme)),
       st.integers(3, 9), st.integers(3, 9), st.integers(1, 3),
       st.tuples(st.integers(0, 2), st.integers(0, 2)),
       st.tuples(st.booleans(), st.booleans()),
       st.tuples(st.sampled_from(subdiv.BOUNDARY_MODES), st.sampled_from(subdiv.BOUNDARY_MODES)),
       st.booleans(), st.integers(0, 2**31))
def test_refine_equals_tensor_matrix_product(su, sv, m, n, d, levels, closed, boundary,
                                             batched, seed) -> None:
    rng = np.random.default_rng(seed)
    net = rng.normal(size=(2, m, n, d) if batched else (m, n, d))
    try:
        out = refine((su, sv), net, levels, closed, boundary)
    except BoundaryError:
        with pytest.raises(BoundaryError):
            tensor_reference(su, sv, net, levels, closed, boundary)
        return
    expected = tensor_reference(su, sv, net, levels, closed, boundary)
    assert out.shape == expected.shape
    scale = 1 + np.abs(expected).max()
    np.testing.assert_allclose(out, expected, rtol=1e-10, atol=1e-10 * scale)


def test_closed_equals_curve_refinement_level_by_level_along_each_axis() -> None:
    wl = subdiv.scheme("wang-li-2018", t="1/3")
    tern = make_scheme("ternary-four-point")
    net = np.random.default_rng(1).normal(size=(7, 8, 3))
    expected = net
    for _ in range(2):  # one level along u for every column, then along v for every row
        cols = np.stack([subdiv.refine(wl, expected[:, j], 1)
                         for j in range(expected.shape[1])], axis=1)
        expected = np.stack([subdiv.refine(tern, cols[i], 1)
                             for i in range(cols.shape[0])], axis=0)
    np.testing.assert_allclose(refine((wl, tern), net, 2), expected, atol=1e-12)


@pytest.mark.parametrize("closed", [(True, False), (False, True), (False, False)])
@pytest.mark.parametrize("boundary", subdiv.BOUNDARY_MODES)
def test_open_equals_curve_refinement_of_every_column_then_every_row(closed, boundary) -> None:
    wl = subdiv.scheme("wang-li-2018", t="1/3")
    tern = make_scheme("ternary-four-point")
    net = np.random.default_rng(4).normal(size=(9, 10, 2))
    cols = np.stack([subdiv.refine(wl, net[:, j], 2, closed=closed[0], boundary=boundary)
                     for j in range(net.shape[1])], axis=1)
    expected = np.stack([subdiv.refine(tern, cols[i], 2, closed=closed[1], boundary=boundary)
                         for i in range(cols.shape[0])], axis=0)
    np.testing.assert_allclose(refine((wl, tern), net, 2, closed, boundary), expected,
                               atol=1e-12)


def test_out_threads_and_float32() -> None:
    four = subdiv.scheme("four-point", w="1/16")
    net = np.random.default_rng(2).normal(size=(3, 6, 5, 3))
    reference = refine(four, net, levels=2, closed=(False, True))
    out = np.empty_like(reference)
    assert refine(four, net, 2, (False, True), out=out, threads=1) is out
    np.testing.assert_array_equal(out, reference)
    single = refine(four, net, 2, (False, True), dtype=np.float32)
    assert single.dtype == np.float32
    np.testing.assert_allclose(single, reference, rtol=1e-5, atol=1e-5)
    assert np.array_equal(refine(four, net, 0), net)


def test_levels_per_direction_and_mixed_arity() -> None:
    net = np.random.default_rng(3).normal(size=(4, 5, 2))
    out = refine(("chaikin", make_scheme("b-spline:3:3")), net, levels=(1, 2))
    assert out.shape == (8, 5 * 9, 2)
    np.testing.assert_allclose(out, tensor_reference("chaikin", make_scheme("b-spline:3:3"),
                                                     net, (1, 2), (True, True),
                                                     ("reflect", "reflect")), atol=1e-12)


def test_bilinear_net_is_reproduced_by_a_linear_reproducing_scheme() -> None:
    i, j = np.meshgrid(np.arange(6.0), np.arange(5.0), indexing="ij")
    plane = np.stack([i, j, 2 * i - 3 * j + 1], axis=-1)
    fine = refine(subdiv.scheme("four-point", w="1/16"), plane, 2, closed=False)
    x, y = fine[..., 0], fine[..., 1]
    np.testing.assert_allclose(fine[..., 2], 2 * x - 3 * y + 1, atol=1e-12)
    np.testing.assert_allclose(x[:, 0], np.linspace(0, 5, 21), atol=1e-12)


def test_checks_happen_before_work_and_name_the_problem() -> None:
    net = np.zeros((4, 4, 3))
    with pytest.raises(NetError, match="shape"):
        refine("chaikin", np.zeros((4, 3)))
    with pytest.raises(NetError, match="NaN"):
        refine("chaikin", np.full((3, 3, 3), np.nan))
    with pytest.raises(NetError, match="ragged"):
        refine("chaikin", [[[0, 0]], [[0, 0], [1, 1]]])
    with pytest.raises(InvalidArgumentError, match="pair"):
        refine("chaikin", net, closed=(True, True, True))
    with pytest.raises(InvalidArgumentError, match="levels"):
        refine("chaikin", net, levels=-1)
    with pytest.raises(ParameterError):
        refine("four-point", net)
    with pytest.raises(BoundaryError, match="too short"):
        refine(subdiv.scheme("wang-li-2018", t="1/2"), np.zeros((2, 4, 3)), closed=False)
    with pytest.raises(OutputBufferError, match="shape"):
        refine("chaikin", net, out=np.empty((8, 8, 2)))
    with pytest.raises(OutputBufferError, match="shares memory"):
        big = np.zeros((8, 8, 3))
        refine("chaikin", big[:4, :4], out=big)
    with pytest.raises(MemoryBudgetError, match=r"output plus the (kernel's buffers|u-refined)"):
        refine("chaikin", net, levels=8, memory_limit=10**6)
    with pytest.raises(InvalidArgumentError, match="dtype"):
        refine("chaikin", net, dtype=np.int32)


def test_a_huge_memory_limit_is_capped_by_what_the_machine_holds() -> None:
    from subdiv.core.errors import MemoryBudgetError
    from subdiv.surface import torus_net

    with pytest.raises(MemoryBudgetError, match="more than this process can allocate"):
        refine("b-spline", torus_net(8, 6), levels=20, memory_limit=2**80)
