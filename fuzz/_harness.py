"""What the fuzz targets share: atheris when installed, else a hypothesis fallback, the hang
guard, the corpus and the command line.

A target module defines ``check_one(data: bytes)``, which raises on a broken promise, and
calls :func:`main` from its ``if __name__ == "__main__"`` block. The command line is
libFuzzer's in both modes:

    python fuzz/fuzz_X.py -max_total_time=20 -seed=1   # CI's time box (.ci/run)
    python fuzz/fuzz_X.py -max_total_time=3600 -jobs=2 # longer (atheris)
    python fuzz/fuzz_X.py --hypothesis 400             # 400 hypothesis examples, no time box

Without atheris, or with ``SUBDIV_FUZZ_FALLBACK=1``, the same command runs hypothesis for
``-max_total_time`` seconds (or ``-runs`` examples), seeded by ``-seed``. Under atheris the
seeds are copied into a scratch folder unless a corpus folder is named, so a run never grows
the repository's corpus. In both modes a crash input is written to the target's corpus
folder as ``crash-<sha1>`` (atheris: ``-artifact_prefix``), where the tests replay it.
"""

from __future__ import annotations

import contextlib
import hashlib
import os
import shutil
import signal
import sys
import tempfile
import time
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "python"))  # the targets import subdiv from the tree

TIME_CAP = 10
"""Seconds one input may take before it counts as a hang (the caps aim at well under 1 s;
this is generous so a loaded machine does not report false hangs)."""

try:
    import atheris
except ImportError:  # the hypothesis fallback needs nothing compiled
    atheris = None


def fuzzing_with_atheris(as_script: bool) -> bool:
    """Whether this process fuzzes under atheris: the target runs as a script, atheris is
    installed, and neither ``SUBDIV_FUZZ_FALLBACK`` nor ``--hypothesis`` asks otherwise."""
    return (as_script and atheris is not None and not os.environ.get("SUBDIV_FUZZ_FALLBACK")
            and "--hypothesis" not in sys.argv)


def instrumented(as_script: bool, include: Sequence[str]) -> contextlib.AbstractContextManager:
    """Wrap the target's imports of subdiv: coverage instrumentation under atheris, nothing
    otherwise (the tests import the targets to replay their corpora)."""
    if fuzzing_with_atheris(as_script):
        return atheris.instrument_imports(include=list(include))
    return contextlib.nullcontext()


class HangError(Exception):
    """An input ran past the time cap: the work it caused was not bounded."""


@contextlib.contextmanager
def time_cap(seconds: int = TIME_CAP) -> Iterator[None]:
    """Raise :class:`HangError` in the body after ``seconds`` (SIGALRM)."""
    def on_alarm(signum: int, frame: object) -> None:
        raise HangError(f"no answer within {seconds} s")

    previous = signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def options(argv: Sequence[str]) -> dict[str, str]:
    """libFuzzer's ``-name=value`` options."""
    return dict(a[1:].split("=", 1) for a in argv if a.startswith("-") and "=" in a
                and not a.startswith("--"))


def save_crash(corpus: Path, data: bytes) -> Path:
    """Write a crash input where the tests replay it."""
    corpus.mkdir(parents=True, exist_ok=True)
    path = corpus / f"crash-{hashlib.sha1(data).hexdigest()}"
    path.write_bytes(data)
    return path


def run_hypothesis(check: Callable[[bytes], None], inputs: Any, seeds: Sequence[bytes],
                   corpus: Path, seconds: float | None, runs: int, seed: int | None) -> None:
    """Replay ``seeds``, then ``check`` hypothesis ``inputs`` (a strategy of bytes) in
    batches until ``seconds`` have passed (or ``runs`` examples ran)."""
    import hypothesis
    from hypothesis import HealthCheck, given, settings

    batch = max(1, min(200, runs))
    end = time.monotonic() + (seconds or 0)
    failing: list[bytes] = []

    def body(data: bytes) -> None:
        try:
            check(data)
        except BaseException:
            failing.append(data)  # hypothesis runs the shrunk example last
            raise

    for data in seeds:
        check(data)
    done = 0
    try:
        while done < runs and not (seconds is not None and done and time.monotonic() >= end):
            one = given(inputs)(body)
            if seed is not None:  # a different, reproducible seed for every batch
                one = hypothesis.seed(seed + done)(one)
            settings(max_examples=batch, deadline=None, database=None,
                     suppress_health_check=list(HealthCheck))(one)()
            done += batch
    except BaseException:
        if failing:
            print(f"crash input written to {save_crash(corpus, failing[-1])}", file=sys.stderr)
        raise
    print(f"hypothesis fallback: no failure in {done} examples" if seconds is None else
          f"hypothesis fallback: no failure in {seconds:g} s ({done} examples)")


def main(argv: Sequence[str], check: Callable[[bytes], None], inputs: Callable[[], Any],
         corpus: Path, seeds: Callable[[], Sequence[bytes]] | None = None) -> int:
    """Fuzz ``check`` under atheris, else under hypothesis (see the module).

    ``inputs()`` gives the hypothesis strategy of byte strings; ``seeds()`` the starting
    inputs (default: the files of ``corpus``).
    """
    os.environ.setdefault("PYTHONHASHSEED", "0")  # for the processes of -jobs / -workers
    seeds = seeds or (lambda: [p.read_bytes() for p in sorted(corpus.glob("*"))])
    args = list(argv)
    if "--hypothesis" in args:
        at = args.index("--hypothesis")
        count = int(args[at + 1]) if len(args) > at + 1 else 500
        run_hypothesis(check, inputs(), seeds(), corpus, None, count, None)
        return 0
    if not fuzzing_with_atheris(True):
        opts = options(args)
        seconds = float(opts.get("max_total_time", 20))
        print(f"running under hypothesis for {seconds:g} s" + (
            "" if atheris is None else " (SUBDIV_FUZZ_FALLBACK)"))
        run_hypothesis(check, inputs(), seeds(), corpus, seconds,
                       int(opts.get("runs", 10**9)),
                       int(opts["seed"]) if "seed" in opts else None)
        return 0
    scratch = None
    if not any(not a.startswith("-") for a in args[1:]):  # no corpus folder named
        scratch = tempfile.mkdtemp(prefix=f"subdiv-fuzz-{corpus.name}-")
        for k, seed in enumerate(seeds()):
            (Path(scratch) / f"seed-{k}").write_bytes(seed)
        args.append(scratch)
    if not any(a.startswith("-timeout=") for a in args):
        args.append(f"-timeout={TIME_CAP + 5}")
    if not any(a.startswith("-artifact_prefix=") for a in args):
        corpus.mkdir(parents=True, exist_ok=True)
        args.append(f"-artifact_prefix={corpus}/")
    try:
        atheris.Setup(args, check)
        atheris.Fuzz()
    finally:
        if scratch is not None:
            shutil.rmtree(scratch, ignore_errors=True)
    return 0
