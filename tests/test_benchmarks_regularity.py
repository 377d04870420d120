"""The regularity benchmark runs (smoke mode: 5 sweep points, one worker)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "regularity.py"


def test_regularity_benchmark_smoke() -> None:
    out = subprocess.run([sys.executable, str(SCRIPT), "--smoke"], capture_output=True,
                         text=True, timeout=120, check=True).stdout
    assert re.search(r"single point: wang-li-2018.*alpha = [\d.]+", out)
    assert re.search(r"single point: [\d.]+ ms", out)
    # grid -1, -0.125, 0.75, 1.625, 2.5: "exact" is a closed form the checker confirmed
    # (issue 22), which one of the five has; the others are certified bounds or estimates
    assert re.search(r"sweep: 5 points of wang-li-2018 over t in \[-1, 2.5\] on 1 worker\(s\): "
                     r"[\d.]+ s \(1 exact, 4 with bounds only\)", out), out


def test_sweep_scale_benchmark_smoke() -> None:
    script = SCRIPT.with_name("sweep_scale.py")
    out = subprocess.run([sys.executable, str(script), "--smoke"], capture_output=True,
                         text=True, timeout=300, check=True).stdout
    assert re.search(r"\| local, 2 workers \| [\d.]+ \| [\d.]+ \|", out), out
    diff = float(re.search(r"between runs: ([\d.e+-]+)", out).group(1))
    assert diff == 0.0  # every run computes the same points with the same code
