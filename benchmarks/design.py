"""Benchmark: a family's smoothest member found and certified (issue 24 item 6).

Run with ``.venv/bin/python benchmarks/design.py``. Each line prints the measured time, the
target and the ratio to an anchor measured in the same run (one certified Hoelder exponent
of the six-point scheme at w = 3/256), so machines of different speed compare:

* one parameter: the six-point family (Weissman), whose optimum is an interior point of
  the cubic-generation stratum (a real grid + refinement + certificate), target < 10 s;
* two parameters, target < 60 s: Tan, Wang and Shi's (u, v) family in the box
  u in [-1, 1/2], v in [-1/2, 2/5], which misses its special line u + v = 1 (so the whole
  41 x 41 grid, the refinement and the certificate run), and the binary symmetric
  interpolatory family of length 11 (its two-parameter stratum is pruned by the sum-rule
  bound and its one-parameter stratum searched).
"""

from __future__ import annotations

import time

from subdiv.analysis.regularity import hoelder_regularity
from subdiv.core.catalog import scheme
from subdiv.design import family, optimise


def _timed(label: str, target: float, anchor: float, fam, **kwargs) -> None:  # type: ignore[no-untyped-def]
    start = time.perf_counter()
    result = optimise(fam, **kwargs)
    took = time.perf_counter() - start
    alpha = result.alpha_exact or (
        f"[{result.alpha_bounds[0]:.8f}, {result.alpha_bounds[1]:.8f}]"
        if result.alpha_bounds else "not certified")
    verdict = "ok" if took < target else "SLOWER THAN TARGET"
    print(f"{label}: {took:.2f} s (target < {target:g} s, {verdict}; {took / anchor:.0f} x the "
          f"anchor); optimum {result.values_text}, alpha {alpha}, certified "
          f"{result.certified}, {result.evaluations} estimates")


def main() -> None:
    hoelder_regularity(scheme("six-point", w="3/256"))  # imports and caches warm
    start = time.perf_counter()
    hoelder_regularity(scheme("six-point", w="3/256"))
    anchor = time.perf_counter() - start
    print(f"anchor: one certified alpha (six-point, w = 3/256): {anchor * 1000:.0f} ms")
    _timed("one parameter (six-point family)", 10, anchor, scheme("six-point"))
    _timed("two parameters (tan-wang-shi-2017 in a box, full grid)", 60, anchor,
           scheme("tan-wang-shi-2017"), bounds=[("-1", "1/2"), ("-1/2", "2/5")])
    _timed("two parameters (binary interpolatory, length 11)", 60, anchor,
           family(length=11, symmetric=True, interpolatory=True))


if __name__ == "__main__":
    main()
