"""Benchmark: one-parameter norm-criterion ranges against the previous implementation.

Run with ``.venv/bin/python benchmarks/ranges.py [--smoke]``. It times
``one_parameter_ranges`` on the ternary four-point family (``subdiv ranges
ternary-four-point --over mu``: C^0..C^2, L = 1..8, 1201 scan points) and on the Wang-Li
family, twice in the same run: with today's code, and with the two hot paths swapped back to
what they were before:

* the residue-class sums of the sampled L-step masks, one boolean mask per class
  (O(m^L x mask length) per batch; today: one reshape and one sum);
* the exact re-check of bracket ends in ``fractions.Fraction`` arithmetic (today: integers
  over one common denominator).

Both runs must print the same report; the benchmark checks it. ``--smoke`` uses L <= 4
(a few seconds; tests/test_benchmarks_ranges.py runs it).
"""

from __future__ import annotations

import argparse
import contextlib
import time
from collections.abc import Iterator, Sequence
from typing import Any

import numpy as np

from subdiv.analysis import ranges
from subdiv.core.catalog import scheme
from subdiv.core.convergence import _convolve_dilated


def _previous_rows(base: np.ndarray, start: int, m: int, levels: int) -> np.ndarray:
    acc = base
    for level in range(1, levels):
        step = m**level
        dil = np.zeros((base.shape[0], (base.shape[1] - 1) * step + 1))
        dil[:, ::step] = base
        size = acc.shape[1] + dil.shape[1] - 1
        nfft = 1 << (size - 1).bit_length()
        acc = np.fft.irfft(np.fft.rfft(acc, nfft) * np.fft.rfft(dil, nfft), nfft)[:, :size]
    big = m**levels
    first = start * (big - 1) // (m - 1)
    res = (first + np.arange(acc.shape[1])) % big
    sums = np.stack([np.abs(acc[:, res == r]).sum(axis=1) for r in range(big)], axis=1)
    return sums.max(axis=1)


def _previous_exact(coeffs: Sequence[Any], start: int, arity: int, levels: int) -> Any:
    acc = list(coeffs)
    for level in range(1, levels):
        acc = _convolve_dilated(acc, coeffs, arity**level)
    big = arity**levels
    first = start * (big - 1) // (arity - 1)
    sums: list[Any] = [0] * big
    for i, c in enumerate(acc):
        sums[(first + i) % big] += abs(c)
    return max(sums)


@contextlib.contextmanager
def previous_implementation() -> Iterator[None]:
    saved = ranges._lstep_norm_rows, ranges.lstep_norm_values
    ranges._lstep_norm_rows, ranges.lstep_norm_values = _previous_rows, _previous_exact
    try:
        yield
    finally:
        ranges._lstep_norm_rows, ranges.lstep_norm_values = saved


def _timed(name: str, parameter: str, lmax: int) -> tuple[float, str]:
    start = time.perf_counter()
    report = ranges.one_parameter_ranges(scheme(name).mask, parameter, lmax=lmax)
    return time.perf_counter() - start, str(report)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="L <= 4: a few seconds")
    args = parser.parse_args()
    lmax = 4 if args.smoke else 8
    print(f"one_parameter_ranges, L = 1..{lmax}, {ranges.GRID_POINTS} scan points")
    print(f"{'family':<26}{'previous s':>12}{'today s':>10}{'ratio':>8}  same report")
    for name, parameter in (("ternary-four-point", "mu"), ("wang-li-2018", "t")):
        with previous_implementation():
            before, old = _timed(name, parameter, lmax)
        after, new = _timed(name, parameter, lmax)
        if old != new:
            raise SystemExit(f"{name}: the two implementations disagree")
        print(f"{name:<26}{before:>12.2f}{after:>10.2f}{before / after:>7.1f}x  yes")


if __name__ == "__main__":
    main()
