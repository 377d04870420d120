"""Refinement throughput: the fused kernel against numpy, scipy and the memory bandwidth.

For each case (2-D and 3-D, closed and open, one long curve or a batch of 10^4 small curves,
10^4 .. 10^8 output points) it times, on the same inputs:

* ``ours-1t-out`` / ``ours-out``: :func:`subdiv.refine` with ``out=`` (1 thread / all cores);
* ``ours-1t`` / ``ours``: the same allocating a fresh array (first touch costs page faults);
* ``numpy``: the reference backend (plain numpy slicing, one level at a time);
* ``upfirdn``: ``scipy.signal.upfirdn`` once per level (periodic padding, then trimming);
* ``sparse``: ``S @ P`` with the k-level scipy sparse matrix (built outside the timing);
* ``copy``: ``np.copyto`` of an output-sized array into a preallocated one, the memory
  write bandwidth;
* ``fill``: a fresh output-sized array filled with a constant by all cores (one numpy
  ``fill`` per thread, which releases the GIL). No arithmetic, just the page faults and one
  write pass: the floor for *any* code that returns a fresh array.

Throughput is output points per second, the best of ``--repeat`` warm runs (one untimed run
first). Baselines run up to ``--baseline-max`` output points (they take seconds per run
beyond). Ratios printed: ours-out / copy, ours / numpy, ours / sparse, and batch / single
(``ours``, same total output); and ``fill / sparse``, the *ceiling* of ours / sparse: no
fresh-array method beats ``fill``, so where the ceiling is below a target, the target is out
of reach on the machine, and ``ours / fill`` says how near the floor the kernel gets.

Run: ``.venv/bin/python benchmarks/refine.py`` (a few minutes); ``--smoke`` for a quick run.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import scipy.signal
from _timing import best_time

import subdiv
from subdiv.core.convert import as_mask

BIG = 1 << 62  # memory_limit: the benchmark sizes its own runs



def call_overhead(scheme: subdiv.Scheme, calls: int) -> float:
    """Microseconds per :func:`subdiv.refine` call on a small polygon (the interactive case,
    where the Python side of a call costs more than the kernel)."""
    P = np.random.default_rng(1).normal(size=(40, 2))
    buf = subdiv.refine(scheme, P, 3)

    def loop() -> None:
        for _ in range(calls):
            subdiv.refine(scheme, P, 3, out=buf)

    return best_time(loop, 5, warm=True) / calls * 1e6


_FILL_POOL: dict[int, ThreadPoolExecutor] = {}


def fresh_fill(shape: tuple[int, ...], dtype: np.dtype, threads: int) -> np.ndarray:
    """A new array of ``shape`` filled with ones by ``threads`` threads, one slice each."""
    pool = _FILL_POOL.setdefault(threads, ThreadPoolExecutor(threads))
    a = np.empty(shape, dtype)
    flat = a.reshape(-1)
    bounds = np.linspace(0, flat.size, threads + 1).astype(np.int64)
    list(pool.map(lambda i: flat[bounds[i]:bounds[i + 1]].fill(1.0), range(threads)))
    return a


def upfirdn_refine(coeffs: np.ndarray, start: int, m: int, P: np.ndarray, levels: int,
                   closed: bool) -> np.ndarray:
    """Periodic (or zero-padded) refinement with one ``upfirdn`` call per level."""
    stop = start + len(coeffs) - 1
    left = max(0, math.ceil(stop / m))  # coarse points needed before index 0
    right = max(0, math.ceil(-start / m)) + 1
    cur = P
    for _ in range(levels):
        n = cur.shape[0]
        mode = "wrap" if closed else "edge"
        ext = np.pad(cur, ((left, right), (0, 0)), mode=mode)
        full = scipy.signal.upfirdn(coeffs, ext, up=m, axis=0)
        # full[t] = sum_j c[t - m j'] ext[j'], fine index i = t + start - m * left
        off = m * left - start
        cur = full[off: off + m * n]
    return cur


def case_inputs(total: int, d: int, batch: int, closed: bool, rng: np.random.Generator):
    """Control points and level count giving about ``total`` output points."""
    per_curve = max(total // batch, 8)
    levels = max(1, min(10, int(math.log2(per_curve / 16))))
    n = max(8, round(per_curve / 2**levels))
    shape = (n, d) if batch == 1 else (batch, n, d)
    return rng.normal(size=shape), levels


def run_case(name: str, scheme: subdiv.Scheme, total: int, d: int, batch: int, closed: bool,
             args: argparse.Namespace, rng: np.random.Generator) -> dict[str, float]:
    P, levels = case_inputs(total, d, batch, closed, rng)
    kw = {"closed": closed, "boundary": "reflect", "memory_limit": BIG}
    out = subdiv.refine(scheme, P, levels, **kw)
    pts = out.shape[-2] * (batch if batch > 1 else 1)
    res: dict[str, float] = {"points": pts, "levels": levels, "n": P.shape[-2]}
    buf = np.empty_like(out)

    def timed(label: str, fn: Callable[[], object]) -> None:
        res[label] = pts / best_time(fn, args.repeat, warm=True)

    timed("ours-1t-out", lambda: subdiv.refine(scheme, P, levels, out=buf, threads=1, **kw))
    timed("ours-out", lambda: subdiv.refine(scheme, P, levels, out=buf, **kw))
    timed("ours-1t", lambda: subdiv.refine(scheme, P, levels, threads=1, **kw))
    timed("ours", lambda: subdiv.refine(scheme, P, levels, **kw))
    src = np.ones_like(out)
    timed("copy", lambda: np.copyto(buf, src))
    src = None  # free it before the baselines
    timed("fill", lambda: fresh_fill(out.shape, out.dtype, args.threads))
    if pts <= 1.05 * args.baseline_max:  # sizes are approximate
        timed("numpy", lambda: subdiv.refine(scheme, P, levels, backend="numpy", **kw))
        mask = as_mask(scheme)
        coeffs = mask.to_numpy()
        flat = np.ascontiguousarray(P.transpose(1, 0, 2).reshape(P.shape[-2], -1)
                                    if batch > 1 else P)
        timed("upfirdn", lambda: upfirdn_refine(coeffs, mask.start, mask.arity, flat, levels,
                                                closed))
        S = subdiv.subdivision_matrix(scheme, P.shape[-2], closed=closed, levels=levels,
                                      boundary="reflect", memory_limit=BIG)
        timed("sparse", lambda: S @ flat)
    return res


COLUMNS = ["ours-1t-out", "ours-out", "ours-1t", "ours", "copy", "fill", "numpy", "upfirdn",
           "sparse"]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--smoke", action="store_true", help="tiny sizes, one repeat (for CI)")
    ap.add_argument("--sizes", type=str, default="1e4,1e5,1e6,1e7,1e8",
                    help="total output points, comma separated")
    ap.add_argument("--repeat", type=int, default=5, help="timed warm runs (best is kept)")
    ap.add_argument("--baseline-max", type=float, default=1e7,
                    help="largest output for the numpy/scipy baselines")
    ap.add_argument("--batch", type=int, default=10_000, help="curves in the batch cases")
    ap.add_argument("--scheme", default="four-point", help="catalogue name (w=1/16 if needed)")
    args = ap.parse_args(argv)
    if args.smoke:
        args.sizes, args.repeat, args.batch = "2e4", 1, 100
    sizes = [int(float(s)) for s in args.sizes.split(",")]
    scheme = subdiv.scheme(args.scheme, **({"w": "1/16"} if args.scheme == "four-point" else {}))
    threads = subdiv._kernel.default_threads() if subdiv.rust_available() else 1
    args.threads = threads
    print(f"# subdiv refine benchmark: scheme {args.scheme}, {os.cpu_count()} cpus, "
          f"{threads} kernel threads, best of {args.repeat} warm runs, Mpts/s (output points)")
    print(f"# python {sys.version.split()[0]}, numpy {np.__version__}")
    rng = np.random.default_rng(0)
    print(f"# call overhead: {call_overhead(scheme, 200 if args.smoke else 2000):.1f} us per "
          "refine of a 40-point closed 2-D polygon, 3 levels, out= (best of 5 loops)")
    header = f"{'case':<26}{'points':>11}" + "".join(f"{c:>12}" for c in COLUMNS)
    print(header)
    results = {}
    for d in (2, 3):
        for closed in (True, False):
            for batch in (1, args.batch):
                for total in sizes:
                    if batch > 1 and total < 100 * batch:
                        continue  # curves of < 100 points are not a batch case
                    topo = "closed" if closed else "open"
                    label = f"{d}d {topo} " + ("single" if batch == 1 else f"batch{batch}")
                    r = run_case(label, scheme, total, d, batch, closed, args, rng)
                    results[(d, closed, batch, total)] = r
                    cells = "".join(f"{r[c] / 1e6:>12.1f}" if c in r else f"{'-':>12}"
                                    for c in COLUMNS)
                    print(f"{label:<26}{int(r['points']):>11}{cells}", flush=True)
    print("\n# ratios (targets: out/copy >= 0.5, ours/numpy >= 10, ours/sparse >= 3, "
          "batch/single >= 0.5; ceiling = fill/sparse, the best ours/sparse any fresh-array "
          "code can reach here)")
    names = ["out/copy", "ours/numpy", "ours/sparse", "ceiling", "ours/fill", "batch/single"]
    print(f"{'case':<26}{'points':>11}" + "".join(f"{c:>13}" for c in names))
    for (d, closed, batch, total), r in results.items():
        single = results.get((d, closed, 1, total))
        cells = [r["ours-out"] / r["copy"],
                 r["ours"] / r["numpy"] if "numpy" in r else None,
                 r["ours"] / r["sparse"] if "sparse" in r else None,
                 r["fill"] / r["sparse"] if "sparse" in r else None,
                 r["ours"] / r["fill"],
                 r["ours"] / single["ours"] if batch > 1 and single else None]
        text = "".join(f"{c:>13.2f}" if c is not None else f"{'-':>13}" for c in cells)
        topo = "closed" if closed else "open"
        label = f"{d}d {topo} " + ("single" if batch == 1 else f"batch{batch}")
        print(f"{label:<26}{int(r['points']):>11}{text}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
