"""Coverage-guided fuzzing of subdiv's points readers (atheris), with a hypothesis fallback.

Each input is one selector byte and the file's bytes. The selector picks the format
(csv, tsv, json, npy, npz, obj, ply, or sniffed from the bytes) and the path: a file with
that suffix, or standard input. The promise checked: every input gives finite float64
points of shape (n, d) or (b, n, d), or a ``PointsFileError`` / ``InvalidPointsError``,
within :data:`TIME_CAP` seconds. Anything else (another exception, a hang) is a crash;
atheris writes the input to ``crash-<hash>``, which belongs in ``fuzz/corpus/readers/`` so
that ``tests/io/test_io_fuzz_corpus.py`` replays it.

Run::

    python fuzz/fuzz_readers.py -max_total_time=20            # CI's time box
    python fuzz/fuzz_readers.py -max_total_time=3600 -jobs=2  # longer, two processes

Options are libFuzzer's (``-runs=N``, ``-max_len=N``, ...). Without atheris installed the
same command runs hypothesis for the given ``-max_total_time`` (or ``-runs``).
"""

from __future__ import annotations

import atexit
import io
import os
import shutil
import signal
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
CORPUS = HERE / "corpus" / "readers"
sys.path.insert(0, str(HERE.parent / "python"))

TIME_CAP = 10
"""Seconds one input may take before it counts as a hang."""

try:
    import atheris
except ImportError:  # the hypothesis fallback below needs nothing compiled
    atheris = None

if atheris is not None:
    with atheris.instrument_imports(include=["subdiv.io"]):
        import subdiv.io.meshes
        import subdiv.io.points
        import subdiv.io.text
else:  # pragma: no cover - depends on what is installed
    import subdiv.io.points

import numpy as np  # noqa: E402

from subdiv.core.errors import InvalidPointsError, PointsFileError  # noqa: E402

read_points = subdiv.io.points.read_points
FORMATS = (*subdiv.io.points.READ_FORMATS, None)
SCRATCH = Path(tempfile.mkdtemp(prefix="subdiv-fuzz-readers-files-"))
atexit.register(shutil.rmtree, SCRATCH, True)


class HangError(Exception):
    """An input ran past TIME_CAP: the work it caused was not bounded."""


def _on_alarm(signum: int, frame: object) -> None:
    raise HangError(f"no answer within {TIME_CAP} s")


def _read(data: bytes, fmt: str | None, via_file: bool) -> np.ndarray:
    if via_file:
        path = SCRATCH / f"input.{fmt or 'csv'}"
        path.write_bytes(data)
        return read_points(path, fmt)
    stream = io.TextIOWrapper(io.BufferedReader(io.BytesIO(data)), encoding="utf-8")
    return read_points("-", fmt, stdin=stream)


def check_one(data: bytes) -> None:
    """Run one fuzz input; raise on anything but valid points or the allowed errors."""
    if not data:
        return
    fmt = FORMATS[data[0] % len(FORMATS)]
    via_file = bool(data[0] & 0x80)
    body = data[1:]
    previous = signal.signal(signal.SIGALRM, _on_alarm)
    signal.alarm(TIME_CAP)
    try:
        points = _read(body, fmt, via_file)
    except (PointsFileError, InvalidPointsError):
        return
    except HangError as err:
        raise HangError(f"{fmt} ({'file' if via_file else 'stdin'}) {body[:100]!r}: {err}"
                        ) from None
    except Exception as err:
        raise AssertionError(f"{fmt} ({'file' if via_file else 'stdin'}) {body[:100]!r} raised "
                             f"{type(err).__name__}: {str(err)[:300]}") from err
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)
    assert isinstance(points, np.ndarray) and points.dtype == np.float64, type(points)
    assert points.ndim in (2, 3) and points.size > 0, points.shape
    assert np.isfinite(points).all()


def _options(argv: list[str]) -> dict[str, str]:
    return dict(a[1:].split("=", 1) for a in argv if a.startswith("-") and "=" in a)


def _seed_inputs() -> list[bytes]:
    """Valid files of every format (and the corpus), as starting points for mutation."""
    from subdiv.io import write_points

    seeds = [p.read_bytes() for p in sorted(CORPUS.glob("*"))]
    points = np.array([[0.0, 1.5], [2.0, -3.0], [4.0, 5e-7]])
    for k, fmt in enumerate(FORMATS[:-1]):
        path = SCRATCH / f"seed.{fmt}"
        write_points(path, points)
        seeds.append(bytes([k]) + path.read_bytes())
    return seeds


def _run_hypothesis(argv: list[str]) -> None:  # pragma: no cover - fallback path
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    opts = _options(argv)
    budget = float(opts.get("max_total_time", 20))
    runs = int(opts.get("runs", 10**9))
    end = time.monotonic() + budget
    seeds = _seed_inputs()

    def mutate(seed: bytes, cuts: list[tuple[int, bytes]]) -> bytes:
        out = bytearray(seed)
        for where, insert in cuts:
            at = where % (len(out) + 1)
            out[at:at + len(insert)] = insert
        return bytes(out)

    inputs = st.one_of(
        st.binary(max_size=300),
        st.builds(mutate, st.sampled_from(seeds),
                  st.lists(st.tuples(st.integers(0, 4096), st.binary(max_size=8)), max_size=4)),
    )

    failing: list[bytes] = []

    @settings(max_examples=200, deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(inputs)
    def one(data: bytes) -> None:
        if time.monotonic() > end:
            return
        try:
            check_one(data)
        except BaseException:
            failing.append(data)  # hypothesis runs the shrunk example last
            raise

    for seed in seeds:
        check_one(seed)
    try:
        while time.monotonic() < end and runs > 0:
            one()
            runs -= 200
    except BaseException:
        if failing:
            import hashlib

            CORPUS.mkdir(parents=True, exist_ok=True)
            crash = CORPUS / f"crash-{hashlib.sha1(failing[-1]).hexdigest()}"
            crash.write_bytes(failing[-1])
            print(f"crash input written to {crash}", file=sys.stderr)
        raise
    print(f"hypothesis fallback: no failure in {budget:g} s")


def main(argv: list[str]) -> None:
    """Fuzz with atheris (corpus seeds copied to a scratch folder), else hypothesis."""
    try:
        if atheris is None or os.environ.get("SUBDIV_FUZZ_FALLBACK"):
            _run_hypothesis(argv)
            return
        args = list(argv)
        scratch = None
        if not any(not a.startswith("-") for a in args[1:]):  # no corpus folder given
            scratch = tempfile.mkdtemp(prefix="subdiv-fuzz-readers-")
            for k, seed in enumerate(_seed_inputs()):
                (Path(scratch) / f"seed-{k}").write_bytes(seed)
            args.append(scratch)
        if not any(a.startswith("-timeout=") for a in args):
            args.append(f"-timeout={TIME_CAP + 5}")
        if not any(a.startswith("-artifact_prefix=") for a in args):
            CORPUS.mkdir(parents=True, exist_ok=True)
            args.append(f"-artifact_prefix={CORPUS}/")
        try:
            atheris.Setup(args, check_one)
            atheris.Fuzz()
        finally:
            if scratch is not None:
                shutil.rmtree(scratch, ignore_errors=True)
    finally:
        shutil.rmtree(SCRATCH, ignore_errors=True)


if __name__ == "__main__":
    os.environ.setdefault("PYTHONHASHSEED", "0")
    main(sys.argv)
