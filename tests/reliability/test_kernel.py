"""The compiled kernel cannot crash the process (issue 11, kernel findings of the audit).

Each test reproduces one finding; the ones that aborted or could abort the process run in a
fresh interpreter (:func:`isolated.run_isolated`), so an abort fails the test.
"""

from __future__ import annotations

import subprocess
import sys
import threading
import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import subdiv
from conftest import make_scheme
from subdiv import _kernel
from subdiv.core.errors import (
    BoundaryError,
    FloatOverflowError,
    KernelError,
    MaskError,
    MemoryBudgetError,
    OutputBufferError,
    SubdivError,
)
from subdiv.refinement.plan import GHOST_MODE_CODES, make_plan
from subdiv.refinement.refine import MAX_ARITY, MAX_TAPS, _kernel_error
from subdiv.refinement.stencil import StencilTable

from .isolated import PYTHON_DIR, run_isolated

ROOT = Path(__file__).resolve().parents[2]
FOUR = subdiv.scheme("four-point", w="1/16")


# C1: tables sized by the mask ---------------------------------------------------------------

@pytest.mark.parametrize("arity", [2**31, 2**62, 2**70])
def test_huge_arity_is_a_mask_error_not_an_abort(arity: int) -> None:
    # 2**31 aborted (SIGABRT, a 48 GiB table), 2**62 raised pyo3's PanicException
    got = run_isolated(f"""
        outcome(lambda: subdiv.refine(subdiv.Mask([1, 1], arity={arity}), np.zeros((2, 1)),
                                      levels=0))
    """)
    assert got["error"] == "MaskError" and "65536" in got["message"], got
    assert got["mib"] < 100, got


@pytest.mark.parametrize("arity", [2**31, 2**62])
def test_kernel_itself_refuses_huge_arity(arity: int) -> None:
    got = run_isolated(f"""
        outcome(lambda: _kernel.refine_into(np.zeros((1, 2, 1)), np.zeros((1, 2, 1)),
                                            np.ones(2), 0, {arity}, 0, np.zeros((0, 5), 'i8'),
                                            0, True, 0))
    """)
    assert got["error"] == "KernelError" and got["exception"], got
    assert "arity" in got["message"] and got["mib"] < 100, got


def test_caps_match_the_kernel() -> None:
    assert (MAX_ARITY, MAX_TAPS) == (_kernel.MAX_ARITY, _kernel.MAX_TAPS)
    with pytest.raises(MaskError, match="over the refinement limit"):
        subdiv.refine(subdiv.Mask([1] * (MAX_TAPS + 1)), np.zeros((2, 1)))
    # the cap itself is usable
    out = subdiv.refine(subdiv.Mask([1], arity=MAX_ARITY), np.ones((2, 1)), levels=1)
    assert out.shape == (2 * MAX_ARITY, 1) and np.all(out[::MAX_ARITY] == 1)


def test_long_mask_on_wide_data_stays_small() -> None:
    # 4000 taps on 10^5 columns: > 4 GiB before (span x d level buffers), for a 3 MiB result
    got = run_isolated("""
        mask = subdiv.Mask([1 / 2000] * 4000, start=-2000)
        P = np.random.default_rng(0).normal(size=(2, 100_000))
        out = subdiv.refine(mask, P)
        ref = subdiv.refine(mask, P[:, :7], backend="numpy")
        report(error=None, close=bool(np.allclose(out[:, :7], ref, atol=1e-12)),
               shape=list(out.shape))
    """, memory_limit_mib=3000)
    assert got["error"] is None and got["close"] and got["shape"] == [4, 100_000], got
    assert got["mib"] < 100, got


# W4: refine_into on open plans whose first row has in_first != 0 ------------------------------

def test_refine_into_open_plan_wrong_values_case() -> None:
    P, plan = np.array([[0.0], [1.0]]), np.array([[0, 0, -1, 1, 4]])
    want = _kernel.refine_open(P, np.array([1.0]), 1, 4, plan, 0)
    out = np.zeros((1, 4, 1))
    _kernel.refine_into(P[None], out, np.array([1.0]), 1, 4, 1, plan, 0, False, 0)
    assert want.ravel().tolist() == [1, 0, 0, 0]
    assert np.array_equal(out[0], want)


def test_refine_into_open_plan_panic_case() -> None:
    P, plan = np.ones((3, 2)), np.array([[0, 1, 1, 0, 8]])
    want = _kernel.refine_open(P, np.array([0.25]), -7, 4, plan, 2)
    out = np.zeros((1, 8, 2))
    _kernel.refine_into(P[None], out, np.array([0.25]), -7, 4, 1, plan, 2, False, 0)
    assert np.allclose(out[0], want)


@settings(max_examples=60, deadline=None)
@given(name=st.sampled_from(["four-point", "chaikin", "b-spline:3:3", "dubuc-deslauriers:3:3"]),
       n=st.integers(6, 30), levels=st.integers(1, 3), shift=st.integers(-50, 50),
       mode=st.sampled_from(["interior", "reflect", "linear"]))
def test_refine_into_matches_refine_open_on_shifted_plans(name, n, levels, shift, mode) -> None:
    mask = make_scheme(name).mask
    try:
        plan = make_plan(mask, n, levels, closed=False, boundary=mode)
    except BoundaryError:
        assume(False)
    rows = plan.as_array().copy()
    # Shifting the input's global indices by s shifts level k's by s m^k: an equally valid
    # plan, which the per-level reference handles.
    for k in range(len(rows)):
        rows[k, 2] += shift * mask.arity**k
        rows[k, 3] += shift * mask.arity ** (k + 1)
    P = np.random.default_rng(n).normal(size=(n, 2))
    code = GHOST_MODE_CODES[mode]
    want = _kernel.refine_open(P, mask.to_numpy(), mask.start, mask.arity, rows, code)
    out = np.empty((1, *want.shape))
    _kernel.refine_into(P[None], out, mask.to_numpy(), mask.start, mask.arity, levels, rows,
                        code, False, 1)
    assert np.allclose(out[0], want, atol=1e-12)


# W2 / E2: floats out of range ---------------------------------------------------------------

@pytest.mark.parametrize("backend", ["rust", "numpy"])
def test_float32_coefficient_overflow_is_refused(backend: str) -> None:
    # returned NaN rows: 1e39 overflows float32 inside the kernel
    mask = subdiv.Mask([1e39, 1.0, -1e39], start=-1)
    with pytest.raises(FloatOverflowError, match="float32"):
        subdiv.refine(mask, np.eye(4, 2), dtype=np.float32, backend=backend)


OVERFLOWS = {  # finite masks and points whose refinement overflows the dtype
    np.float64: (subdiv.Mask([1e256, 1e256]), 1e100, 3),
    np.float32: (subdiv.Mask([1e20, 1e20]), 1e10, 2),
}


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
@pytest.mark.parametrize("backend", ["rust", "numpy"])
@pytest.mark.parametrize("closed", [True, False])
def test_overflowing_result_is_refused_in_every_dtype(dtype, backend, closed) -> None:
    mask, size, levels = OVERFLOWS[dtype]
    P = np.full((6, 2), size)
    with pytest.raises(FloatOverflowError, match="overflow"):
        subdiv.refine(mask, P, levels, closed=closed, boundary="interior", backend=backend,
                      dtype=dtype)
    # out= is refused the same way
    n_out = make_plan(mask, 6, levels, closed, "interior").output_size
    with pytest.raises(FloatOverflowError, match="overflow"):
        subdiv.refine(mask, P, levels, closed=closed, boundary="interior", backend=backend,
                      dtype=dtype, out=np.empty((n_out, 2), dtype=dtype))


def test_in_range_result_is_not_refused() -> None:
    # a growing mask whose result stays finite passes (the check is exact, not a bound)
    out = subdiv.refine(subdiv.Mask([1e20, 1e20]), np.full((4, 1), 1e10), 2, dtype=np.float64)
    assert np.all(out == 1e50)


def test_coefficient_beyond_float64_is_a_subdiv_error() -> None:
    # was ValueError: coeffs must be finite (coeffs[0] = inf); the mask itself may refuse
    # it first (MaskError), else the refinement does (FloatOverflowError)
    for backend in ("rust", "numpy"):
        with pytest.raises((MaskError, FloatOverflowError)):
            subdiv.refine(subdiv.Scheme.from_mask("[(10^64)^5, 1, 1]"), np.eye(4, 2),
                          backend=backend)
    with pytest.raises(_kernel.FloatRangeError, match="finite"):
        _kernel.refine_closed(np.eye(4, 2), np.array([np.inf, 1.0]), 0, 2, 1)
    assert isinstance(_kernel_error(_kernel.FloatRangeError("x")), FloatOverflowError)


def test_stencil_table_overflow_is_refused() -> None:
    table = StencilTable.from_local([0, 1], [1e200, 1e200], 3)
    with pytest.raises(FloatOverflowError):
        table.apply(np.full((3, 1), 1e200))


# E8 / E9: out= corners ---------------------------------------------------------------------

@pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")
def test_out_may_be_a_matrix() -> None:
    # raised TypeError from the kernel
    P = np.random.default_rng(1).normal(size=(4, 2))
    buf = np.matrix(np.zeros((8, 2)))
    got = subdiv.refine("chaikin", P, out=buf)
    assert got is buf and np.allclose(np.asarray(buf), subdiv.refine("chaikin", P))


def test_out_shared_by_concurrent_calls_is_not_called_aliasing() -> None:
    # two calls writing one out= were told "out ... aliases points: already borrowed"
    P = np.random.default_rng(2).normal(size=(2000, 2))
    buf = np.empty((2000 * 2**9, 2))
    errors: list[Exception] = []

    def write() -> None:
        for _ in range(6):
            try:
                subdiv.refine(FOUR, P, 9, out=buf, threads=1)
            except SubdivError as err:
                errors.append(err)

    workers = [threading.Thread(target=write) for _ in range(3)]
    for w in workers:
        w.start()
    for w in workers:
        w.join()
    assert errors, "no two calls overlapped; the test did not exercise the case"
    for err in errors:
        assert isinstance(err, OutputBufferError), err
        assert "another call" in str(err) and "aliases" not in str(err), err
    assert np.allclose(buf, subdiv.refine(FOUR, P, 9))


# E1: integers beyond 64 bits ----------------------------------------------------------------

@pytest.mark.parametrize(("kwargs", "closed"), [
    ({"start": 2**70}, True), ({"start": 2**62}, False), ({"start": -(2**63)}, True),
    ({"arity": 2**70}, True), ({"arity": 2**64 + 2}, False),
])
def test_integers_beyond_int64_are_mask_errors(kwargs, closed) -> None:
    # raised OverflowError (start) or aborted (arity)
    with pytest.raises(MaskError):
        subdiv.refine(subdiv.Mask([1, 1], **kwargs), np.zeros((4, 1)), closed=closed,
                      boundary="interior")


# C1: panics -------------------------------------------------------------------------------

@pytest.mark.parametrize("inside_pool", [False, True])
def test_a_panic_is_an_ordinary_exception(inside_pool: bool) -> None:
    # a panic reached Python as pyo3_runtime.PanicException, a BaseException
    got = run_isolated(f"outcome(lambda: _kernel._panic_for_tests({inside_pool}))")
    assert got["error"] == "InternalError" and got["exception"], got
    assert "internal error" in got["message"]
    mapped = _kernel_error(_kernel.InternalError("x"))
    assert isinstance(mapped, KernelError) and isinstance(mapped, SubdivError)
    assert isinstance(_kernel_error(_kernel.BudgetError("x")), MemoryBudgetError)


# Crash hunt -------------------------------------------------------------------------------

def test_crash_hunt_fuzz_of_the_kernel_entry_points() -> None:
    # random arguments to every _kernel function (extreme integers, odd shapes, NaN), and
    # the Rust-vs-numpy differential; an abort or a BaseException fails the run
    proc = subprocess.run(
        [sys.executable, str(ROOT / "fuzz" / "fuzz_kernel.py"), "--hypothesis", "400"],
        capture_output=True, text=True, timeout=600,
        env={"PYTHONPATH": str(PYTHON_DIR), "RUST_BACKTRACE": "0", "PATH": "/usr/bin:/bin"})
    assert proc.returncode == 0, proc.stderr[-4000:]


def test_fuzz_corpus_replays() -> None:
    sys.path.insert(0, str(ROOT / "fuzz"))
    try:
        import fuzz_kernel
    finally:
        sys.path.pop(0)
    files = sorted((ROOT / "fuzz" / "corpus" / "kernel").iterdir())
    assert files
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # casts of hostile values
        for path in files:
            fuzz_kernel.one_input(path.read_bytes())


def test_kernel_limits_benchmark_smoke() -> None:
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "kernel_limits.py"),
                           "--smoke"], capture_output=True, text=True, timeout=300,
                          env={"PYTHONPATH": str(PYTHON_DIR), "PATH": "/usr/bin:/bin"})
    assert proc.returncode == 0, proc.stderr
    assert "died" not in proc.stdout and "MaskError" in proc.stdout, proc.stdout
