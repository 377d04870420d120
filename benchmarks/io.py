"""Writing and reading points: subdiv.io against its old writer/reader and numpy, one run.

Rows (each timed in the same run, best of ``--repeat``):

* CSV write, shortest round-trip: ``write_points`` against the writer subdiv had before
  streaming (kept below as ``old_write_csv``: ``repr`` per numpy scalar, the whole text
  built in memory). Target: >= 10x.
* CSV write at 17 significant digits: ``write_points(..., precision=17)`` against
  ``numpy.savetxt(fmt="%.17g")`` (the same text). Target: >= 2x.
* ``.npy`` write: ``write_points`` against ``np.save``, both over an existing file (best of
  at least 15). Target: within 2x (ratio >= 0.5). Ours also pays the atomic replace: the
  rename frees the old file's pages, which ``np.save`` frees when it truncates.
* CSV read: ``read_points`` against the old reader (``old_read_csv`` below) and
  ``numpy.loadtxt``. No target; reported.

Run: ``python benchmarks/io.py [--rows N] [--repeat R]``; ``--smoke`` (2*10^4 rows, one
repeat) runs in seconds for the test suite. The default is 10^6 rows of 3-D points.
"""

from __future__ import annotations

# This file shares the standard library's name io; the interpreter imports that one before
# any script runs, so `import io` elsewhere still gets the standard module.
import argparse
import os
import sys
import tempfile
from pathlib import Path

import numpy as np
from _timing import best_time

from subdiv.io import read_points, write_points
from subdiv.io.text import _kernel_format_table


def old_write_csv(path: str, points: np.ndarray) -> None:
    """subdiv's CSV writer before streaming (baseline): repr per value, text in memory."""
    lines = ["x,y,z"[: 2 * points.shape[1] - 1]]
    for row in points:
        lines.append(",".join(repr(float(v)) for v in row))
    with open(path, "w", encoding="utf-8", newline="") as handle:
        handle.write("\n".join(lines) + "\n")


def old_read_csv(path: str) -> np.ndarray:
    """subdiv's CSV reader before streaming (baseline): float() per field."""
    with open(path, encoding="utf-8") as handle:
        text = handle.read()
    rows: list[list[float]] = []
    for raw in text.splitlines():
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        try:
            rows.append([float(f) for f in line.split(",")])
        except ValueError:
            if rows:
                raise
    return np.array(rows)



def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--rows", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--smoke", action="store_true", help="2*10^4 rows, one repeat")
    args = parser.parse_args(argv)
    rows, repeat = (20_000, 1) if args.smoke else (args.rows, args.repeat)
    points = np.random.default_rng(0).normal(size=(rows, 3))
    folder = tempfile.mkdtemp(prefix="subdiv-io-bench-")
    path = lambda name: os.path.join(folder, name)  # noqa: E731

    results = []  # (what, ours, baseline name, baseline, target ratio or None)
    ours = best_time(lambda: write_points(path("a.csv"), points), repeat)
    base = best_time(lambda: old_write_csv(path("b.csv"), points), repeat)
    assert np.array_equal(read_points(path("a.csv")), read_points(path("b.csv")))
    results.append(("CSV write (shortest)", ours, "old io writer", base, 10.0))
    ours = best_time(lambda: write_points(path("c.csv"), points, precision=17), repeat)
    base = best_time(lambda: np.savetxt(path("d.csv"), points, fmt="%.17g", delimiter=",",
                                   header="x,y,z", comments=""), repeat)
    assert Path(path("c.csv")).read_bytes() == Path(path("d.csv")).read_bytes()
    results.append(("CSV write (17 digits)", ours, "numpy.savetxt %.17g", base, 2.0))
    quick = max(repeat, 15)  # a few ms each: more runs to see past a loaded machine's noise
    ours = best_time(lambda: write_points(path("e.npy"), points), quick)
    base = best_time(lambda: np.save(path("f.npy"), points), quick)
    results.append((".npy write", ours, "np.save", base, 0.5))
    ours = best_time(lambda: read_points(path("a.csv")), repeat)
    base = best_time(lambda: old_read_csv(path("a.csv")), repeat)
    results.append(("CSV read", ours, "old io reader", base, None))
    base = best_time(lambda: np.loadtxt(path("a.csv"), delimiter=",", skiprows=1), repeat)
    results.append(("CSV read", ours, "numpy.loadtxt", base, None))

    size = os.path.getsize(path("a.csv")) / 2**20
    formatter = "compiled (Ryu)" if _kernel_format_table is not None else "pure Python"
    print(f"# {rows:,} x 3 float64 points, CSV {size:.1f} MiB, formatter: {formatter}, "
          f"best of {repeat}")
    print("| operation | subdiv s | baseline | baseline s | ratio | target | met |")
    print("|---|---|---|---|---|---|---|")
    for what, mine, name, other, target in results:
        ratio = other / mine
        goal = "-" if target is None else f">= {target:g}x"
        met = "-" if target is None else ("met" if ratio >= target else "NOT met")
        print(f"| {what} | {mine:.3f} | {name} | {other:.3f} | {ratio:.2f}x | {goal} | {met} |")
    for name in os.listdir(folder):
        os.unlink(path(name))
    os.rmdir(folder)
    return 0


if __name__ == "__main__":
    sys.exit(main())
