"""Start-up time of the command line, against the interpreter's own start (one run).

Each row is the wall time of a fresh ``python`` process (best of ``--runs``, measured around
``subprocess.run``, after one untimed run), next to ``python -c pass`` timed in the same run;
``ratio`` is the row's time over that baseline. The processes may write ``.pyc`` files
(``PYTHONDONTWRITEBYTECODE`` is dropped from their environment), as a user's second run
finds them; without them every run would compile the sources again. The ``subdiv`` rows
run ``python -m subdiv ...``, which imports what the ``subdiv`` console script imports, from
the same checkout as this script.

Targets (issue 12, item 4; issue 20, item 10): ``subdiv --help`` and ``subdiv schemes`` under
0.3 s, ``subdiv data`` under 0.2 s, the README's main job (refine ``star`` with Wang-Li
t = 1/2, 5 levels, to an SVG file; it includes the convergence check) and ``subdiv refine``
of a small file (10 points, two levels) under 0.5 s. The last row, no target, is the
same refine with ``-p "w=(1/16)"``: an expression, so the mask is built with sympy (the path
of ``--mask``, expressions and integer options) instead of the sympy-free catalogue table.

Run: ``python benchmarks/startup.py [--runs N]`` (default 10 runs); ``--smoke`` (2 runs)
finishes in a few seconds for the test suite.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import subdiv

PACKAGE_ROOT = Path(subdiv.__file__).resolve().parents[1]
"""The folder holding the ``subdiv`` package this script imported; the timed processes get
it on ``PYTHONPATH``, so they start the same code."""

SMALL_POLYGON = "x,y\n" + "".join(f"{i},{(i * 7) % 5}\n" for i in range(10))
"""The small file ``refine`` reads: 10 points of a zig-zag."""


def best_wall_time(argv: list[str], runs: int, env: dict[str, str], cwd: str) -> float:
    """Best wall time in seconds of ``runs`` fresh processes, after one untimed run (it
    writes the byte code); a failing one stops the run."""
    subprocess.run(argv, env=env, cwd=cwd, check=True, stdout=subprocess.DEVNULL,
                   stderr=subprocess.DEVNULL)
    best = float("inf")
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(argv, env=env, cwd=cwd, check=True, stdout=subprocess.DEVNULL,
                       stderr=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - start)
    return best


def cases(folder: Path) -> list[tuple[str, list[str], float | None]]:
    """(label, argv, target in seconds or None) of every row, in table order."""
    python = sys.executable
    cli = [python, "-m", "subdiv"]
    polygon = folder / "small.csv"
    polygon.write_text(SMALL_POLYGON, encoding="utf-8")
    refine = ["refine", "four-point", "-i", str(polygon), "-k", "2", "-o",
              str(folder / "out.csv")]
    # an expression value is read by the sympy parser: the path every non-literal -p takes
    sympy_path = [*refine[:2], "-p", "w=(1/16)", *refine[2:]]
    readme_job = ["refine", "wang-li-2018", "-p", "t=1/2", "-i", "star", "-o",
                  str(folder / "star.svg"), "--levels", "5"]
    return [
        ("python -c pass", [python, "-c", "pass"], None),
        ('python -c "import subdiv"', [python, "-c", "import subdiv"], None),
        ("subdiv --help", [*cli, "--help"], 0.3),
        ("subdiv schemes", [*cli, "schemes"], 0.3),
        ("subdiv data", [*cli, "data"], 0.2),
        ("README main job: subdiv refine wang-li-2018 -p t=1/2 -i star -o star.svg --levels 5",
         [*cli, *readme_job], 0.5),
        ("subdiv refine four-point -i small.csv -k 2 -o out.csv", [*cli, *refine], 0.5),
        ('the same with -p "w=(1/16)" (sympy path)', [*cli, *sympy_path], None),
    ]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10, help="processes per row (best of)")
    parser.add_argument("--smoke", action="store_true", help="2 runs per row, for CI")
    args = parser.parse_args(argv)
    runs = 2 if args.smoke else args.runs
    if runs < 1:
        parser.error("--runs must be at least 1")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(PACKAGE_ROOT), *filter(None, [os.environ.get("PYTHONPATH")])])}
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        rows = [(label, best_wall_time(cmd, runs, env, tmp), target)
                for label, cmd, target in cases(folder)]
    baseline = rows[0][1]
    print(f"# best of {runs} fresh processes, wall time; {sys.executable} "
          f"(Python {sys.version.split()[0]}), {os.cpu_count()} cores")
    print("| command | best s | ratio to python -c pass | target | met |")
    print("|---|---|---|---|---|")
    for label, seconds, target in rows:
        verdict = "-" if target is None else ("met" if seconds < target else "NOT met")
        goal = "-" if target is None else f"< {target} s"
        print(f"| `{label}` | {seconds:.3f} | {seconds / baseline:.1f}x | {goal} | {verdict} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
