"""``benchmarks/record.py`` runs benchmarks and writes the performance page from what they
print (smoke sizes, one benchmark, into a temporary file)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "record.py"


def test_record_writes_the_page_from_the_benchmark_output(tmp_path: Path) -> None:
    out = tmp_path / "performance.md"
    subprocess.run([sys.executable, str(SCRIPT), "--smoke", "--only", "startup", "--out",
                    str(out)], check=True, capture_output=True, text=True, timeout=600)
    text = out.read_text()
    assert text.startswith("# Performance\n")
    assert "python benchmarks/record.py --smoke --only startup" in text  # the command
    assert "## The machine" in text and "logical cores" in text and "load average" in text
    # the benchmark's own table, copied, not retyped
    assert "| command | best s | ratio to python -c pass | target | met |" in text
    assert "`subdiv data`" in text and "FAILED" not in text
