"""The file benchmark runs (smoke mode: 2*10^4 rows, one repeat) and prints its table."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import subdiv

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "io.py"


def test_io_benchmark_smoke() -> None:
    env = {**os.environ, "PYTHONPATH": str(Path(subdiv.__file__).resolve().parents[1])}
    out = subprocess.run([sys.executable, str(SCRIPT), "--smoke"], capture_output=True,
                         text=True, timeout=300, check=True, env=env).stdout
    assert "| operation | subdiv s | baseline | baseline s | ratio | target | met |" in out
    rows = (r"CSV write \(shortest\) \| [\d.]+ \| old io writer", r"CSV write \(17 digits\)",
            r"\.npy write \| [\d.]+ \| np\.save", r"CSV read .* numpy\.loadtxt")
    for row in rows:
        assert re.search(row, out), (row, out)
    assert len(re.findall(r"x \| >= [\d.]+x \| (met|NOT met) \|", out)) == 3
