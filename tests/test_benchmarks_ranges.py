"""The ranges benchmark runs (smoke mode) and both implementations agree."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "ranges.py"


def test_ranges_benchmark_smoke() -> None:
    out = subprocess.run([sys.executable, str(SCRIPT), "--smoke"], capture_output=True,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    rows = [line for line in out.stdout.splitlines() if line.endswith("  yes")]
    assert [r.split()[0] for r in rows] == ["ternary-four-point", "wang-li-2018"]
