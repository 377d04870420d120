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
    for name in ("cubic B-spline", "Wang-Li t=1/2"):
        assert re.search(rf"closed interpolation {re.escape(name)}\s+[\d.]+ ms   \(method "
                         r"(fft|recursive)", out), out
    assert len(re.findall(r"interpolation/refine\s+[\d.]+x \(target <= 3x: (met|NOT met)\)",
                          out)) == 2, out
    assert re.search(r"least squares 10,000 -> 100 \(open", out), out
    rms = [float(x) for x in re.findall(r"to the helix ([\d.e-]+)", out)]
    assert len(rms) == 3 and max(rms) < 0.01 / 3, out  # much closer than the noise (0.01)
    assert len(re.findall(r"ours/splprep\s+[\d.]+x, splprep/ours\s+[\d.]+x \(target: "
                          r"faster than splprep: (met|NOT met)\)", out)) == 2, out
