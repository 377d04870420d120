"""Run every benchmark and write their tables to ``docs/performance.md`` (issue 26, item 6).

Each benchmark script in this folder times subdiv and its anchor in the same run and prints
Markdown tables with the ratios and the targets; this script runs them one after the other
(in fresh interpreters, so one cannot warm another's caches), collects what they print and
writes one page: the machine (CPU model, cores, memory, load average before and after), the
Python and package versions, the command that made the page, and each benchmark's output
under its own heading with its wall time. The numbers in the page are therefore produced,
never typed; to refresh them, run the command again.

Run with ``.venv/bin/python benchmarks/record.py [--smoke] [--only NAME ...] [--out FILE]``.
``--smoke`` passes ``--smoke`` to every benchmark (seconds each; the page then says it holds
smoke-sized numbers, not the targets' sizes). A benchmark that fails is recorded with its
exit status and the last lines of its error output, and the script exits 1 at the end.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

BENCHMARKS = [
    ("startup", "command-line start-up"),
    ("refine", "curve refinement: the fused kernel against numpy, scipy and bandwidth"),
    ("surface", "surface refinement: % of copy bandwidth"),
    ("fit", "fitting: interpolation and least squares against their anchors"),
    ("regularity", "Hoelder exponent of one scheme and a sweep"),
    ("ranges", "norm-criterion ranges"),
    ("certificates", "checking certificates"),
    ("io", "writing and reading points"),
    ("mesh_write", "writing meshes: subdiv against trimesh and meshio"),
    ("refusals", "refusals of unbounded exact work"),
    ("kernel_limits", "the kernel's refusals and memory"),
    ("sweep_scale", "sweep throughput on 1, 2 and Dask workers"),
    ("web", "the designer against the real server"),
]
"""(script stem, what it measures), in the page's order; scripts not listed are helpers
(``_timing.py``) or quick A/B tools (``refine_quick.py``)."""


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _memory_gib() -> str:
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal:"):
                return f"{int(line.split()[1]) / 2**20:.1f} GiB"
    except OSError:
        pass
    return "unknown"


def _load() -> str:
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "unknown"


def machine_lines() -> list[str]:
    """The facts about this machine and its software that the numbers depend on."""
    import numpy
    import scipy

    import subdiv

    return [f"- CPU: {_cpu_model()}, {os.cpu_count()} logical cores; memory {_memory_gib()}",
            f"- {platform.system()} {platform.release()}; Python {platform.python_version()}, "
            f"numpy {numpy.__version__}, scipy {scipy.__version__}",
            f"- subdiv {getattr(subdiv, '__version__', 'from this checkout')}, Rust kernel "
            f"{'built' if subdiv.rust_available() else 'absent (numpy backend)'}"]


def run_one(stem: str, smoke: bool) -> tuple[int, str, float]:
    """(exit status, output, wall seconds) of ``benchmarks/STEM.py``."""
    argv = [sys.executable, str(HERE / f"{stem}.py"), *(["--smoke"] if smoke else [])]
    start = time.perf_counter()
    done = subprocess.run(argv, capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, "MPLBACKEND": "Agg"})
    seconds = time.perf_counter() - start
    out = done.stdout.rstrip()
    if done.returncode != 0:
        tail = "\n".join(done.stderr.rstrip().splitlines()[-15:])
        out += f"\n\nFAILED with exit status {done.returncode}:\n\n```text\n{tail}\n```"
    return done.returncode, out, seconds


def page(results: list[tuple[str, str, int, str, float]], smoke: bool, command: str,
         load_before: str, load_after: str) -> str:
    """The Markdown of ``docs/performance.md``."""
    when = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC")
    lines = ["# Performance", "",
             "Every table below was printed by a benchmark in `benchmarks/`, which times "
             "subdiv and its anchor in the same run and reports their ratio; this page is "
             "written by one command and is not edited by hand:", "",
             "```bash", command, "```", "",
             f"Recorded {when}" + (" with `--smoke` (small sizes: the numbers show that "
                                   "the benchmarks run, not the targets' sizes)" if smoke
                                   else "") + ".", "",
             "## The machine", "", *machine_lines(),
             f"- load average (1, 5, 15 min) before: {load_before}; after: {load_after}", ""]
    for stem, what, code, out, seconds in results:
        status = "" if code == 0 else f", FAILED (exit {code})"
        lines += [f"## {what}", "",
                  f"`python benchmarks/{stem}.py{' --smoke' if smoke else ''}` "
                  f"({seconds:.0f} s{status})", "", out or "(no output)", ""]
    return "\n".join(lines).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--smoke", action="store_true", help="pass --smoke to each benchmark")
    parser.add_argument("--only", nargs="+", metavar="NAME",
                        choices=[stem for stem, _ in BENCHMARKS], help="these benchmarks only")
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "performance.md")
    args = parser.parse_args(argv)
    chosen = [(s, w) for s, w in BENCHMARKS if args.only is None or s in args.only]
    load_before = _load()
    results = []
    for stem, what in chosen:
        print(f"[record] {stem}: {what} ...", file=sys.stderr, flush=True)
        code, out, seconds = run_one(stem, args.smoke)
        print(f"[record] {stem}: {'ok' if code == 0 else f'FAILED ({code})'} in "
              f"{seconds:.0f} s", file=sys.stderr, flush=True)
        results.append((stem, what, code, out, seconds))
    command = "python benchmarks/record.py" + (" --smoke" if args.smoke else "") + (
        f" --only {' '.join(args.only)}" if args.only else "")
    text = page(results, args.smoke, command, load_before, _load())
    tmp = args.out.with_suffix(".md.tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(args.out)
    print(f"wrote {args.out}", file=sys.stderr)
    return 0 if all(code == 0 for _, _, code, _, _ in results) else 1


if __name__ == "__main__":
    sys.exit(main())
