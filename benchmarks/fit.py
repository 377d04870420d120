"""Timing of subdiv.fit against refine and scipy, with the ratios and the targets of issue 14.

Cases (10^6 data points; ``--smoke``: 10^4, in seconds):

1. closed interpolation (cubic B-spline; recursive filters at this size) vs one
   ``subdiv.refine`` level of the same polygon, and vs scipy's periodic interpolating spline
   (``make_interp_spline``); target: interpolation within 5x of the refine level; the time
   of a bare FFT and inverse of the data is printed as the floor of an FFT solve;
2. least squares of a noisy helix, 10^6 points to 10^4 control points (open, smoothing on
   second differences) vs ``scipy.interpolate.splprep`` with the same number of fixed
   uniform knots (``task=-1``, no smoothing: scipy's own least-squares spline); target < 5 s;
   also the RMS error against the true helix before and after the fit.

Each time is the best of 3 warm runs (1 with ``--smoke``).

Run: ``.venv/bin/python benchmarks/fit.py`` (``--smoke`` for CI)
"""

from __future__ import annotations

import os
import sys

import numpy as np
import scipy.fft
import scipy.interpolate as si
from _timing import best_time

import subdiv
from subdiv.fit import evaluate, interpolate, least_squares, limit_basis


def _rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.sum((a - b) ** 2, axis=1))))


def main(argv: list[str] | None = None) -> int:
    smoke = "--smoke" in (sys.argv[1:] if argv is None else argv)
    n = 10_000 if smoke else 1_000_000
    m = n // 100
    repeat = 1 if smoke else 3
    cubic = subdiv.scheme("b-spline", degree=3)
    limit_basis(cubic)  # one-off sampling of the basis (cached), not part of the timings
    interpolate(cubic, np.eye(8, 2))  # and the memoised stencil and symbol minimum
    rng = np.random.default_rng(0)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"# {n:,} data points, best of {repeat}; cubic B-spline; {os.cpu_count()} cores, "
          f"load average {load:.1f} at the start")

    # 1. closed interpolation
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    closed_data = np.c_[np.cos(t) + 0.2 * np.cos(7 * t), np.sin(t), 0.1 * np.sin(3 * t)]
    t_interp = best_time(lambda: interpolate(cubic, closed_data), repeat)
    method = interpolate(cubic, closed_data).method
    t_refine = best_time(lambda: subdiv.refine(cubic, closed_data, levels=1), repeat)
    knots = np.arange(n + 1, dtype=float)
    ring = np.vstack([closed_data, closed_data[:1]])
    t_scipy_interp = best_time(
        lambda: si.make_interp_spline(knots, ring, k=3, bc_type="periodic"), repeat)
    rows = np.ascontiguousarray(closed_data.T)
    t_fft = best_time(lambda: scipy.fft.irfft(scipy.fft.rfft(rows, axis=1, workers=-1), n=n,
                                              axis=1, workers=-1), repeat)
    ratio = t_interp / t_refine
    print(f"closed interpolation      {t_interp * 1e3:9.1f} ms   (method {method})")
    print(f"  one refine level        {t_refine * 1e3:9.1f} ms   interpolation/refine "
          f"{ratio:5.2f}x (target <= 5x: {'met' if ratio <= 5 else 'NOT met'})")
    print(f"  an FFT + inverse alone  {t_fft * 1e3:9.1f} ms   (the floor of an FFT solve: "
          f"{t_fft / t_refine:.1f}x the refine level)")
    print(f"  scipy periodic spline   {t_scipy_interp * 1e3:9.1f} ms   scipy/ours "
          f"{t_scipy_interp / t_interp:5.2f}x")

    # 2. least squares of a noisy helix
    s = np.linspace(0, 20 * np.pi, n)
    helix = np.c_[np.cos(s), np.sin(s), s / (20 * np.pi)]
    noisy = helix + 0.01 * rng.standard_normal(helix.shape)
    fit_box: list = []

    def ours() -> None:
        fit_box[:] = [least_squares(cubic, noisy, m, smoothing=1e-2, closed=False)]

    t_lsq = best_time(ours, repeat)
    fit = fit_box[0]
    curve = evaluate(cubic, fit.control, fit.parameters, closed=False)
    before, after = _rms(noisy, helix), _rms(curve, helix)
    u = np.linspace(0.0, 1.0, n)
    interior = np.linspace(0.0, 1.0, m - 2)[1:-1]  # m - 4 interior knots: m coefficients
    scipy_knots = np.r_[[0.0] * 4, interior, [1.0] * 4]
    box: list = []

    def theirs() -> None:
        box[:] = [si.splprep(noisy.T, u=u, t=scipy_knots, task=-1, k=3, quiet=True)]

    t_splprep = best_time(theirs, repeat)
    (tck, _), _, _, _ = box[0] if len(box[0]) == 4 else (box[0], None, None, None)
    scipy_curve = np.array(si.splev(u, tck)).T
    print(f"least squares {n:,} -> {m:,}  {t_lsq:7.3f} s  (target < 5 s: "
          f"{'met' if t_lsq < 5 else 'NOT met'}); condition {fit.condition:.3g}")
    print(f"  helix RMS error {before:.4g} -> {after:.4g}  ({before / after:.1f}x lower)")
    print(f"  scipy splprep (fixed knots, task=-1) {t_splprep:7.3f} s   splprep/ours "
          f"{t_splprep / t_lsq:5.2f}x; its RMS error {_rms(scipy_curve, helix):.4g}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
