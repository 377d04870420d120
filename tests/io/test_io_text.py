"""The float formatter (kernel and pure-Python paths) and the streamed table reader."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from subdiv.core import floattext
from subdiv.core.errors import PointsFileError
from subdiv.io import read_points, write_points
from subdiv.io import text as text_module
from subdiv.io.text import TableReader, _python_format_rows, format_rows

finite = st.floats(allow_nan=False, allow_infinity=False, width=64)
needs_kernel = pytest.mark.skipif(text_module._kernel_format_table is None,
                                  reason="compiled kernel without format_table")


@needs_kernel
@settings(max_examples=400, deadline=None)
@given(st.lists(finite, min_size=1, max_size=12), st.one_of(st.none(), st.integers(1, 17)))
def test_kernel_formatter_is_repr_or_printf(values: list[float], precision: int | None) -> None:
    """Independent reference: Python's repr and %-formatting of every value (-0.0 is
    written as 0.0: no text output says "-0")."""
    block = np.array(values).reshape(-1, 1)
    want = "".join(f"{repr(v + 0.0) if precision is None else f'%.{precision}g' % (v + 0.0)}\n"
                   for v in values)
    assert format_rows(block, ",", precision=precision).decode() == want


@pytest.mark.parametrize("precision", [None, 1, 6, 17])
def test_fallback_and_kernel_write_the_same_bytes(precision: int | None) -> None:
    rng = np.random.default_rng(5)
    block = rng.normal(size=(300, 3)) * 10.0 ** rng.integers(-320, 300, size=(300, 3))
    block[0] = [0.0, -0.0, 5e-324]
    python = _python_format_rows(block + 0.0, "\t", "[", "]\n", precision)
    assert python.decode().splitlines()[0] == (
        "[0.0\t0.0\t5e-324]" if precision is None else
        "[" + "\t".join(f"%.{precision}g" % (v + 0.0) for v in block[0]) + "]")
    if text_module._kernel_format_table is not None:
        assert format_rows(block, "\t", "[", "]\n", precision) == python
    assert b"-0" not in format_rows(np.array([[-0.0, 1.0]]), ",", precision=precision)


def test_write_without_kernel_is_identical(tmp_path: Path, monkeypatch: pytest.MonkeyPatch
                                           ) -> None:
    points = np.random.default_rng(2).normal(size=(40_000, 2))  # > 16384 rows: parallel
    write_points(tmp_path / "k.csv", points)
    monkeypatch.setattr(floattext, "_kernel_format_table", None)
    write_points(tmp_path / "p.csv", points)
    assert (tmp_path / "k.csv").read_bytes() == (tmp_path / "p.csv").read_bytes()
    np.testing.assert_array_equal(read_points(tmp_path / "p.csv"), points)


def test_precision_matches_percent_g_and_is_checked(tmp_path: Path) -> None:
    points = np.array([[1 / 3, 123456789.0], [-2.5e-9, 0.0]])
    write_points(tmp_path / "p.tsv", points, precision=4)
    assert (tmp_path / "p.tsv").read_text() == "x\ty\n0.3333\t1.235e+08\n-2.5e-09\t0\n"
    for bad in (0, 18, 2.5, True):
        with pytest.raises(PointsFileError, match="precision"):
            write_points(tmp_path / "q.csv", points, precision=bad)  # type: ignore[arg-type]


def test_cli_precision_option(tmp_path: Path) -> None:
    from click.testing import CliRunner

    from subdiv.cli.main import main

    star = Path(read_points.__code__.co_filename).parents[1] / "data" / "star.csv"
    result = CliRunner().invoke(main, ["refine", "chaikin", "-k", "1", "-i", str(star),
                                       "--precision", "3"])
    assert result.exit_code == 0, result.output
    rows = result.output.splitlines()[1:]
    assert all(len(v.lstrip("-").replace(".", "").lstrip("0") or "0") <= 3
               for row in rows for v in row.split(",") if "e" not in v)


def test_many_rows_in_several_blocks_are_all_read(tmp_path: Path,
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(text_module, "CHUNK_BYTES", 64)  # many blocks of lines
    points = np.random.default_rng(3).normal(size=(500, 2))
    path = tmp_path / "p.csv"
    lines = ["# comment", "x,y", *(f"{a!r},{b!r}" for a, b in points.tolist())]
    lines.insert(100, "")
    lines.insert(200, "# another comment")
    path.write_text("\r\n".join(lines) + "\r\n")
    np.testing.assert_array_equal(read_points(path), points)
    bad = lines.copy()
    bad[300] = "1.0,oops"
    path.write_text("\n".join(bad))
    with pytest.raises(PointsFileError, match=r"line 301: '1.0,oops' is not a row of numbers"):
        read_points(path)
    bad[300] = "1.0,2.0,3.0"
    path.write_text("\n".join(bad))
    with pytest.raises(PointsFileError, match="line 301 has 3 values, expected 2"):
        read_points(path)


@pytest.mark.parametrize(("text", "expected"), [
    ("x y\n0 0\n1 2\n", [[0, 0], [1, 2]]),
    ("0\t0\n1\t2\n", [[0, 0], [1, 2]]),
    ("  1.5 , -2\n3e2, .5\n", [[1.5, -2], [300, 0.5]]),
    ('"x","y"\n0,0\n', [[0, 0]]),
    ("t, x (m), y [m]\n0,1,2\n", [[0, 1, 2]]),
])
def test_table_shapes(text: str, expected: list[list[float]]) -> None:
    np.testing.assert_array_equal(TableReader(io.StringIO(text), "auto", "<t>").read(),
                                  expected)


@pytest.mark.parametrize("text", ["1_000,2\n", "0x10,2\n", "١,2\n", "1,2,\n"])
def test_numbers_python_would_accept_but_a_table_should_not(text: str) -> None:
    with pytest.raises(PointsFileError, match="line 1"):
        TableReader(io.StringIO(text), "auto", "<t>").read()


def test_progress_reports_the_bytes_written(tmp_path: Path,
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(floattext, "CHUNK_BYTES", 4096)  # several chunks
    calls: list[tuple[int, int]] = []
    path = tmp_path / "p.csv"
    write_points(path, np.random.default_rng(4).normal(size=(2000, 3)),
                 progress=lambda done, total: calls.append((done, total)))
    done = [c[0] for c in calls]
    assert len(calls) > 3 and done == sorted(done)
    assert done[-1] == path.stat().st_size
    assert all(total >= d for d, total in calls)


def test_cli_memory_budget_reserves_the_write(tmp_path: Path) -> None:
    """`--memory-limit` covers the streamed write: WRITE_OVERHEAD_BYTES (16 MiB) is taken
    from it before the refinement's own check. 10 points, 14 levels: about 2.5 MiB."""
    from click.testing import CliRunner

    from subdiv.cli.main import main
    from subdiv.io import WRITE_OVERHEAD_BYTES

    assert WRITE_OVERHEAD_BYTES == 16 * 2**20
    star = Path(read_points.__code__.co_filename).parents[1] / "data" / "star.csv"
    args = ["refine", "chaikin", "-k", "14", "-i", str(star), "-o", str(tmp_path / "o.csv")]
    refused = CliRunner().invoke(main, [*args, "--memory-limit", "17"])
    assert refused.exit_code == 2 and "memory budget" in refused.output
    assert not (tmp_path / "o.csv").exists()
    accepted = CliRunner().invoke(main, [*args, "--memory-limit", "40"])
    assert accepted.exit_code == 0, accepted.output
    assert len(read_points(tmp_path / "o.csv")) == 10 * 2**14 + 1  # closed: start repeated
