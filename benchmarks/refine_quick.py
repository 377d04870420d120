"""Quick A/B timing of the fused kernel (about 30 s): run it before and after a kernel change.

Eight cases, about 10^7 output points each: 2-D and 3-D, closed and open, one long curve
(8 levels) or a batch of 10^4 curves of 31 points (5 levels). Each prints the best of 7 warm
runs, in million output points per second, for ``out=`` on one thread and on all cores, and
for a fresh array. ``benchmarks/refine.py`` is the full comparison with the baselines.

Run: ``.venv/bin/python benchmarks/refine_quick.py`` (``--smoke``: 100x smaller, for CI)
"""

from __future__ import annotations

import sys

import numpy as np
from refine import BIG, best_time

import subdiv


def rate(scheme: subdiv.Scheme, P: np.ndarray, levels: int, kw: dict, repeat: int,
         threads: int | None, into: np.ndarray | None, points: int) -> float:
    """Million output points per second, best of ``repeat`` warm runs."""
    return points / best_time(lambda: subdiv.refine(scheme, P, levels, out=into,
                                                    threads=threads, **kw), repeat) / 1e6


def main(argv: list[str] | None = None) -> int:
    smoke = "--smoke" in (sys.argv[1:] if argv is None else argv)
    repeat = 1 if smoke else 7
    four = subdiv.scheme("four-point", w="1/16")
    rng = np.random.default_rng(0)
    cases = ([("single", 391, 8), ("batch", (100, 31), 5)] if smoke
             else [("single", 39063, 8), ("batch", (10_000, 31), 5)])
    print(f"# best of {repeat} warm runs, Mpts/s (output points)")
    for closed in (True, False):
        for d in (2, 3):
            for name, n, levels in cases:
                shape = (n, d) if name == "single" else (*n, d)
                P = rng.normal(size=shape)
                kw = {"closed": closed, "boundary": "reflect", "memory_limit": BIG}
                out = subdiv.refine(four, P, levels, **kw)
                buf = np.empty_like(out)
                args = (four, P, levels, kw, repeat)
                pts = out.size // d
                topo = "closed" if closed else "open"
                print(f"{topo:6} {d}d {name:6}  1t-out {rate(*args, 1, buf, pts):7.1f}  "
                      f"out {rate(*args, None, buf, pts):7.1f}  "
                      f"fresh {rate(*args, None, None, pts):7.1f}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
