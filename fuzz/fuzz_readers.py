"""Coverage-guided fuzzing of subdiv's points readers (atheris), with a hypothesis fallback.

Each input is one selector byte and the file's bytes. The selector picks the format
(csv, tsv, json, npy, npz, obj, ply, or sniffed from the bytes) and the path: a file with
that suffix, or standard input. The promise checked: every input gives finite float64
points of shape (n, d) or (b, n, d), or a ``PointsFileError`` / ``InvalidPointsError``,
within :data:`TIME_CAP` seconds. Anything else (another exception, a hang) is a crash,
written to ``fuzz/corpus/readers/crash-<sha1>``, where ``tests/io/test_io_fuzz_corpus.py``
replays it (the command line and both modes: ``fuzz/_harness.py``).

Run::

    python fuzz/fuzz_readers.py -max_total_time=20            # CI's time box
    python fuzz/fuzz_readers.py -max_total_time=3600 -jobs=2  # longer, two processes

Options are libFuzzer's (``-runs=N``, ``-max_len=N``, ...). Without atheris installed the
same command runs hypothesis for the given ``-max_total_time`` (or ``-runs``).
"""

from __future__ import annotations

import atexit
import io
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _harness import HangError, instrumented, main, time_cap  # the shared harness

CORPUS = Path(__file__).resolve().parent / "corpus" / "readers"

with instrumented(__name__ == "__main__", ["subdiv.io"]):
    import subdiv.io.meshes
    import subdiv.io.points
    import subdiv.io.text

import numpy as np  # noqa: E402

from subdiv.core.errors import InvalidPointsError, PointsFileError  # noqa: E402

read_points = subdiv.io.points.read_points
FORMATS = (*subdiv.io.points.READ_FORMATS, None)
SCRATCH = Path(tempfile.mkdtemp(prefix="subdiv-fuzz-readers-files-"))
atexit.register(shutil.rmtree, SCRATCH, True)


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
    where = f"{fmt} ({'file' if via_file else 'stdin'}) {body[:100]!r}"
    try:
        with time_cap():
            points = _read(body, fmt, via_file)
    except (PointsFileError, InvalidPointsError):
        return
    except HangError as err:
        raise HangError(f"{where}: {err}") from None
    except Exception as err:
        raise AssertionError(f"{where} raised {type(err).__name__}: {str(err)[:300]}"
                             ) from err
    assert isinstance(points, np.ndarray) and points.dtype == np.float64, type(points)
    assert points.ndim in (2, 3) and points.size > 0, points.shape
    assert np.isfinite(points).all()


def seed_inputs() -> list[bytes]:
    """Valid files of every format (and the corpus), as starting points for mutation."""
    from subdiv.io import write_points

    seeds = [p.read_bytes() for p in sorted(CORPUS.glob("*"))]
    points = np.array([[0.0, 1.5], [2.0, -3.0], [4.0, 5e-7]])
    for k, fmt in enumerate(FORMATS[:-1]):
        path = SCRATCH / f"seed.{fmt}"
        write_points(path, points)
        seeds.append(bytes([k]) + path.read_bytes())
    return seeds


def inputs() -> Any:
    """Hypothesis inputs: random bytes, and valid files with a few bytes overwritten."""
    from hypothesis import strategies as st

    def mutate(seed: bytes, cuts: list[tuple[int, bytes]]) -> bytes:
        out = bytearray(seed)
        for where, insert in cuts:
            at = where % (len(out) + 1)
            out[at:at + len(insert)] = insert
        return bytes(out)

    return st.one_of(
        st.binary(max_size=300),
        st.builds(mutate, st.sampled_from(seed_inputs()),
                  st.lists(st.tuples(st.integers(0, 4096), st.binary(max_size=8)), max_size=4)),
    )


if __name__ == "__main__":
    try:
        raise SystemExit(main(sys.argv, check_one, inputs, CORPUS, seed_inputs))
    finally:
        shutil.rmtree(SCRATCH, ignore_errors=True)
