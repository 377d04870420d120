"""Text tables, streamed: chunked parsing for reading; the writers' formatter is
:mod:`subdiv.core.floattext` (its names are re-exported here for the writers).

Reading parses blocks of lines with :func:`numpy.loadtxt` (numpy's C parser) into one
preallocated array; a block that fails is parsed again line by line to name the line.

Examples
--------
>>> import io
>>> TableReader(io.StringIO("x,y\\n0.5,1\\n2,3\\n"), "auto", "<t>").read().tolist()
[[0.5, 1.0], [2.0, 3.0]]
"""

from __future__ import annotations

import re
import warnings
from collections.abc import Iterable, Iterator
from typing import IO

import numpy as np

from subdiv.core.errors import PointsFileError
from subdiv.core.floattext import (  # noqa: F401  (the writers' names, re-exported here)
    CHUNK_BYTES,
    MAX_PRECISION,
    _kernel_format_table,
    _python_format_rows,
    format_rows,
    rows_per_chunk,
    table_chunks,
)

# Nothing here is public: these are the streaming internals of subdiv.io, called by
# subdiv.io.points with arguments it has already checked. Users call subdiv.io.read_points
# and subdiv.io.write_points, which refuse bad input with SubdivError subclasses.
__all__: list[str] = []

_NUMBER = re.compile(r"[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|inf(?:inity)?|nan)",
                     re.IGNORECASE | re.ASCII)
_NAME = re.compile(r"""["']?[^\W\d][\w .()\[\]/:+*^-]*["']?""")  # letters of any script


def check_precision(precision: object) -> int | None:
    """``None`` (shortest round-trip) or an int 1..17.

    Examples
    --------
    >>> check_precision(None), check_precision(6)
    (None, 6)
    """
    if precision is None:
        return None
    if (isinstance(precision, bool) or not isinstance(precision, int | np.integer)
            or not 1 <= int(precision) <= MAX_PRECISION):
        raise PointsFileError(f"precision must be an integer number of significant digits "
                              f"1..{MAX_PRECISION}, got {precision!r} (--precision)")
    return int(precision)


# reading ---------------------------------------------------------------------------------

def is_number(field: str) -> bool:
    """Whether ``field`` is a decimal number (``nan``/``inf`` included; no ``_`` or hex)."""
    return _NUMBER.fullmatch(field.strip()) is not None


def split_fields(line: str, delimiter: str | None) -> list[str]:
    """The fields of one line: split on ``delimiter``, or on whitespace for ``None``."""
    return line.split() if delimiter is None else [f.strip() for f in line.split(delimiter)]


class TableReader:
    """Parse a CSV/TSV/whitespace table from a text stream in blocks of lines.

    ``delimiter`` ``"auto"`` (CSV) takes ``,`` when the first row has a comma, else
    whitespace. The first non-comment row is a header only when none of its fields is a
    number and every field looks like a name; a row mixing both is an error naming line 1
    (it is usually a typo, such as ``O,0``, that would otherwise drop a point).
    """

    def __init__(self, stream: IO[str], delimiter: str | None, source: str,
                 max_rows: int | None = None) -> None:
        self.stream = stream
        self.delimiter = delimiter
        self.source = source
        self.max_rows = max_rows
        self.lineno = 0  # lines consumed so far
        self.header: list[str] | None = None  # the names of a header row, once read

    def _blocks(self) -> Iterator[list[str]]:
        while True:
            lines = self.stream.readlines(CHUNK_BYTES)
            if not lines:
                return
            if self.lineno == 0 and lines[0].startswith("\ufeff"):
                lines[0] = lines[0][1:]  # a UTF-8 byte-order mark (Excel's "CSV UTF-8")
            yield lines

    def read(self) -> np.ndarray:
        """All rows as a float64 array (n, d)."""
        width: int | None = None
        out: np.ndarray | None = None
        parts: list[np.ndarray] = []
        filled = 0
        for lines in self._blocks():
            first_line = self.lineno + 1
            self.lineno += len(lines)
            start = 0
            if width is None:
                start, width = self._first_row(lines, first_line)
                if width is None:
                    continue
                if self.max_rows is not None:
                    out = np.empty((self.max_rows, width))
            block = self._parse_block(lines[start:], first_line + start, width)
            if block.shape[0] == 0:
                continue
            if out is not None and filled + block.shape[0] <= out.shape[0]:
                out[filled:filled + block.shape[0]] = block
            else:
                if out is not None:  # the row estimate was short; keep what is filled
                    parts.append(out[:filled])
                    out = None
                parts.append(block)
            filled += block.shape[0]
        if filled == 0 or width is None:
            raise PointsFileError(f"{self.source}: no points found")
        if out is not None:  # every row fitted the preallocated array
            if filled < out.shape[0]:
                out.resize((filled, width), refcheck=False)
            return out
        return np.concatenate(parts)

    def _first_row(self, lines: list[str], first_line: int) -> tuple[int, int | None]:
        """Index in ``lines`` where data start, and the row width; (len, None) if none yet."""
        for index, raw in enumerate(lines):
            line = raw.strip()
            if not line or line.startswith("#"):
                continue
            if self.delimiter == "auto":
                self.delimiter = "," if "," in line else None
            fields = split_fields(line, self.delimiter)
            numbers = [is_number(f) for f in fields]
            if all(numbers):
                return index, len(fields)
            lineno = first_line + index
            if not any(numbers) and all(_NAME.fullmatch(f) for f in fields):
                self.header = [f.strip().strip("\"'") for f in fields]
                return index + 1, len(fields)  # a header
            bad = next(f for f, ok in zip(fields, numbers, strict=True) if not ok)
            raise PointsFileError(
                f"{self.source}: line {lineno}: {line[:60]!r} is neither a row of numbers "
                f"nor a header of names ({bad[:20]!r} is not a number); fix the row, or "
                "give a header whose fields are all names")
        return len(lines), None

    def read_header(self) -> list[str] | None:
        """The header row's names, reading only up to the first row; None without one.

        Examples
        --------
        >>> import io
        >>> table = io.StringIO("# made by hand\\na,b,c\\n1,2,3\\n")
        >>> TableReader(table, "auto", "<t>").read_header()
        ['a', 'b', 'c']
        """
        for raw in self.stream:  # line by line: only the lines up to the first row are read
            self.lineno += 1
            _, width = self._first_row([raw.removeprefix("\ufeff")], self.lineno)
            if width is not None:
                break
        return self.header

    def _parse_block(self, lines: list[str], first_line: int, width: int) -> np.ndarray:
        if not lines:
            return np.empty((0, width))
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # "input contained no data" for comments
                block = np.loadtxt(lines, delimiter=self.delimiter, comments="#",
                                   dtype=np.float64, ndmin=2)
        except ValueError:
            block = None
        if block is not None and (block.size == 0 or block.shape[1] == width):
            return block.reshape(-1, width)
        self._diagnose(lines, first_line, width)
        raise PointsFileError(f"{self.source}: lines {first_line}..{first_line + len(lines) - 1}"
                              " could not be read as rows of numbers")

    def _diagnose(self, lines: Iterable[str], first_line: int, width: int) -> None:
        """Raise the error for the first bad line of a block numpy refused."""
        for lineno, raw in enumerate(lines, start=first_line):
            line = raw.split("#", 1)[0].strip()
            if not line:
                continue
            fields = split_fields(line, self.delimiter)
            if not all(is_number(f) for f in fields):
                raise PointsFileError(
                    f"{self.source}: line {lineno}: {line[:60]!r} is not a row of numbers")
            if len(fields) != width:
                raise PointsFileError(
                    f"{self.source}: line {lineno} has {len(fields)} values, expected "
                    f"{width} (every row must have the same number of coordinates)")
