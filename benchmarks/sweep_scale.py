"""Benchmark: sweep throughput (points/s) on 1 and 2 local workers and on a Dask
LocalCluster with 2 workers, for the Wang-Li five-point scheme over t.

Run with ``.venv/bin/python benchmarks/sweep_scale.py [--points N] [--smoke]``.
Every run must give the same alpha bounds (checked; the largest difference is printed).
Per-task traffic: one chunk of at most 16 points carries the pickled mask and budget
(printed below) plus the exact parameter values; results are five numbers a point.
"""

from __future__ import annotations

import argparse
import pickle
import time

import numpy as np

from subdiv.analysis.regularity import DEFAULT_SWEEP_BUDGET, SweepRun, exact_grid, regularity_sweep
from subdiv.core.catalog import scheme


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--points", type=int, default=141)
    parser.add_argument("--smoke", action="store_true", help="12 points")
    args = parser.parse_args(argv)
    points = 12 if args.smoke else args.points
    grid = exact_grid("-1", "2.5", points)
    family = scheme("wang-li-2018").mask
    payload = len(pickle.dumps((family, DEFAULT_SWEEP_BUDGET)))
    print(f"wang-li-2018 over t in [-1, 2.5], {points} points; per task: "
          f"{payload} bytes of mask and budget + the values")
    rows = []
    runs: list[tuple[str, SweepRun]] = [("local, 1 worker", SweepRun(workers=1)),
                                        ("local, 2 workers", SweepRun(workers=2))]
    try:
        import distributed
    except ImportError:
        distributed = None
    results = []
    for label, run in runs:
        start = time.perf_counter()
        results.append(regularity_sweep("wang-li-2018", "t", grid, run=run))
        rows.append((label, time.perf_counter() - start))
    if distributed is not None:
        with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                      dashboard_address=None, host="127.0.0.1") as cluster:
            start = time.perf_counter()
            results.append(regularity_sweep(
                "wang-li-2018", "t", grid, run=SweepRun(scheduler=cluster.scheduler_address)))
            rows.append(("Dask LocalCluster, 2 workers", time.perf_counter() - start))
    else:
        print("(distributed is not installed: pip install 'subdiv[dask]' for the Dask row)")
    base = rows[0][1]
    print()
    print("| run | seconds | points/s | vs 1 worker |")
    print("|---|---|---|---|")
    for label, seconds in rows:
        print(f"| {label} | {seconds:.2f} | {points / seconds:.1f} | {base / seconds:.2f}x |")
    diff = max(float(np.nanmax(np.abs(r.lower - results[0].lower))) for r in results)
    print(f"\nlargest difference of the alpha bounds between runs: {diff:.1e}")


if __name__ == "__main__":
    main()
