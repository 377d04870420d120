"""Benchmark: alpha of one five-point binary scheme, and a 351-point Wang-Li sweep.

Run with ``.venv/bin/python benchmarks/regularity.py [--workers N] [--smoke]``.
``--smoke`` runs the same code on a 5-point sweep, serially (a few seconds; the test-suite
runs it, see tests/test_benchmarks_regularity.py).
"""

from __future__ import annotations

import argparse
import os
import time

from subdiv.analysis.regularity import exact_grid, hoelder_regularity, regularity_sweep
from subdiv.core.catalog import scheme


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--workers", type=int, default=None)
    parser.add_argument("--smoke", action="store_true",
                        help="5 sweep points on 1 worker instead of 351 on all cores")
    args = parser.parse_args(argv)
    points = 5 if args.smoke else 351
    workers = 1 if args.smoke and args.workers is None else args.workers
    one = scheme("wang-li-2018", t="1/3")
    start = time.perf_counter()
    reg = hoelder_regularity(one)
    single = time.perf_counter() - start
    print(f"single point: {reg}")
    print(f"single point: {single * 1000:.1f} ms")
    grid = exact_grid("-1", "2.5", points)
    start = time.perf_counter()
    sweep = regularity_sweep("wang-li-2018", "t", grid, workers=workers)
    total = time.perf_counter() - start
    shown = workers or os.cpu_count()
    exact = int(sweep.exact.sum())
    print(f"sweep: {points} points of wang-li-2018 over t in [-1, 2.5] on {shown} worker(s): "
          f"{total:.2f} s ({exact} exact, {points - exact} with bounds only)")


if __name__ == "__main__":
    main()
