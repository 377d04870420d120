"""Timing of subdiv.fit against its anchors, measured in the same run (issue 26, item 2).

Cases (10^6 data points; ``--smoke``: 10^4, one round):

1. closed interpolation, for the cubic B-spline and Wang-Li t = 1/2, vs one
   ``subdiv.refine`` level of the same scheme on the same polygon (target: at most 3x);
2. open least squares of a noisy helix, 10^6 points to 10^4 control points, with
   smoothing 0 and 1e-2 (second differences), vs ``scipy.interpolate.splprep`` on the same
   data with the same number of fixed uniform knots (``task=-1``: scipy's least-squares
   spline, cubic); target: faster than splprep. The RMS distance of each fit to the data
   and to the true helix is printed, so "at the same rms" can be read off.

Runs alternate (ours, anchor, ours, anchor, ...) for ``--rounds`` rounds (default 5);
each ratio is the median of the per-round ratios, each time the best of the rounds. The
load average is printed at the start and the end (the machine may be shared).

Run: ``.venv/bin/python benchmarks/fit.py`` (``--smoke`` for CI, ``--rounds N``)
"""

from __future__ import annotations

import os
import statistics
import sys
import time
from collections.abc import Callable

import numpy as np
import scipy.interpolate as si

import subdiv
from subdiv.fit import evaluate, interpolate, least_squares, limit_basis

INTERPOLATION_TARGET = 3.0
"""Closed interpolation within this factor of one refine level (issue 26)."""


def _rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


def _load() -> str:
    return f"{os.getloadavg()[0]:.1f}" if hasattr(os, "getloadavg") else "n/a"


def alternate(ours: Callable[[], object], anchor: Callable[[], object], rounds: int
              ) -> tuple[float, float, float]:
    """(best time of ours, best time of the anchor, median of the per-round ratios)."""
    ours()
    anchor()  # warm: caches, thread pools, page faults
    mine, theirs, ratios = [], [], []
    for _ in range(rounds):
        start = time.perf_counter()
        ours()
        a = time.perf_counter() - start
        start = time.perf_counter()
        anchor()
        b = time.perf_counter() - start
        mine.append(a)
        theirs.append(b)
        ratios.append(a / b)
    return min(mine), min(theirs), statistics.median(ratios)


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    smoke = "--smoke" in args
    rounds = 1 if smoke else 5
    if "--rounds" in args:
        rounds = int(args[args.index("--rounds") + 1])
    n = 10_000 if smoke else 1_000_000
    m = n // 100
    schemes = {"cubic B-spline": subdiv.scheme("b-spline", degree=3),
               "Wang-Li t=1/2": subdiv.scheme("wang-li-2018", t="1/2")}
    for sch in schemes.values():
        limit_basis(sch)  # one-off sampling of the basis (cached), not part of the timings
        interpolate(sch, np.eye(8, 2))  # and the memoised stencil and symbol minimum
    print(f"# {n:,} data points, {rounds} alternated rounds (ratio: median of the rounds, "
          f"times: best); {os.cpu_count()} cores, load average {_load()} at the start")

    # 1. closed interpolation vs one refine level of the same scheme and polygon
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    closed_data = np.c_[np.cos(t) + 0.2 * np.cos(7 * t), np.sin(t), 0.1 * np.sin(3 * t)]
    for name, sch in schemes.items():
        fit = interpolate(sch, closed_data)
        t_ours, t_ref, ratio = alternate(
            lambda sch=sch: interpolate(sch, closed_data),
            lambda sch=sch: subdiv.refine(sch, closed_data, levels=1), rounds)
        verdict = "met" if ratio <= INTERPOLATION_TARGET else "NOT met"
        print(f"closed interpolation {name:15s} {t_ours * 1e3:8.1f} ms   (method "
              f"{fit.method}, residual {fit.residual_rms:.2g})")
        print(f"  one refine level {t_ref * 1e3:8.1f} ms   interpolation/refine {ratio:5.2f}x "
              f"(target <= {INTERPOLATION_TARGET:g}x: {verdict})")

    # 2. open least squares of a noisy helix vs splprep with the same knots
    rng = np.random.default_rng(0)
    s = np.linspace(0, 20 * np.pi, n)
    helix = np.c_[np.cos(s), np.sin(s), s / (20 * np.pi)]
    noisy = helix + 0.01 * rng.standard_normal(helix.shape)
    cubic = schemes["cubic B-spline"]
    u = np.linspace(0.0, 1.0, n)
    interior = np.linspace(0.0, 1.0, m - 2)[1:-1]  # m - 4 interior knots: m coefficients
    scipy_knots = np.r_[[0.0] * 4, interior, [1.0] * 4]
    box: list = []

    def theirs() -> None:
        box[:] = [si.splprep(noisy.T, u=u, t=scipy_knots, task=-1, k=3, quiet=True)]

    theirs()
    tck = box[0][0]
    scipy_curve = np.array(si.splev(u, tck)).T
    print(f"least squares {n:,} -> {m:,} (open, noisy helix, noise RMS "
          f"{_rms(noisy, helix):.4g}); splprep: RMS to data {_rms(scipy_curve, noisy):.6g}, "
          f"to the helix {_rms(scipy_curve, helix):.4g}")
    for smoothing in (0.0, 1e-2):
        fit = least_squares(cubic, noisy, m, smoothing=smoothing, closed=False)
        curve = evaluate(cubic, fit.control, fit.parameters, closed=False)
        t_ours, t_sp, ratio = alternate(
            lambda smoothing=smoothing: least_squares(cubic, noisy, m, smoothing=smoothing,
                                                      closed=False), theirs, rounds)
        verdict = "met" if ratio < 1 else "NOT met"
        print(f"  smoothing {smoothing:<6g} {t_ours:7.3f} s   RMS to data "
              f"{fit.residual_rms:.6g}, to the helix {_rms(curve, helix):.4g}; condition "
              f"{fit.condition:.3g}")
        print(f"    splprep {t_sp:7.3f} s   ours/splprep {ratio:5.2f}x, splprep/ours "
              f"{1 / ratio:5.2f}x (target: faster than splprep: {verdict})")
    print(f"# load average {_load()} at the end")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
