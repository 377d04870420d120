"""Fuzz target for the compiled kernel ``subdiv._kernel`` (crash hunt and differential test).

Each input (a byte string) drives two checks:

* **differential**: a random small mask, polygon (or batch), level count, boundary mode and
  dtype go through :func:`subdiv.refine` on the Rust kernel and on the numpy reference
  backend (``subdiv.refinement.numpy_backend``); both must refuse with the same
  :class:`~subdiv.core.errors.SubdivError` subclass, or agree to a relative 1e-9 (float64) or 1e-4
  (float32) of the values' scale;
* **crash hunt**: the private entry points (``refine_closed``, ``refine_open``,
  ``refine_into``, ``apply_stencils``, ``workspace_bytes``) get random arguments, extreme
  integers included; any ordinary exception is fine, but an abort, a ``BaseException`` that
  is not an ``Exception`` (pyo3's ``PanicException``) or a Python-level crash is a finding.

Run with atheris (``pip install atheris``), for N seconds::

    python fuzz/fuzz_kernel.py -max_total_time=20 -seed=1

or without atheris, driven by hypothesis (``--hypothesis`` examples; without atheris
installed, the first form also runs under hypothesis for the given time)::

    python fuzz/fuzz_kernel.py --hypothesis 2000

A crash input is written to ``fuzz/corpus/kernel/crash-<sha1>``; every file there is
replayed by ``tests/reliability/test_kernel.py`` (the command line and both modes:
``fuzz/_harness.py``).
"""

from __future__ import annotations

import sys
import warnings
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
import numpy as np
from _harness import instrumented, main  # the shared harness

CORPUS = Path(__file__).resolve().parent / "corpus" / "kernel"

# Coverage of subdiv's Python layer (its public API imports lazily: name the modules).
with instrumented(__name__ == "__main__", ["subdiv"]):
    import subdiv.core.mask
    import subdiv.refinement.numpy_backend
    import subdiv.refinement.plan
    import subdiv.refinement.refine
    import subdiv.refinement.stencil
import subdiv  # noqa: E402
from subdiv import _kernel  # noqa: E402
from subdiv.core.errors import SubdivError, SubdivWarning  # noqa: E402

EXTREME_INTS = [0, 1, -1, 2, 3, 7, 2**31, 2**31 - 1, -(2**31), 2**62, 2**63 - 1, -(2**63),
                2**16, 2**16 + 1, 2**20 + 1]


class Draw:
    """Values drawn from a byte string (zeros once it is used up), the same way for atheris
    and hypothesis."""

    def __init__(self, data: bytes) -> None:
        self.data = data
        self.pos = 0

    def byte(self) -> int:
        b = self.data[self.pos] if self.pos < len(self.data) else 0
        self.pos += 1
        return b

    def int(self, lo: int, hi: int) -> int:
        """An integer in lo..hi (inclusive)."""
        span = hi - lo + 1
        value = 0
        for _ in range((span.bit_length() + 7) // 8 + 1):
            value = value * 256 + self.byte()
        return lo + value % span

    def choice(self, options: list):
        return options[self.int(0, len(options) - 1)]

    def any_int(self) -> int:
        return self.choice(EXTREME_INTS) if self.byte() < 96 else self.int(-40, 40)

    def floats(self, size: int, scale: float = 1.0) -> np.ndarray:
        return np.array([(self.int(0, 2000) - 1000) / 500.0 * scale for _ in range(size)])


def differential(draw: Draw) -> None:
    arity = draw.int(2, 4)
    length = draw.int(1, 9)
    coeffs = [draw.int(-8, 16) for _ in range(length)]
    if not any(coeffs):
        coeffs[0] = 1
    scale = draw.choice([1, 1, 1, 2**40, 2**300])
    mask = subdiv.Mask([f"{c}/{8 * scale}" if scale > 2**40 else c / 8 for c in coeffs],
                       start=draw.int(-6, 2), arity=arity)
    batch = draw.int(0, 2)
    n, d = draw.int(1, 12), draw.int(1, 4)
    points = draw.floats((batch or 1) * n * d, scale=draw.choice([1.0, 1.0, 1e300]))
    points = points.reshape((batch, n, d) if batch else (n, d))
    levels = draw.int(0, 3)
    closed = draw.byte() < 128
    boundary = draw.choice(["reflect", "linear", "interior"])
    dtype = draw.choice([np.float64, np.float32])
    threads = draw.choice([None, 1, 2, 3])
    results = []
    for backend in ("rust", "numpy"):
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", SubdivWarning)
                results.append(subdiv.refine(mask, points, levels, closed, boundary,
                                             backend=backend, dtype=dtype, threads=threads))
        except SubdivError as err:
            results.append(type(err))
    rust, ref = results
    if isinstance(rust, type) or isinstance(ref, type):
        assert rust is ref, f"rust gave {rust!r}, numpy gave {ref!r}"
        return
    assert rust.shape == ref.shape and rust.dtype == ref.dtype
    big = max(1.0, float(np.abs(ref.astype(np.float64)).max()))
    tol = 1e-9 if dtype == np.float64 else 1e-4
    assert np.allclose(rust, ref, rtol=0, atol=tol * big), "rust and numpy differ"


def array(draw: Draw, ndim: int, integer: bool = False) -> np.ndarray:
    shape = tuple(draw.choice([0, 1, 2, 3, 5, 9]) for _ in range(ndim))
    size = int(np.prod(shape))
    if integer:
        return np.array([draw.any_int() for _ in range(size)], dtype=np.int64).reshape(shape)
    kind = draw.choice([np.float64, np.float64, np.float32])
    values = draw.floats(size, scale=draw.choice([1.0, 1e300, 1e38]))
    if size and draw.byte() < 16:
        values[0] = draw.choice([np.nan, np.inf, -np.inf])
    with np.errstate(over="ignore"):
        return values.astype(kind).reshape(shape)


def crash_hunt(draw: Draw) -> None:
    which = draw.int(0, 4)
    coeffs = array(draw, 1).astype(np.float64)
    start, arity, levels = draw.any_int(), draw.any_int(), draw.int(-1, 4)
    plan = np.array([[draw.any_int() for _ in range(5)] for _ in range(draw.int(0, 3))],
                    dtype=np.int64).reshape(-1, 5)
    mode = draw.int(-1, 3)
    threads = draw.choice([0, 1, 2, 3, 4096])
    try:
        if which == 0:
            _kernel.refine_closed(array(draw, 2).astype(np.float64), coeffs, start, arity,
                                  levels)
        elif which == 1:
            _kernel.refine_open(array(draw, 2).astype(np.float64), coeffs, start, arity, plan,
                                mode)
        elif which == 2:
            points = array(draw, 3)
            out = np.zeros((points.shape[0], draw.int(0, 40), points.shape[-1]) if points.ndim
                           else (1, 1, 1), dtype=points.dtype)
            _kernel.refine_into(points, out, coeffs, start, arity, levels, plan, mode,
                                draw.byte() < 128, threads, draw.choice([None, 0, 10**6]))
        elif which == 3:
            points = array(draw, 3)
            out = np.zeros((points.shape[0], draw.int(0, 6), points.shape[-1]),
                           dtype=points.dtype)
            _kernel.apply_stencils(array(draw, 1, True), array(draw, 1, True), coeffs, points,
                                   out, threads)
        else:
            _kernel.workspace_bytes(draw.int(0, 9), draw.int(0, 9), draw.int(0, 3), coeffs,
                                    start, arity, levels, plan, mode, draw.byte() < 128,
                                    threads, draw.choice([4, 8, 2]))
    except Exception:  # refusals are fine; a BaseException or an abort is not
        pass


def one_input(data: bytes) -> None:
    """The fuzz target: one differential case and one crash-hunt call per input."""
    draw = Draw(data)
    if draw.byte() < 128:
        differential(draw)
    else:
        crash_hunt(draw)


check_one = one_input  # the name every target's check has (fuzz/_harness.py)


def inputs() -> Any:
    """Hypothesis inputs: random byte strings, read by :class:`Draw`."""
    from hypothesis import strategies as st

    return st.binary(min_size=0, max_size=200)


if __name__ == "__main__":
    warnings.simplefilter("ignore")  # overflow casts of hostile values are expected
    raise SystemExit(main(sys.argv, check_one, inputs, CORPUS))
