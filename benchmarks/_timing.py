"""The one timing helper of the benchmarks (each script imports it from its own folder)."""

from __future__ import annotations

import math
import time
from collections.abc import Callable


def best_time(func: Callable[[], object], repeat: int, warm: bool = False) -> float:
    """Best wall time of ``repeat`` calls, in seconds; ``warm`` makes one untimed call
    first (page cache, thread pool, allocator)."""
    if warm:
        func()
    best = math.inf
    for _ in range(repeat):
        start = time.perf_counter()
        func()
        best = min(best, time.perf_counter() - start)
    return best
