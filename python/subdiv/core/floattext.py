"""Floats as text, fast: the formatter behind every text writer (CSV, TSV, JSON, OBJ, PLY).

Each value is written as Python's ``repr`` (the shortest text that reads back to the same
float) or, with ``precision=n``, as ``"%.{n}g" % value``. The compiled kernel does it (Ryu
digits, byte-identical to Python, in parallel blocks); without the kernel a pure-Python
path gives the same bytes, only slower. Tables are formatted in chunks of about
:data:`CHUNK_BYTES`, so a write needs the array plus a few MiB.

It lives in ``core`` because two layers write text: :mod:`subdiv.io` (curves) and
:mod:`subdiv.surface` (meshes).

Examples
--------
>>> import numpy as np
>>> b"".join(table_chunks(np.array([[0.1, 2.0], [1e-7, -3.5]]), ",")).decode()
'0.1,2.0\\n1e-07,-3.5\\n'
>>> b"".join(table_chunks(np.array([[0.1, 2.0]]), ",", precision=3)).decode()
'0.1,2\\n'
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np

try:  # the compiled formatter; absent in a build without the Rust extension
    from subdiv._kernel import format_table as _kernel_format_table
except ImportError:  # pragma: no cover - exercised by the fallback test via monkeypatch
    _kernel_format_table = None

# Internals of the writers, called with arguments they have already checked.
__all__: list[str] = []

CHUNK_BYTES = 4 * 2**20
"""Target size of one formatted or parsed block of text (4 MiB)."""

MAX_PRECISION = 17
"""17 significant digits identify every float64."""


def format_rows(block: np.ndarray, sep: str, row_start: str = "", row_end: str = "\n",
                precision: int | None = None, separators: Sequence[str] | None = None,
                ) -> bytes:
    """Text of a finite float64 ``(rows, cols)`` block: each row ``row_start`` + values
    joined by ``sep`` + ``row_end``, each value ``repr`` or ``%.{precision}g``.

    ``separators`` (non-empty) gives the gap before column j (j >= 1) as
    ``separators[(j - 1) % len(separators)]`` instead of ``sep``: an OBJ face row
    ``f 1//1 2//2 3//3`` is the block ``[[1, 1, 2, 2, 3, 3]]`` with ``["//", " "]`` and
    ``precision=17`` (integers below 2^53 print as integers).

    Examples
    --------
    >>> format_rows(np.array([[1.0, 0.5]]), ", ", "[", "]")
    b'[1.0, 0.5]'
    >>> format_rows(np.array([[1.0, 1, 2, 2, 3, 3]]), " ", "f ", "\\n", 17, ["//", " "])
    b'f 1//1 2//2 3//3\\n'
    """
    # + 0.0 turns -0.0 into 0.0 (IEEE rounding), so no text output ever says "-0.0"
    block = np.ascontiguousarray(block, dtype=np.float64) + 0.0
    seps = None if separators is None else list(separators)
    if _kernel_format_table is not None and not np.isnan(block).any():
        return _kernel_format_table(block, sep, row_start, row_end, precision, seps)
    # NaN (an undetermined value the caller chose to write, as "nan"): the kernel refuses it
    return _python_format_rows(block, sep, row_start, row_end, precision, seps)


def _python_format_rows(block: np.ndarray, sep: str, row_start: str, row_end: str,
                        precision: int | None, separators: list[str] | None = None) -> bytes:
    cols = block.shape[1]
    gaps = [sep] * (cols - 1) if not separators else \
        [separators[j % len(separators)] for j in range(cols - 1)]
    one = "%r" if precision is None else f"%.{precision}g"
    pattern = row_start + one + "".join(g.replace("%", "%%") + one for g in gaps) + row_end
    if precision is None:  # %r of a Python float is its repr
        text = "".join([pattern % tuple(map(float, row)) for row in block.tolist()])
    else:
        text = "".join([pattern % tuple(row) for row in block.tolist()])
    return text.encode("ascii")


def rows_per_chunk(columns: int, precision: int | None = None) -> int:
    """Rows formatted together so one chunk of text is about :data:`CHUNK_BYTES`."""
    per_value = (24 if precision is None else precision + 8) + 1
    return max(1, CHUNK_BYTES // (max(1, columns) * per_value))


def table_chunks(table: np.ndarray, sep: str, *, row_start: str = "", row_end: str = "\n",
                 precision: int | None = None, leading: np.ndarray | None = None
                 ) -> Iterator[bytes]:
    """The text of ``table`` (n, d) in chunks; ``leading`` (n,) is an extra first column."""
    columns = table.shape[1] + (leading is not None)
    step = rows_per_chunk(columns, precision)
    for begin in range(0, table.shape[0], step):
        block = table[begin:begin + step]
        if leading is not None:
            block = np.column_stack([leading[begin:begin + step], block])
        yield format_rows(block, sep, row_start, row_end, precision)
