"""The compiled fitting paths (issue 26) against dense linear algebra on random data.

* closed interpolation by the kernel's recursive filters (``method="recursive"``) equals a
  dense solve of the circulant system to 1e-12 relative, for several schemes, dimensions
  (1 .. 5: the fixed-width and the general path) and thread counts;
* the banded normal equations (``subdiv.fit._assemble``) equal ``A^T A`` and ``A^T q`` of
  the design matrix, closed and open (both ghost rules), and a fit through them equals the
  dense least-squares solution.
"""

from __future__ import annotations

import numpy as np
import pytest

import subdiv
from subdiv import _kernel
from subdiv.analysis.limit import limit_stencil
from subdiv.fit import interpolate, least_squares
from subdiv.fit._assemble import assemble, residual_norms
from subdiv.fit.basis import design_matrix, limit_basis
from subdiv.fit.interpolate import RECURSIVE_MIN_POINTS, _filter_plan
from subdiv.fit.least_squares import difference_matrix

SCHEMES = [
    subdiv.scheme("b-spline", degree=3),
    subdiv.scheme("b-spline", degree=5),
    subdiv.scheme("chaikin"),
    subdiv.scheme("wang-li-2018", t="1/2"),
    subdiv.scheme("wang-li-2018", t="3/2"),  # complex roots: second-order sections
    subdiv.scheme("cao-tan-2013", v="2"),
]


def _dense_circulant(scheme, n: int) -> np.ndarray:
    st = limit_stencil(scheme, 0)
    W = np.zeros((n, n))
    rows = np.arange(n)
    for o, w in zip(st.offsets, st.weights, strict=True):
        np.add.at(W, (rows, (rows + o) % n), float(w))
    return W


@pytest.mark.parametrize("scheme", SCHEMES, ids=lambda s: s.label)
def test_recursive_solve_equals_dense_solve(scheme) -> None:
    n = RECURSIVE_MIN_POINTS + 7  # the recursive path starts here
    W = _dense_circulant(scheme, n)
    rng = np.random.default_rng(3)
    for d in (1, 3, 5):
        q = rng.standard_normal((n, d))
        fit = interpolate(scheme, q)
        assert fit.method == "recursive"
        ref = np.linalg.solve(W, q)
        assert np.max(np.abs(fit.control - ref)) <= 1e-12 * np.max(np.abs(ref))
        assert fit.residual_rms == pytest.approx(
            np.sqrt(np.mean(np.sum((W @ fit.control - q) ** 2, axis=1))), rel=1e-6, abs=1e-16)


def test_kernel_blocks_and_threads_agree() -> None:
    scheme = subdiv.scheme("wang-li-2018", t="1/2")
    st = limit_stencil(scheme, 0)
    offs, ws = [int(o) for o in st.offsets], [float(w) for w in st.weights]
    causal, anti, gain, shift, warm = _filter_plan(tuple(offs), tuple(ws))
    q = np.random.default_rng(4).standard_normal((50_001, 2))
    one = _kernel.periodic_solve(q, causal, anti, gain, shift, warm, offs, ws, 1)
    for threads in (2, 7):
        many = _kernel.periodic_solve(q, causal, anti, gain, shift, warm, offs, ws, threads)
        assert np.max(np.abs(many[0] - one[0])) < 1e-13
    # a strided input is copied, not misread
    wide = np.random.default_rng(5).standard_normal((50_001, 4))
    strided = _kernel.periodic_solve(wide[:, ::2], causal, anti, gain, shift, warm, offs, ws, 0)
    dense = _kernel.periodic_solve(np.ascontiguousarray(wide[:, ::2]), causal, anti, gain,
                                   shift, warm, offs, ws, 0)
    assert np.array_equal(strided[0], dense[0])


def test_kernel_refuses_bad_arguments() -> None:
    empty = np.zeros((0, 2))
    with pytest.raises(ValueError, match="sections"):
        _kernel.periodic_solve(np.ones((10, 2)), np.ones((1, 3)), empty, 1.0, 0, (0, 0),
                               [0], [1.0], 0)
    with pytest.raises(_kernel.KernelError, match="finite"):
        _kernel.periodic_solve(np.ones((10, 2)), np.array([[np.nan, 0.0]]), empty, 1.0, 0,
                               (0, 0), [0], [1.0], 0)


CASES = [(True, None), (False, "reflect"), (False, "linear")]


@pytest.mark.parametrize("scheme", [SCHEMES[0], SCHEMES[2], SCHEMES[3],
                                    subdiv.scheme("four-point", w="1/16")],
                         ids=lambda s: s.label)
@pytest.mark.parametrize(("closed", "boundary"), CASES)
def test_banded_normal_equations_equal_the_design_matrix(scheme, closed, boundary) -> None:
    basis = limit_basis(scheme)
    rng = np.random.default_rng(6)
    m, n = 23, 700
    span = m if closed else m - 1
    t = np.sort(rng.uniform(0, span, n))
    if not closed:
        t[0], t[-1] = 0.0, span
    q = rng.standard_normal((n, 3))
    banded = assemble(basis, t, q, m, closed, boundary)
    A = design_matrix(basis, t, m, closed, boundary).toarray()
    gram = A.T @ A
    assert np.max(np.abs(banded.gram.toarray() - gram)) <= 1e-12 * np.max(np.abs(gram))
    assert np.max(np.abs(banded.rhs - A.T @ q)) <= 1e-12 * np.max(np.abs(A.T @ q))
    control = rng.standard_normal((m, 3))
    total, worst = residual_norms(banded, basis, t, q, control)
    dist = np.sqrt(np.sum((A @ control - q) ** 2, axis=1))
    assert total == pytest.approx(np.sum(dist**2), rel=1e-12)
    assert worst == pytest.approx(dist.max(), rel=1e-12)


@pytest.mark.parametrize(("closed", "boundary"), CASES)
def test_fit_equals_dense_least_squares(closed, boundary) -> None:
    scheme = SCHEMES[0]
    rng = np.random.default_rng(7)
    m, n, s = 40, 2000, 0.3
    q = rng.standard_normal((n, 2))
    fit = least_squares(scheme, q, m, smoothing=s, closed=closed, boundary=boundary or "reflect")
    A = design_matrix(limit_basis(scheme), fit.parameters, m, closed, boundary).toarray()
    D = difference_matrix(m, 2, closed).toarray()
    ref = np.linalg.solve(A.T @ A + s * D.T @ D, A.T @ q)
    assert np.max(np.abs(fit.control - ref)) <= 1e-12 * np.max(np.abs(ref))
    dist = np.sqrt(np.sum((A @ ref - q) ** 2, axis=1))
    assert fit.residual_rms == pytest.approx(np.sqrt(np.mean(dist**2)), rel=1e-12)
    assert fit.residual_max == pytest.approx(dist.max(), rel=1e-12)


def test_unsorted_and_wrapping_parameters() -> None:
    basis = limit_basis(SCHEMES[0])
    rng = np.random.default_rng(8)
    m = 4  # fewer control points than the basis width: columns wrap onto each other
    t = rng.uniform(0, m, 300)
    q = rng.standard_normal((300, 1))
    banded = assemble(basis, t, q, m, True, None)
    A = design_matrix(basis, t, m, True, None).toarray()
    assert np.allclose(banded.gram.toarray(), A.T @ A, rtol=1e-12, atol=1e-14)
    assert np.allclose(banded.rhs, A.T @ q, rtol=1e-12, atol=1e-14)
