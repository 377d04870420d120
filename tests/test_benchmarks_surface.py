"""The surface benchmark runs (smoke mode: tiny nets, one repeat) and prints its ratios."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[1] / "benchmarks" / "surface.py"


def test_surface_benchmark_smoke() -> None:
    out = subprocess.run([sys.executable, str(SCRIPT), "--smoke"], capture_output=True,
                         text=True, timeout=120, check=True).stdout
    assert re.search(r"torus wang-li: net 12 x 10, 2 levels -> 48 x 40 = 1,920 points", out)
    assert len(re.findall(r"speed-up of surface out= over axis-by-axis: [\d.]+x", out)) == 2
    assert len(re.findall(r"out= / write bandwidth \(copyto\): \d+%", out)) == 2
    assert "not measured (smoke sizes)" in out


def test_mesh_write_benchmark_smoke() -> None:
    script = Path(__file__).resolve().parents[1] / "benchmarks" / "mesh_write.py"
    out = subprocess.run([sys.executable, str(script), "--smoke"], capture_output=True,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert "| subdiv write_mesh |" in out.stdout and "| trimesh export |" in out.stdout
