"""The fused kernel, stencil tables and the refine() options out=, threads=, dtype=.

Every kernel path is compared with the numpy reference backend: float64 to 1e-12 relative
(``atol = 1e-12 * scale``, ``scale`` bounding the size of every intermediate value), float32
to ``FLOAT32_TOL * (levels + 1) * scale`` with ``FLOAT32_TOL = 1e-5`` (about 80 float32
ulps per level: each level rounds every product and sum once in single precision).
"""

from __future__ import annotations

import subprocess
import sys
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import subdiv
from conftest import TEST_SCHEMES, make_scheme
from subdiv import (
    InvalidArgumentError,
    InvalidPointsError,
    OutputBufferError,
    StencilTable,
    _kernel,
)
from subdiv.core.errors import BoundaryError, MemoryBudgetError

pytestmark = [
    pytest.mark.skipif(not subdiv.rust_available(), reason="Rust kernel not built"),
    # random masks: most fail the sum rules on purpose (the kernel must still agree)
    pytest.mark.filterwarnings("ignore::subdiv.SubdivWarning"),
]

FLOAT32_TOL = 1e-5
NAMES = TEST_SCHEMES
ROOT = Path(__file__).resolve().parents[1]


def make(name: str) -> subdiv.Mask:
    return make_scheme(name).mask


@st.composite
def random_masks(draw) -> subdiv.Mask:
    m = draw(st.integers(2, 4))
    length = draw(st.integers(1, 10))
    coeffs = draw(st.lists(st.floats(-1, 1, allow_nan=False), min_size=length,
                           max_size=length))
    if draw(st.booleans()) and length > 2:  # zeros at sub-mask ends and inside
        coeffs[0] = 0.0
        coeffs[length // 2] = 0.0
    if not any(coeffs):
        coeffs[-1] = 0.5
    return subdiv.Mask(coeffs, start=draw(st.integers(-8, 2)), arity=m)


masks = st.one_of(st.sampled_from(NAMES).map(make), random_masks())
modes = st.sampled_from(["closed", "reflect", "linear", "interior"])


def scale_of(mask: subdiv.Mask, P: np.ndarray, levels: int) -> float:
    growth = max(1.0, float(np.abs(mask.to_numpy()).sum()))
    return max(1.0, float(np.abs(P).max())) * growth**levels


def refine_both(mask, P, levels, mode, **kw):
    closed = mode == "closed"
    boundary = "reflect" if closed else mode
    try:
        ref = subdiv.refine(mask, P, levels, closed=closed, boundary=boundary,
                            backend="numpy")
    except BoundaryError:
        return None, None
    got = subdiv.refine(mask, P, levels, closed=closed, boundary=boundary, backend="rust",
                        **kw)
    return got, ref


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mask=masks, mode=modes, n=st.integers(2, 40), d=st.integers(1, 6),
       levels=st.integers(0, 4), batch=st.sampled_from([None, 1, 3]),
       threads=st.sampled_from([None, 1, 2, 3]),
       dtype=st.sampled_from([np.float64, np.float32]), seed=st.integers(0, 2**16))
def test_fused_equals_reference(mask, mode, n, d, levels, batch, threads, dtype, seed):
    rng = np.random.default_rng(seed)
    shape = (n, d) if batch is None else (batch, n, d)
    P = rng.normal(size=shape) * 10
    got, ref = refine_both(mask, P, levels, mode, threads=threads, dtype=dtype)
    assume(ref is not None)
    assert got.dtype == dtype and got.shape == ref.shape
    scale = scale_of(mask, P, levels)
    if dtype == np.float64:
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * scale)
    else:
        np.testing.assert_allclose(got, ref, rtol=0, atol=FLOAT32_TOL * (levels + 1) * scale)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("mode", ["closed", "reflect", "linear", "interior"])
def test_long_curves_many_blocks(name: str, mode: str) -> None:
    """Outputs spanning many cache blocks, with the ends handled exactly."""
    mask = make(name)
    P = np.random.default_rng(1).normal(size=(700, 3))
    for threads in (1, 2):
        got, ref = refine_both(mask, P, 4, mode, threads=threads)
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-12 * scale_of(mask, P, 4))


@pytest.mark.parametrize("mode", ["closed", "reflect", "interior"])
def test_batches_of_small_and_large_curves(mode: str) -> None:
    mask = make("four-point")
    for b, n in ((500, 5), (3, 2000)):
        P = np.random.default_rng(b).normal(size=(b, n, 2))
        got, ref = refine_both(mask, P, 3, mode, threads=2)
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-11)
        single = subdiv.refine(mask, P[b // 2], 3, closed=mode == "closed",
                               boundary="reflect" if mode == "closed" else mode)
        np.testing.assert_allclose(got[b // 2], single, rtol=1e-14, atol=1e-14)


def test_out_is_filled_and_returned() -> None:
    P = np.random.default_rng(0).normal(size=(4, 9, 2))
    expect = subdiv.refine("chaikin", P, 3)
    buf = np.full(expect.shape, np.nan)
    assert subdiv.refine("chaikin", P, 3, out=buf) is buf
    np.testing.assert_array_equal(buf, expect)
    buf32 = np.empty(expect.shape, dtype=np.float32)
    assert subdiv.refine("chaikin", P, 3, out=buf32, dtype="float32") is buf32
    buf_np = np.empty(expect.shape)
    subdiv.refine("chaikin", P, 3, out=buf_np, backend="numpy")
    np.testing.assert_allclose(buf_np, expect, rtol=1e-12, atol=1e-12)


def test_threads_give_identical_results() -> None:
    P = np.random.default_rng(2).normal(size=(3000, 2))
    outs = [subdiv.refine("b-spline", P, 5, threads=t) for t in (1, 2, 4)]
    assert all(np.array_equal(outs[0], o) for o in outs[1:])


# bad input: clear errors before any work -------------------------------------------------

P4 = np.random.default_rng(3).normal(size=(6, 2))


@pytest.mark.parametrize(
    ("out", "match"),
    [
        (np.empty((23, 2)), "shape"),
        (np.empty((24, 3)), "shape"),
        (np.empty((1, 24, 2)), "shape"),
        (np.empty((24, 2), dtype=np.float32), "dtype"),
        (np.empty((24, 2), dtype=np.int64), "dtype"),
        (np.empty((2, 24)).T, "C-contiguous"),
        (np.empty((48, 2))[::2], "C-contiguous"),
        ([[0.0, 0.0]] * 24, "numpy array"),
    ],
)
def test_bad_out(out, match: str) -> None:
    sentinel = out.copy() if isinstance(out, np.ndarray) else None
    with pytest.raises(OutputBufferError, match=match):
        subdiv.refine("chaikin", P4, 2, out=out)
    if sentinel is not None and out.dtype.kind == "f":  # untouched: no work was done
        np.testing.assert_array_equal(out, sentinel)


def test_read_only_and_aliasing_out() -> None:
    buf = np.empty((24, 2))
    buf.flags.writeable = False
    with pytest.raises(OutputBufferError, match="read-only"):
        subdiv.refine("chaikin", P4, 2, out=buf)
    big = np.zeros((30, 2))
    with pytest.raises(OutputBufferError, match="shares memory"):
        subdiv.refine("chaikin", big[6:12], 2, out=big[:24])


@pytest.mark.parametrize("threads", [0, -1, 1.5, "2", True])
def test_bad_threads(threads) -> None:
    with pytest.raises(InvalidArgumentError, match="threads"):
        subdiv.refine("chaikin", P4, 2, threads=threads)


@pytest.mark.parametrize("dtype", [np.int32, np.float16, "complex128", "nope"])
def test_bad_dtype(dtype) -> None:
    with pytest.raises(InvalidArgumentError, match="dtype"):
        subdiv.refine("chaikin", P4, 2, dtype=dtype)


def test_ragged_batches() -> None:
    with pytest.raises(InvalidPointsError, match="ragged batch"):
        subdiv.refine("chaikin", [np.zeros((5, 2)), np.zeros((6, 2))], 1)
    with pytest.raises(InvalidPointsError, match="ragged batch"):
        subdiv.refine("chaikin", [np.zeros((5, 2)), np.zeros((5, 3))], 1)
    # equal curves as a list form a batch
    assert subdiv.refine("chaikin", [np.eye(5, 2), np.eye(5, 2)], 1).shape == (2, 10, 2)


def test_kernel_rejects_bad_arrays_directly() -> None:
    from subdiv import _kernel

    coeffs, empty = np.array([0.25, 0.75, 0.75, 0.25]), np.zeros((0, 5), dtype=np.int64)
    P = np.zeros((1, 4, 2))
    with pytest.raises(TypeError):
        _kernel.refine_into(P, np.zeros((1, 8, 2), np.float32), coeffs, -2, 2, 1, empty, 0,
                            True, 0)
    with pytest.raises(ValueError, match="out has"):
        _kernel.refine_into(P, np.zeros((1, 9, 2)), coeffs, -2, 2, 1, empty, 0, True, 0)
    with pytest.raises(ValueError, match="contiguous"):
        _kernel.refine_into(P, np.zeros((1, 2, 8)).transpose(0, 2, 1), coeffs, -2, 2, 1,
                            empty, 0, True, 0)


# memory -------------------------------------------------------------------------------------

def test_peak_memory_is_about_the_output() -> None:
    P = np.random.default_rng(4).normal(size=(1000, 2))
    subdiv.refine("chaikin", P, 1)  # warm up
    tracemalloc.start()
    try:
        out = subdiv.refine("chaikin", P, 9)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak <= 1.2 * out.nbytes, (peak, out.nbytes)


def _workspace(levels: int, itemsize: int) -> int:
    """The fused kernel's own tables and level buffers for chaikin on (1000, 2) points."""
    mask = subdiv.scheme("chaikin").mask
    return _kernel.workspace_bytes(1000, 2, 1, mask.to_numpy(), mask.start, mask.arity, levels,
                                   np.zeros((0, 5), dtype=np.int64), 0, True, 0, itemsize)


def test_memory_budget_counts_what_is_allocated() -> None:
    P = np.zeros((1000, 2))
    out_bytes = 1000 * 2**6 * 2 * 8
    need = out_bytes + _workspace(6, 8)  # the fused kernel: the output and its workspace
    assert _workspace(6, 8) < out_bytes // 2
    subdiv.refine("chaikin", P, 6, memory_limit=need)
    with pytest.raises(MemoryBudgetError):
        subdiv.refine("chaikin", P, 6, memory_limit=need - 1)
    with pytest.raises(MemoryBudgetError):
        subdiv.refine("chaikin", P, 6, memory_limit=out_bytes, backend="numpy")
    subdiv.refine("chaikin", P, 6, memory_limit=out_bytes // 2 + _workspace(6, 4),
                  dtype=np.float32)


# stencil tables -----------------------------------------------------------------------------

@settings(max_examples=40, deadline=None)
@given(name=st.sampled_from(NAMES), mode=modes, n=st.integers(6, 30), levels=st.integers(0, 3),
       batch=st.sampled_from([None, 2]), dtype=st.sampled_from([np.float64, np.float32]))
def test_stencil_table_equals_refine(name, mode, n, levels, batch, dtype):
    mask = make(name)
    closed = mode == "closed"
    boundary = "reflect" if closed else mode
    try:
        table = subdiv.refinement_table(mask, n, levels, closed=closed, boundary=boundary)
    except BoundaryError:
        return
    P = np.random.default_rng(n).normal(size=(n, 2) if batch is None else (batch, n, 2))
    ref = subdiv.refine(mask, P, levels, closed=closed, boundary=boundary, backend="numpy")
    got = table.apply(P, dtype=dtype, threads=2)
    tol = 1e-12 if dtype == np.float64 else FLOAT32_TOL * (levels + 1)
    np.testing.assert_allclose(got, ref, rtol=0, atol=tol * scale_of(mask, P, levels))
    buf = np.empty_like(got)
    assert table.apply(P, out=buf, dtype=dtype) is buf


def test_stencil_tables_compose_and_validate() -> None:
    a = subdiv.refinement_table("chaikin", 5, 1)
    b = subdiv.refinement_table("chaikin", 10, 1)
    P = np.random.default_rng(5).normal(size=(5, 3))
    np.testing.assert_allclose((b @ a).apply(P), subdiv.refine("chaikin", P, 2), atol=1e-14)
    assert StencilTable.from_matrix((b @ a).to_matrix()).nnz == (b @ a).nnz
    with pytest.raises(InvalidPointsError, match="compose"):
        _ = a @ a
    with pytest.raises(InvalidPointsError, match="takes 5"):
        a.apply(np.zeros((6, 2)))
    with pytest.raises(InvalidPointsError, match="indices"):
        StencilTable([0, 1], [7], [1.0], 3)
    with pytest.raises(InvalidPointsError, match="finite"):
        StencilTable([0, 1], [0], [np.inf], 3)
    with pytest.raises(OutputBufferError):
        a.apply(P, out=np.empty((10, 2)))
    with pytest.raises(InvalidArgumentError):
        a.apply(P, threads=0)


def test_limit_table_projects_refined_points() -> None:
    pytest.importorskip("subdiv.analysis.limit")
    from subdiv.analysis.limit import project_to_limit

    P = np.random.default_rng(6).normal(size=(7, 2))
    table = subdiv.limit_table("b-spline", 7, levels=2)
    refined = subdiv.refine("b-spline", P, 2)
    np.testing.assert_allclose(table.apply(P), project_to_limit("b-spline", refined, 2),
                               atol=1e-13)


# benchmark smoke run --------------------------------------------------------------------

def test_benchmark_smoke() -> None:
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "refine.py"), "--smoke"],
                          capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    assert "ratio" in proc.stdout


def test_quick_benchmark_smoke() -> None:
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "refine_quick.py"),
                           "--smoke"], capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    lines = [ln for ln in proc.stdout.splitlines() if "fresh" in ln]
    assert len(lines) == 8, proc.stdout  # 2 topologies x 2 dimensions x single/batch
