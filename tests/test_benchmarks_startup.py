"""The start-up benchmark runs (smoke mode: 2 processes per row) and prints its table."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "startup.py"


def test_startup_benchmark_smoke() -> None:
    out = subprocess.run([sys.executable, str(SCRIPT), "--smoke"], capture_output=True,
                         text=True, timeout=300, check=True).stdout
    assert "| command | best s | ratio to python -c pass | target | met |" in out
    assert re.search(r"\| `python -c pass` \| [\d.]+ \| 1\.0x \| - \| - \|", out), out
    readme = "README main job: subdiv refine wang-li-2018 -p t=1/2 -i star -o star.svg --levels 5"
    for row, target in (("subdiv --help", "0.3"), ("subdiv schemes", "0.3"),
                        ("subdiv data", "0.2"), (readme, "0.5"),
                        ("subdiv refine four-point -i small.csv -k 2 -o out.csv", "0.5")):
        pattern = rf"\| `{re.escape(row)}` \| [\d.]+ \| [\d.]+x \| < {target} s \| (met|NOT met) \|"
        assert re.search(pattern, out), (row, out)
    sympy_row = re.escape('| `the same with -p "w=(1/16)" (sympy path)` |')
    assert re.search(sympy_row + r" [\d.]+ \| [\d.]+x \| - \| - \|", out), out
