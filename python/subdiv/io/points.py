"""Reading control polygons and writing results: CSV, TSV, JSON, .npy, .npz, OBJ, PLY, SVG.

Reads accept one point per row (CSV/TSV/whitespace, an optional header line of names),
JSON (a list of points, a list of polygons, or an object with a ``"points"`` key), ``.npy``
and ``.npz`` arrays, OBJ and PLY polylines, and standard input (``"-"``). Every malformed
input raises :class:`~subdiv.core.errors.PointsFileError` (naming the line or position) or
:class:`~subdiv.core.errors.InvalidPointsError` (NaN, inf, wrong shape); nothing else.

Writes stream the text in chunks with a fast formatter (shortest round-trip, or
``precision`` significant digits) and go through :func:`subdiv.core.atomic.open_output`:
a regular file is replaced atomically only when the write succeeded, keeping its mode;
read-only files are refused; symlinks, FIFOs and devices are written through.

The ``.npy``/``.npz`` readers are in :mod:`.binary`, the SVG drawing in :mod:`.svg` (its
names are exported here too) and the argument checks in :mod:`.values`.

Examples
--------
>>> import numpy as np, tempfile, os
>>> folder = tempfile.mkdtemp()
>>> path = os.path.join(folder, "square.csv")
>>> write_points(path, np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]))
>>> read_points(path).shape
(3, 2)
"""

from __future__ import annotations

import io as _io
import os
import stat
import sys
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import IO, Any

import numpy as np

from subdiv.core._checks import check_bool
from subdiv.core.atomic import open_output, output_kind
from subdiv.core.errors import InvalidPointsError, PointsFileError
from subdiv.io.binary import MAX_ARRAY_BYTES, _read_binary  # noqa: F401 (MAX_ARRAY_BYTES: its old home)
from subdiv.io.closing import polygon_from_file, repeats_first, with_closing_repeat
from subdiv.io.formats import FORMATS, READ_FORMATS, special_file
from subdiv.io.jsonfile import json_chunks, read_json
from subdiv.io.meshes import obj_chunks, ply_chunks, read_obj
from subdiv.io.svg import render_svg, svg_projection_note
from subdiv.io.text import CHUNK_BYTES, TableReader, check_precision, table_chunks
from subdiv.io.values import _all_finite, _format, _numeric, _path

__all__ = ["FORMATS", "READ_FORMATS", "WRITE_OVERHEAD_BYTES", "column_names", "detect_format",
           "read_points", "read_polygon", "render_svg", "svg_projection_note", "write_points"]

MAX_INPUT_BYTES = 1024**3
"""Largest input accepted (1 GiB), a file or standard input."""
WRITE_OVERHEAD_BYTES = 4 * CHUNK_BYTES
"""Memory a CSV/TSV/JSON/OBJ/PLY write needs beyond the array itself (16 MiB): a chunk of
text, its bytes and one chunk of the array. The CLI's memory budget reserves it."""


def detect_format(path: str | os.PathLike[str], given: str | None = None,
                  allowed: tuple[str, ...] = FORMATS) -> str:
    """The format named by ``given`` or by the file suffix.

    Raises
    ------
    PointsFileError
        For an unknown format or suffix.

    Examples
    --------
    >>> detect_format("curve.tsv"), detect_format("data.txt"), detect_format("x", "JSON")
    ('tsv', 'csv', 'json')
    """
    path = _path(path)
    given = _format(given, "given")
    if isinstance(allowed, str) or not isinstance(allowed, tuple | list) or not all(
            isinstance(a, str) for a in allowed):
        raise PointsFileError(f"allowed must be a tuple of format names, got {allowed!r}")
    if given:
        fmt = given.lower().lstrip(".")
    else:
        suffix = Path(os.fspath(path)).suffix.lower().lstrip(".")
        fmt = {"txt": "csv", "dat": "csv"}.get(suffix, suffix)
    if fmt not in allowed:
        kind = None if given else special_file(path)
        if kind == "a directory":
            raise PointsFileError(
                f"{os.fspath(path)!r} is a directory, not a file; name a file in it, with a "
                f"suffix: {', '.join(allowed)}")
        if kind:
            raise PointsFileError(
                f"{os.fspath(path)!r} is {kind}, which has no suffix to tell the format; give "
                f"it with --format ({', '.join(allowed)})")
        raise PointsFileError(
            f"unknown format {fmt or '(no suffix)'!r} for {os.fspath(path)!r}; use one of "
            f"{', '.join(allowed)} (by suffix or --format)"
        )
    return fmt


# reading ---------------------------------------------------------------------------------

def _split_npz_key(source: str, key: str | None) -> tuple[str, str | None]:
    """``data.npz:name`` names one array of an .npz (when no file has the whole name)."""
    head, sep, tail = source.rpartition(":")
    if key is None and sep and head.lower().endswith(".npz") and tail \
            and not os.path.exists(source):
        return head, tail
    return source, key


def read_points(path: str | os.PathLike[str], fmt: str | None = None,
                stdin: IO[Any] | None = None, *, key: str | None = None) -> np.ndarray:
    """Read control points (n, d), or a batch (b, n, d) from JSON/.npy/.npz/OBJ/PLY.

    A closed curve comes back with its first point repeated at the end, whatever the
    format recorded it with (an OBJ ``l`` line or PLY edges that loop, a ``closed`` field in
    JSON or ``.npz``), so the README's closing rule holds for every format:
    ``subdiv.data.split_closing_point`` gives ``(points, closed)``. :func:`read_polygon` does
    that in one call and also honours a file that records ``closed: false``.

    Parameters
    ----------
    path : str or path
        A file, or ``"-"`` for standard input. ``data.npz:name`` picks one array of an
        ``.npz`` file (default: its first array).
    fmt : str, optional
        One of :data:`READ_FORMATS`; default from the suffix (stdin: sniffed from the
        first bytes: ``.npy``, ``.npz``, PLY, JSON when the text starts with ``[`` or ``{``,
        else a table).
    key : str, optional
        The array of an ``.npz`` file to read.

    Raises
    ------
    PointsFileError
        Missing, unreadable or malformed files (with the line or position).
    InvalidPointsError
        Data that parse but are not usable points (NaN, inf, wrong shape).

    Examples
    --------
    >>> import io
    >>> read_points("-", stdin=io.StringIO("x,y\\n0,0\\n1,2\\n")).tolist()
    [[0.0, 0.0], [1.0, 2.0]]
    >>> loop = '{"points": [[0, 0], [1, 0], [0, 1]], "closed": true}'
    >>> read_points("-", "json", stdin=io.StringIO(loop)).tolist()[-1]
    [0.0, 0.0]
    """
    points, recorded = _read_recorded(path, fmt, stdin, key)
    return with_closing_repeat(points) if recorded else points


def read_polygon(path: str | os.PathLike[str], fmt: str | None = None,
                 stdin: IO[Any] | None = None, *, key: str | None = None,
                 closed: bool | None = None) -> tuple[np.ndarray, bool]:
    """Read a control polygon as ``(points, closed)``, the closing repeat removed.

    What ``subdiv refine -i`` reads. Closedness is what the file records (OBJ/PLY segments
    that loop, a ``closed`` field in JSON or ``.npz``), else the closing rule: the last point
    repeating the first (CSV, TSV, ``.npy``, and files of other tools that record nothing).

    Parameters
    ----------
    path, fmt, stdin, key
        As for :func:`read_points`.
    closed : bool, optional
        Override, as ``--closed`` (True: a repeated last point is dropped) and ``--open``
        (False: every point is kept, a closed file's return to its start included).

    Raises
    ------
    PointsFileError, InvalidPointsError
        As :func:`read_points`.

    Examples
    --------
    >>> import io
    >>> square = "0,0\\n1,0\\n1,1\\n0,1\\n0,0\\n"
    >>> points, closed = read_polygon("-", stdin=io.StringIO(square))
    >>> points.shape, closed
    ((4, 2), True)
    >>> read_polygon("-", stdin=io.StringIO(square), closed=False)[0].shape
    (5, 2)
    """
    closed = None if closed is None else check_bool(closed, "closed", InvalidPointsError)
    points, recorded = _read_recorded(path, fmt, stdin, key)
    return polygon_from_file(points, recorded, closed)


def _read_recorded(path: str | os.PathLike[str], fmt: str | None, stdin: IO[Any] | None,
                   key: str | None) -> tuple[np.ndarray, bool | None]:
    """The points of a file as stored, and the closedness it records (None: nothing)."""
    source = _path(path)
    fmt = _format(fmt)
    if stdin is not None and not hasattr(stdin, "read"):
        raise PointsFileError(f"stdin must be a readable stream, got {type(stdin).__name__}")
    if source == "-":
        return _check(_read_stdin(stdin if stdin is not None else sys.stdin, fmt, key),
                      "<stdin>")
    source, key = _split_npz_key(source, key)
    kind = detect_format(source, fmt, READ_FORMATS)
    try:
        info = os.stat(source)
    except OSError as err:
        raise PointsFileError(f"cannot read {source!r}: {err.strerror}") from None
    if stat.S_ISDIR(info.st_mode):
        raise PointsFileError(f"cannot read {source!r}: it is a folder")
    regular = stat.S_ISREG(info.st_mode)
    if info.st_size > MAX_INPUT_BYTES:
        raise PointsFileError(f"{source!r} is {info.st_size:,} bytes; at most "
                              f"{MAX_INPUT_BYTES:,}")
    try:
        if kind in ("npy", "npz", "ply"):
            with open(source, "rb") as handle:
                if regular:
                    return _check(_read_binary(handle, kind, info.st_size, source, key),
                                  source)
                raw = _read_bounded(handle, source)
            return _check(_read_binary(_io.BytesIO(raw), kind, len(raw), source, key), source)
        with open(source, encoding="utf-8-sig") as handle:
            rows = _newline_bound(source) if regular and kind in ("csv", "tsv") else None
            return _check(_read_text(handle, kind, source, rows), source)
    except OSError as err:
        raise PointsFileError(f"cannot read {source!r}: {err.strerror or err}") from None
    except UnicodeDecodeError as err:
        raise PointsFileError(f"{source!r} is not UTF-8 text ({err.reason} in a byte at "
                              "offset about " f"{err.start})") from None
    except MemoryError:
        raise PointsFileError(f"{source!r}: not enough memory to read it") from None


def _read_bounded(handle: IO[Any], source: str) -> Any:
    data = handle.read(MAX_INPUT_BYTES + 1)
    if len(data) > MAX_INPUT_BYTES:
        raise PointsFileError(f"{source}: more than {MAX_INPUT_BYTES:,} bytes of input")
    return data


def _newline_bound(source: str) -> int:
    """An upper bound on the rows of a text file (its line count), for preallocation."""
    count = 1
    with open(source, "rb") as handle:
        while block := handle.read(16 * 2**20):
            count += block.count(b"\n") + block.count(b"\r")
    return count


def column_names(path: str | os.PathLike[str], fmt: str | None = None) -> list[str] | None:
    """The names in the header row of a CSV/TSV file, or None (no header, another format,
    or standard input, which cannot be read twice).

    Writers take them back (``write_points(..., columns=...)``), so a table with columns
    ``a,b,c,d`` is refined into a table with the same header, not ``x0,x1,x2,x3``.

    Examples
    --------
    >>> import os, tempfile
    >>> path = os.path.join(tempfile.mkdtemp(), "p.csv")
    >>> _ = open(path, "w").write("time,height\\n0,1\\n1,3\\n")
    >>> column_names(path)
    ['time', 'height']
    """
    source = _path(path)
    fmt = _format(fmt)
    if source == "-":
        return None
    kind = detect_format(source, fmt, READ_FORMATS)
    if kind not in ("csv", "tsv"):
        return None
    try:
        with open(source, encoding="utf-8-sig") as handle:
            return TableReader(handle, "\t" if kind == "tsv" else "auto", source).read_header()
    except OSError as err:
        raise PointsFileError(f"cannot read {source!r}: {err.strerror or err}") from None
    except UnicodeDecodeError as err:
        raise PointsFileError(f"{source!r} is not UTF-8 text ({err.reason})") from None


def _read_text(stream: IO[str], kind: str, source: str, rows: int | None = None
               ) -> tuple[np.ndarray, bool | None]:
    if kind == "json":
        return read_json(_read_bounded(stream, source), source)
    if kind == "obj":
        return read_obj(stream, source)
    if kind in ("csv", "tsv"):
        delimiter = "\t" if kind == "tsv" else "auto"
        return TableReader(stream, delimiter, source, max_rows=rows).read(), None
    raise PointsFileError(f"cannot read format {kind!r} as text")


class _Prefixed:
    """A text stream with some lines already read from it put back in front."""

    def __init__(self, head: list[str], stream: IO[str]) -> None:
        self.head, self.stream = head, stream

    def readlines(self, hint: int = -1) -> list[str]:
        head, self.head = self.head, []
        return head + self.stream.readlines(hint) if head else self.stream.readlines(hint)

    def read(self, size: int = -1) -> str:
        head, self.head = "".join(self.head), []
        return head + self.stream.read(size if size < 0 else max(0, size - len(head)))

    def __iter__(self) -> Iterator[str]:
        yield from self.head
        self.head = []
        yield from self.stream


def _peek(buffer: Any, size: int = 8) -> bytes | None:
    """The first bytes of a binary stream, left unread; None where that is impossible."""
    if hasattr(buffer, "peek"):
        return bytes(buffer.peek(size)[:size])
    try:
        if buffer.seekable():
            where = buffer.tell()
            head = buffer.read(size)
            buffer.seek(where)
            return bytes(head)
    except (OSError, AttributeError, ValueError):
        pass
    return None


def _read_stdin(stream: IO[Any], fmt: str | None, key: str | None
                ) -> tuple[np.ndarray, bool | None]:
    source = "<stdin>"
    kind = detect_format("-", fmt, READ_FORMATS) if fmt else None
    buffer = getattr(stream, "buffer", None)
    magic = _peek(buffer) if kind is None and buffer is not None else None
    if kind in ("npy", "npz", "ply") or magic is not None:
        if kind is None and magic is not None:
            kind = ("npy" if magic.startswith(b"\x93NUMPY") else
                    "npz" if magic.startswith(b"PK\x03\x04") else
                    "ply" if magic.startswith(b"ply") else None)
        if kind is not None:
            raw = _read_bounded(buffer if buffer is not None else stream, source)
            if isinstance(raw, str):
                raise PointsFileError(f"{source}: {kind} data must be read as bytes")
            return _read_binary(_io.BytesIO(raw), kind, len(raw), source, key)
    try:
        head: list[str] = []
        while kind is None:
            line = stream.readline()
            if isinstance(line, bytes):
                line = line.decode("utf-8", errors="replace")
            head.append(line)
            stripped = line.lstrip("\ufeff \t\r\n")
            if not line or (stripped and not stripped.startswith("#")):
                kind = "json" if stripped[:1] in ("[", "{") else \
                    "obj" if stripped[:2] in ("v ", "l ") else "csv"
        return _read_text(_Prefixed(head, stream), kind, source)  # type: ignore[arg-type]
    except UnicodeDecodeError:
        raise PointsFileError(f"{source} is not UTF-8 text") from None


def _check(read: tuple[np.ndarray, bool | None], source: str
           ) -> tuple[np.ndarray, bool | None]:
    arr = read[0]
    if arr.ndim not in (2, 3):
        raise InvalidPointsError(
            f"{source}: points must form an (n, d) table or a (b, n, d) batch; got shape "
            f"{arr.shape}"
        )
    if arr.size == 0:
        raise InvalidPointsError(f"{source}: no points")
    if not _all_finite(arr):
        raise InvalidPointsError(f"{source}: points contain NaN or infinite values")
    return read


# writing -------------------------------------------------------------------------------

def write_points(
    path: str | os.PathLike[str],
    points: np.ndarray,
    fmt: str | None = None,
    *,
    control: np.ndarray | None = None,
    closed: bool | None = None,
    parameters: np.ndarray | None = None,
    columns: list[str] | None = None,
    stdout: IO[Any] | None = None,
    precision: int | None = None,
    progress: Callable[[int, int], None] | None = None,
    allow_nan: bool = False,
) -> None:
    """Write points in the format of the suffix (or ``fmt``); ``"-"`` is stdout.

    Text is streamed in chunks (memory: the array plus :data:`WRITE_OVERHEAD_BYTES`). A
    regular file is replaced only when the whole write succeeded (see
    :mod:`subdiv.core.atomic` for symlinks, FIFOs, devices and read-only files). NaN or
    infinite values are refused in every format before anything is written.

    Parameters
    ----------
    path : str or path
        Target file or ``"-"``.
    points : ndarray, shape (N, d) or (b, N, d)
        Batches need JSON, .npy, .npz, OBJ, PLY or SVG.
    control : ndarray, optional
        SVG only: the control polygon to draw beneath the curve.
    closed : bool, optional
        Whether the curve (every curve of a batch) closes, recorded in the format's own
        way: CSV, TSV and .npy repeat each curve's first point (row) at its end; JSON and
        .npz get a ``closed`` field; OBJ repeats the first index at the end of the ``l``
        line; PLY gets the edge from the last vertex back to the first; SVG draws a
        ``<polygon>``. None (the default) records nothing: the points as given, open
        polylines, no field. :func:`read_polygon` reads it back. With True the points are
        the polygon's vertices: a last point that repeats the first (in every curve of a
        batch) is that closing repeat, and is dropped (with its parameter) before writing,
        so every format reads back the same vertices.
    parameters : ndarray, optional
        CSV/TSV/JSON/.npz: the parameter of each point, written as an extra first
        column/key.
    allow_nan : bool
        Write NaN (as ``nan``) for values that are undetermined, e.g. limit tangents the
        stencil cannot reach; infinities are refused either way.
    columns : list of str, optional
        CSV/TSV header names (default x, y, z or x0, x1, ...).
    precision : int, optional
        Significant digits 1..17 for text formats, exactly as ``"%.{precision}g"``;
        default: the shortest text that reads back to the same float (Python's ``repr``).
    progress : callable, optional
        Called as ``progress(bytes_written, total_bytes_estimate)`` after each chunk of a
        text write (the CLI draws a bar with it when stderr is a terminal).

    Examples
    --------
    >>> import io as text_io
    >>> out = text_io.StringIO()
    >>> write_points("-", np.array([[0.5, 1.0]]), stdout=out)
    >>> out.getvalue()
    'x,y\\n0.5,1.0\\n'
    >>> out = text_io.StringIO()
    >>> write_points("-", np.array([[1 / 3, 2e-9]]), stdout=out, precision=3)
    >>> out.getvalue()
    'x,y\\n0.333,2e-09\\n'
    """
    try:
        raw = np.asarray(points)
    except (TypeError, ValueError):
        raw = None  # ragged: _numeric says so
    if raw is not None and raw.dtype.kind not in "iuf":
        raise InvalidPointsError(f"points must be numbers (integers or floats), not "
                                 f"{raw.dtype}")
    points = _numeric(points, "points", finite=False)  # NaN marks undetermined values
    precision = check_precision(precision)
    target = _path(path)
    fmt = _format(fmt)
    control = None if control is None else _numeric(control, "control")
    closed = None if closed is None else check_bool(closed, "closed", InvalidPointsError)
    if parameters is not None:
        parameters = _numeric(parameters, "parameters", ndims=(1,))
        if parameters.shape[0] != points.shape[-2]:
            raise InvalidPointsError(f"{parameters.shape[0]} parameters for "
                                     f"{points.shape[-2]} points")
    if columns is not None and (isinstance(columns, str) or not isinstance(columns, list | tuple)
                                or not all(isinstance(c, str) for c in columns)):
        raise PointsFileError(f"columns must be a list of names, got {columns!r}")
    if stdout is not None and not hasattr(stdout, "write"):
        raise PointsFileError(f"stdout must be a writable stream, got {type(stdout).__name__}")
    kind = detect_format(target, fmt) if target != "-" else \
        detect_format("-", fmt or "csv")
    if points.ndim not in (2, 3):
        raise InvalidPointsError(f"points must have shape (n, d) or (b, n, d); got "
                                 f"{points.shape}")
    if points.ndim == 3 and kind in ("csv", "tsv"):
        raise PointsFileError(f"a batch of {points.shape[0]} curves cannot be written as "
                              f"{kind}; use .json, .npy, .npz, .obj, .ply or .svg")
    if columns is not None and len(columns) != points.shape[-1]:
        raise PointsFileError(f"{len(columns)} column names for {points.shape[-1]} columns")
    if parameters is not None:
        parameters = np.asarray(parameters, dtype=np.float64).reshape(-1)
        if parameters.shape[0] != points.shape[-2]:
            raise PointsFileError(f"{parameters.shape[0]} parameters for "
                                  f"{points.shape[-2]} points")
    if closed and repeats_first(points):
        # the closing repeat given with closed=True: written once, in the format's own way,
        # not kept as a vertex (CSV and .npy would otherwise read it back as one more point
        # than JSON, .npz, OBJ and PLY do)
        points = points[..., :-1, :]
        if parameters is not None:
            parameters = parameters[:-1]
    # A .npy file replaced atomically is checked a chunk at a time as it is written (one
    # pass over memory instead of two; a refusal discards the unfinished temporary file).
    # Everything else, and anything written in place (stdout, FIFOs, devices), is checked
    # whole before the first byte goes out.
    checked_while_written = (kind == "npy" and target != "-"
                             and output_kind(target) == "replace"
                             and points.flags.c_contiguous)
    if not checked_while_written and not _writable_values(points, allow_nan):
        raise _not_finite(target)
    if parameters is not None and not _all_finite(parameters):
        raise _not_finite(target)
    if kind in ("npy", "npz"):
        _refuse_binary_to_terminal(target, kind, stdout)
    chunks = _chunks(kind, points, control, closed, parameters, columns, precision)
    with open_output(target, stdout) as handle:
        if kind == "npy" and (points.flags.c_contiguous or closed):
            # chunked writes, also to a pipe: np.save's tofile turns a closed pipe into an
            # OSError without errno ("N requested and M written"), not a BrokenPipeError
            _write_npy_checked(handle, np.ascontiguousarray(points), allow_nan, target,
                               bool(closed) and points.shape[-2] > 1)
        elif kind == "npy":
            np.save(handle, points, allow_pickle=False)
        elif kind == "npz":
            arrays = {"points": points}
            if parameters is not None:
                arrays["parameters"] = parameters
            if closed is not None:
                arrays["closed"] = np.array(closed)
            np.savez(handle, **arrays)  # type: ignore[arg-type]
        else:
            written = 0
            estimate = points.size * (24 if precision is None else precision + 8)
            for chunk in chunks:
                handle.write(chunk)
                written += len(chunk)
                if progress is not None:
                    progress(written, max(estimate, written))
            if progress is not None:  # the estimate was only that: end the bar at 100 %
                progress(written, written)


def _writable_values(values: np.ndarray, allow_nan: bool) -> bool:
    return _all_finite(values) or (allow_nan and not np.any(np.isinf(values)))


def _not_finite(target: str) -> InvalidPointsError:
    return InvalidPointsError(f"refusing to write NaN or infinite values to {target!r}; the "
                              "result overflowed or the input was not finite")


def _write_npy_checked(handle: IO[bytes], points: np.ndarray, allow_nan: bool,
                       target: str, closed: bool = False) -> None:
    """``np.save``'s bytes for a C-contiguous array, each chunk checked while in cache;
    ``closed`` writes each curve's first row again after its last (one more row)."""
    header = _io.BytesIO()
    data = np.lib.format.header_data_from_array_1_0(points)
    if closed:
        data["shape"] = (*points.shape[:-2], points.shape[-2] + 1, points.shape[-1])
    np.lib.format.write_array_header_1_0(header, data)
    handle.write(header.getvalue())
    step = max(1, CHUNK_BYTES // max(points.itemsize, 1))
    for curve in (points[None] if points.ndim == 2 else points) if closed else (points,):
        flat = curve.reshape(-1)
        for start in range(0, flat.size, step):
            part = flat[start:start + step]
            if not _writable_values(part, allow_nan):
                raise _not_finite(target)
            handle.write(memoryview(part).cast("B"))
        if closed:
            handle.write(memoryview(np.ascontiguousarray(curve[0])).cast("B"))


def _refuse_binary_to_terminal(target: str, kind: str, stdout: IO[Any] | None) -> None:
    if target != "-":
        return
    stream = stdout if stdout is not None else sys.stdout
    isatty = getattr(stream, "isatty", None)
    if isatty is not None and isatty():
        raise PointsFileError(f"refusing to write binary .{kind} data to a terminal; give a "
                              "file name with -o or redirect the output")
    if getattr(stream, "buffer", None) is None and isinstance(stream, _io.TextIOBase):
        raise PointsFileError(f"cannot write binary .{kind} data to a text stream; give a "
                              "file name with -o")


def _chunks(kind: str, points: np.ndarray, control: np.ndarray | None, closed: bool | None,
            parameters: np.ndarray | None, columns: list[str] | None,
            precision: int | None) -> Iterator[bytes]:
    d = points.shape[-1]
    names = columns or (["x", "y", "z"][:d] if d <= 3 else [f"x{i}" for i in range(d)])
    if kind in ("csv", "tsv"):
        delimiter = "," if kind == "csv" else "\t"
        # the parameter column is "t", unless a coordinate already has that name
        lead = "t" if "t" not in names else "parameter"
        header = names if parameters is None else [lead, *names]
        yield (delimiter.join(header) + "\n").encode("utf-8")
        yield from table_chunks(points, delimiter, precision=precision, leading=parameters)
        if closed and points.shape[0] > 1:  # the closing rule: the first row once more
            yield from table_chunks(points[:1], delimiter, precision=precision,
                                    leading=None if parameters is None else parameters[:1])
    elif kind == "json":
        yield from json_chunks(points, parameters, precision, closed)
    elif kind == "obj":
        yield from obj_chunks(points, bool(closed), precision)
    elif kind == "ply":
        yield from ply_chunks(points, bool(closed), precision)
    elif kind == "svg":
        yield render_svg(points, control, bool(closed)).encode("utf-8")
