"""Non-stationary refinement against stationary refinement of the same size (issue 25).

A closed polygon of n points on a circle, refined to about 16M points (2-D) by:

* ``stationary``: the four-point scheme w = 1/16 (one mask for every level);
* ``conic``: the conic four-point scheme with theta = 2 pi / n (a mask per level, the
  ``(levels, taps)`` table through ``_kernel.refine_levels_into``); also the exponential
  B-spline of order 4 against the cubic B-spline;

both into a preallocated ``out=`` and allocating, best of ``--repeat`` warm runs. The ratio
conic / stationary is the figure the issue asks for (target <= 1.5). The level table is
computed once per scheme and cached (``LevelScheme.level_floats``): the first call pays it.

Run: ``.venv/bin/python benchmarks/nonstationary.py`` (``--smoke`` for a small size).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
from _timing import best_time

import subdiv


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="a small size, one run")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--threads", type=int, default=None)
    args = parser.parse_args(argv)
    n, levels = (64, 8) if args.smoke else (1024, 14)  # 1024 * 2^14 = 16,777,216 points
    repeat = 1 if args.smoke else args.repeat
    t = 2 * np.pi * np.arange(n) / n
    pts = np.stack([np.cos(t), np.sin(t)], axis=1)
    pairs = [("four-point", subdiv.scheme("four-point", w="1/16"),
              subdiv.scheme("conic-four-point", theta=f"2*pi/{n}")),
             ("cubic", subdiv.scheme("b-spline", degree=3),
              subdiv.scheme("exp-b-spline-4", theta=f"2*pi/{n}"))]
    size = n * 2**levels
    print(f"closed, n = {n}, {levels} levels -> {size:,} points x 2; best of {repeat}")
    worst = 0.0
    for label, stationary, conic in pairs:
        out = np.empty((size, 2))
        times = {}
        for name, s in (("stationary", stationary), ("non-stationary", conic)):
            times[name, "out"] = best_time(lambda s=s, out=out: subdiv.refine(
                s, pts, levels=levels, out=out, threads=args.threads), repeat, warm=True)
            times[name, "fresh"] = best_time(lambda s=s: subdiv.refine(
                s, pts, levels=levels, threads=args.threads), repeat, warm=True)
        for mode in ("out", "fresh"):
            a, b = times["stationary", mode], times["non-stationary", mode]
            worst = max(worst, b / a)
            print(f"{label:10s} {mode:5s}  stationary {a * 1e3:8.1f} ms  non-stationary "
                  f"{b * 1e3:8.1f} ms  ratio {b / a:5.2f}  ({size / b / 1e6:,.0f} M points/s)")
    radius = np.hypot(*subdiv.refine(pairs[0][2], pts, levels=levels).T)
    print(f"conic four-point: max | |p| - 1 | = {np.abs(radius - 1).max():.1e}")
    print(f"worst ratio non-stationary / stationary: {worst:.2f} (target <= 1.5)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
