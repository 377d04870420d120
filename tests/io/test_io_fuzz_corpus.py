"""Replay the reader fuzz corpus, and the hypothesis property: bytes -> points or an error.

``fuzz/corpus/readers/`` holds the inputs that once crashed a reader (``crash-*``, found by
``fuzz/fuzz_readers.py``) and one input per audit finding on files. Each must now give
points or a ``PointsFileError``/``InvalidPointsError``; ``check_one`` asserts that.
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

FUZZ = Path(__file__).resolve().parents[2] / "fuzz"
CORPUS = sorted((FUZZ / "corpus" / "readers").glob("*"))


def _target():  # the fuzz target module (not a package: load it from its file)
    spec = importlib.util.spec_from_file_location("fuzz_readers", FUZZ / "fuzz_readers.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


TARGET = _target()


def test_corpus_has_the_audit_findings_and_crashes() -> None:
    names = {p.name for p in CORPUS}
    assert {"e4-json-nested-3000", "e4-npy-header-1e11-rows", "w3-bom-no-header"} <= names
    assert any(n.startswith("crash-") for n in names)


@pytest.mark.parametrize("path", CORPUS, ids=[p.name for p in CORPUS])
def test_corpus_input_gives_points_or_a_points_error(path: Path) -> None:
    TARGET.check_one(path.read_bytes())


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 255), st.binary(max_size=400))
def test_every_reader_gives_points_or_a_points_error(selector: int, body: bytes) -> None:
    TARGET.check_one(bytes([selector]) + body)


_PREFIXES = [b"", b"x,y\n", b"\xef\xbb\xbf", b"[[", b'{"points": ', b"\x93NUMPY\x01\x00",
             b"PK\x03\x04", b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
             b"property float y\n", b"v 0 0 0\nv 1 1 1\nl "]


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 255), st.sampled_from(_PREFIXES),
       st.lists(st.sampled_from([b"0", b"1.5", b"-", b"e9", b",", b"\t", b" ", b"\n", b"[",
                                 b"]", b"#", b"nan", b"end_header\n", b"9" * 30, b"\x00",
                                 b"\xff", b"true", b'"']), max_size=40).map(b"".join))
def test_structured_bytes_give_points_or_a_points_error(selector: int, prefix: bytes,
                                                        body: bytes) -> None:
    TARGET.check_one(bytes([selector]) + prefix + body)


def test_fuzz_runner_runs_for_a_time_box() -> None:
    """The CLI the CI uses (``-max_total_time``), in the hypothesis fallback for speed."""
    result = subprocess.run([sys.executable, str(FUZZ / "fuzz_readers.py"),
                             "-max_total_time=2"], capture_output=True, text=True,
                            timeout=120, env={"SUBDIV_FUZZ_FALLBACK": "1", "PATH": ""})
    assert result.returncode == 0, result.stderr[-2000:]
    assert "no failure in 2 s" in result.stdout
