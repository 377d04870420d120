"""benchmarks/fit.py runs (smoke mode: 10^4 points) and prints every line it promises."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "fit.py"


def test_fit_benchmark_smoke() -> None:
    out = subprocess.run([sys.executable, str(SCRIPT), "--smoke"], capture_output=True,
                         text=True, timeout=300, check=True).stdout
    assert re.search(r"closed interpolation\s+[\d.]+ ms   \(method (fft|recursive)\)", out), out
    assert re.search(r"interpolation/refine\s+[\d.]+x \(target <= 5x: (met|NOT met)\)", out)
    assert re.search(r"scipy/ours\s+[\d.]+x", out)
    assert re.search(r"least squares 10,000 -> 100\s+[\d.]+ s\s+\(target < 5 s: (met|NOT met)\)",
                     out)
    factor = float(re.search(r"\(([\d.]+)x lower\)", out).group(1))
    assert factor > 3  # the fit is much closer to the true helix than the noisy data
    assert re.search(r"splprep/ours\s+[\d.]+x", out)
