"""Benchmark: alpha of one five-point binary scheme, and the 351-point Wang-Li sweep, against
the previous implementation, in one run.

Run with ``.venv/bin/python benchmarks/regularity.py [--workers N] [--smoke]``.
``--smoke`` runs the same code on a 5-point sweep, serially (a few seconds; the test-suite
runs it, see tests/test_benchmarks_regularity.py).

The baseline is today's code with the two hot paths swapped back to what they were before
the sweep work: a fresh ``scipy.optimize.linprog`` for every polytope membership test
(instead of one incremental HiGHS model per polytope) and a QR of all vertices with a rank
test after each new vertex (instead of one Gram-Schmidt step), and no warm start between
neighbouring points. Both runs must give the same alpha bounds (to 1e-9) and the same
exactness flags; the benchmark checks it and prints the largest difference.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import time
from collections.abc import Iterator
from typing import Any

import numpy as np

from subdiv.analysis import jsr
from subdiv.analysis import regularity_sweep as sweep_module
from subdiv.analysis.regularity import (
    exact_grid,
    hoelder_regularity,
    regularity_ranges,
    regularity_sweep,
)
from subdiv.core.catalog import scheme


class _LinprogHull:
    """The previous membership test: one fresh linear programme per query."""

    def __init__(self, dim: int) -> None:
        self.vertices: list[np.ndarray] = []

    def add(self, vertex: np.ndarray) -> None:
        self.vertices.append(np.asarray(vertex, dtype=float))

    def norm(self, x: np.ndarray) -> float:
        from scipy.optimize import linprog

        V = np.array(self.vertices).T
        n = V.shape[1]
        res = linprog(np.ones(2 * n), A_eq=np.hstack([V, -V]), b_eq=x, bounds=(0, None),
                      method="highs")
        return float(res.fun) if res.status == 0 else float("inf")


def _cold_chunk(mask: Any, names: Any, budget: Any, points: list[Any]) -> list[Any]:
    """The previous sweep: every point starts from scratch (no warm start)."""
    return [list(sweep_module._alpha_point(mask, dict(zip(names, p, strict=True)), budget))
            for p in points]


@contextlib.contextmanager
def previous_implementation() -> Iterator[None]:
    """Swap the LP, the basis update and the warm start back to the previous code."""
    saved = (jsr._SymmetricHull, jsr._extend_basis, sweep_module._alpha_chunk)
    vertices: list[np.ndarray] = []

    class Hull(_LinprogHull):
        def __init__(self, dim: int) -> None:
            super().__init__(dim)
            vertices.clear()

        def add(self, vertex: np.ndarray) -> None:
            super().add(vertex)
            vertices.append(np.asarray(vertex, dtype=float))

    def qr_basis(basis: np.ndarray, w: np.ndarray) -> np.ndarray:
        V = np.array(vertices).T
        q, _ = np.linalg.qr(V)
        rank = int(np.linalg.matrix_rank(V, tol=1e-10))
        return q[:, :rank]

    jsr._SymmetricHull, jsr._extend_basis = Hull, qr_basis  # type: ignore[misc]
    sweep_module._alpha_chunk = _cold_chunk  # type: ignore[assignment]
    try:
        yield
    finally:
        jsr._SymmetricHull, jsr._extend_basis, sweep_module._alpha_chunk = saved


def _time(func: Any) -> tuple[float, Any]:
    start = time.perf_counter()
    out = func()
    return time.perf_counter() - start, out


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--smoke", action="store_true",
                        help="5 sweep points on 1 worker instead of 351 on all cores")
    parser.add_argument("--no-baseline", action="store_true",
                        help="time only the current code")
    args = parser.parse_args(argv)
    points = 5 if args.smoke else 351
    workers = 1 if args.smoke and args.workers is None else args.workers
    shown = workers or os.cpu_count()
    one = scheme("wang-li-2018", t="1/3")
    hoelder_regularity(scheme("wang-li-2018", t="1/4"))  # imports and first HiGHS model
    single, reg = _time(lambda: hoelder_regularity(one))
    print(f"single point: {reg}")
    print(f"single point: {single * 1000:.1f} ms")
    grid = exact_grid("-1", "2.5", points)
    total, sweep = _time(lambda: regularity_sweep("wang-li-2018", "t", grid,
                                                  workers=workers))
    exact = int(sweep.exact.sum())
    print(f"sweep: {points} points of wang-li-2018 over t in [-1, 2.5] on {shown} worker(s): "
          f"{total:.2f} s ({exact} exact, {points - exact} with bounds only)")
    with_ranges = not args.smoke  # the bisection alone takes minutes with the baseline
    if with_ranges:
        ranges_time, ranges = _time(lambda: regularity_ranges(
            "wang-li-2018", "t", ("-1", "2.5"), points, workers=workers, compare=False))
    if args.no_baseline:
        return
    with previous_implementation():
        hoelder_regularity(scheme("wang-li-2018", t="1/4"))  # warm-up, as above
        old_single, old_reg = _time(lambda: hoelder_regularity(one))
        old_total, old_sweep = _time(lambda: regularity_sweep("wang-li-2018", "t", grid,
                                                              workers=workers))
        if with_ranges:
            old_ranges_time, old_ranges = _time(lambda: regularity_ranges(
                "wang-li-2018", "t", ("-1", "2.5"), points, workers=workers,
                compare=False))
    diff = float(np.nanmax(np.abs(np.c_[sweep.lower, sweep.upper]
                                  - np.c_[old_sweep.lower, old_sweep.upper])))
    same_flags = bool(np.array_equal(sweep.exact, old_sweep.exact))
    print()
    print("| what | previous | now | speed-up | target |")
    print("|---|---|---|---|---|")
    print(f"| one alpha, wang-li t=1/3 | {old_single * 1000:.0f} ms | {single * 1000:.0f} ms | "
          f"{old_single / single:.1f}x | < 200 ms: {'met' if single < 0.2 else 'not met'} |")
    print(f"| {points}-point sweep, {shown} worker(s) | {old_total:.2f} s | {total:.2f} s | "
          f"{old_total / total:.1f}x | |")
    end_note = ""
    if with_ranges:
        ends = [(iv.lo, iv.hi) for k in ranges.intervals for iv in ranges.intervals[k]]
        old_ends = [(iv.lo, iv.hi) for k in old_ranges.intervals
                    for iv in old_ranges.intervals[k]]
        end_diff = max((abs(a - b) for e, f in zip(ends, old_ends, strict=True)
                        for pa, pb in zip(e, f, strict=True)
                        for a, b in zip(pa, pb, strict=True)),
                       default=0.0) if len(ends) == len(old_ends) else float("inf")
        met = old_ranges_time / ranges_time >= 4 and end_diff <= 1e-6
        print(f"| `regularity --over t` ({points} points + bisection) | "
              f"{old_ranges_time:.2f} s | {ranges_time:.2f} s | "
              f"{old_ranges_time / ranges_time:.1f}x | >= 4x, same C^k ends to 1e-6: "
              f"{'met' if met else 'not met'} |")
        end_note = f"; largest difference of the C^k ends: {end_diff:.2e}"
    print()
    print(f"largest difference of the alpha bounds: {diff:.2e}; same exactness flags: "
          f"{same_flags}{end_note}")
    print(f"old single point agrees: {abs(old_reg.alpha - reg.alpha) < 1e-9}")


if __name__ == "__main__":
    main()
