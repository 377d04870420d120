"""The refinement benchmark runs (smoke mode: about 2 x 10^4 points per case, seconds)."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "refine.py"


def test_refine_benchmark_smoke() -> None:
    out = subprocess.run([sys.executable, str(SCRIPT), "--smoke"], capture_output=True,
                         text=True, timeout=300, check=True).stdout
    assert "# ratios" in out
    # one row of ratios per case: 2-D/3-D x closed/open x single/batch
    rows = [line for line in out.splitlines() if re.match(r"[23]d (closed|open) ", line)]
    assert len(rows) >= 16, out
