"""Reading control polygons and writing results: CSV, TSV, JSON, .npy and SVG.

Reads accept one point per row (CSV/TSV/whitespace, an optional header line), JSON (a list
of points, a list of polygons, or an object with a ``"points"`` key), ``.npy`` arrays and
standard input (``"-"``). Writes go to a temporary file in the target folder that is renamed
into place only when complete, so a failure never leaves a partial file.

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
import json
import math
import os
import sys
import tempfile
from collections.abc import Iterator
from contextlib import contextmanager, suppress
from pathlib import Path
from typing import IO, Any

import numpy as np

from subdiv.core.errors import InvalidPointsError, PointsFileError

__all__ = ["FORMATS", "detect_format", "read_points", "render_svg", "write_points"]

FORMATS = ("csv", "tsv", "json", "npy", "svg")
READ_FORMATS = ("csv", "tsv", "json", "npy")
MAX_INPUT_BYTES = 1024**3
"""Largest input file accepted (1 GiB)."""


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
    if given:
        fmt = given.lower().lstrip(".")
    else:
        suffix = Path(os.fspath(path)).suffix.lower().lstrip(".")
        fmt = {"txt": "csv", "dat": "csv"}.get(suffix, suffix)
    if fmt not in allowed:
        raise PointsFileError(
            f"unknown format {fmt or '(no suffix)'!r} for {os.fspath(path)!r}; use one of "
            f"{', '.join(allowed)} (by suffix or --format)"
        )
    return fmt


# reading -------------------------------------------------------------------------------

def _parse_table(text: str, delimiter: str | None, source: str) -> np.ndarray:
    rows: list[list[float]] = []
    width = None
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        if delimiter is None:
            fields = line.replace(",", " ").replace("\t", " ").split()
        else:
            fields = [f.strip() for f in line.split(delimiter)]
        try:
            values = [float(f) for f in fields]
        except ValueError:
            if not rows and width is None:  # a header line
                width = len(fields)
                continue
            raise PointsFileError(
                f"{source}: line {lineno}: {line[:60]!r} is not a row of numbers"
            ) from None
        if width is None:
            width = len(values)
        if len(values) != width:
            raise PointsFileError(
                f"{source}: line {lineno} has {len(values)} values, expected {width} "
                "(every row must have the same number of coordinates)"
            )
        rows.append(values)
    if not rows:
        raise PointsFileError(f"{source}: no points found")
    return np.array(rows, dtype=np.float64)


def _from_json(text: str, source: str) -> np.ndarray:
    try:
        data = json.loads(text, parse_constant=_reject_constant)
    except (json.JSONDecodeError, ValueError) as err:
        raise PointsFileError(f"{source}: invalid JSON: {err}") from None
    if isinstance(data, dict):
        if "points" not in data:
            raise PointsFileError(f"{source}: a JSON object needs a 'points' key")
        data = data["points"]
    if not isinstance(data, list) or not data:
        raise PointsFileError(f"{source}: expected a non-empty list of points")
    try:
        arr = np.array(data, dtype=np.float64)
    except (ValueError, TypeError):
        raise PointsFileError(
            f"{source}: points must be lists of numbers of equal length (ragged or "
            "non-numeric data found)"
        ) from None
    return arr


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not allowed in coordinates")


def read_points(path: str | os.PathLike[str], fmt: str | None = None,
                stdin: IO[Any] | None = None) -> np.ndarray:
    """Read control points (n, d), or a batch (b, n, d) from JSON/.npy.

    Parameters
    ----------
    path : str or path
        A file, or ``"-"`` for standard input.
    fmt : str, optional
        ``csv``, ``tsv``, ``json`` or ``npy``; default from the suffix (stdin: sniffed,
        JSON when the text starts with ``[`` or ``{``, else a table).

    Raises
    ------
    PointsFileError
        Missing, unreadable or malformed files.
    InvalidPointsError
        Data that parse but are not usable points (NaN, inf, wrong shape).

    Examples
    --------
    >>> import io
    >>> read_points("-", stdin=io.StringIO("x,y\\n0,0\\n1,2\\n")).tolist()
    [[0.0, 0.0], [1.0, 2.0]]
    """
    source = os.fspath(path)
    if source == "-":
        stream = stdin if stdin is not None else sys.stdin
        if fmt == "npy":
            raw = stream.buffer.read() if hasattr(stream, "buffer") else stream.read()
            return _check(_load_npy(_io.BytesIO(raw), "<stdin>"), "<stdin>")
        text = stream.read()
        if isinstance(text, bytes):
            text = text.decode("utf-8", errors="replace")
        kind = fmt or ("json" if text.lstrip()[:1] in ("[", "{") else "csv")
        return _check(_decode(text, kind, "<stdin>"), "<stdin>")
    kind = detect_format(source, fmt, READ_FORMATS)
    try:
        size = os.path.getsize(source)
    except OSError as err:
        raise PointsFileError(f"cannot read {source!r}: {err.strerror}") from None
    if size > MAX_INPUT_BYTES:
        raise PointsFileError(f"{source!r} is {size:,} bytes; at most {MAX_INPUT_BYTES:,}")
    try:
        if kind == "npy":
            with open(source, "rb") as handle:
                return _check(_load_npy(handle, source), source)
        with open(source, encoding="utf-8") as handle:
            text = handle.read()
    except OSError as err:
        raise PointsFileError(f"cannot read {source!r}: {err.strerror}") from None
    except UnicodeDecodeError:
        raise PointsFileError(f"{source!r} is not UTF-8 text") from None
    return _check(_decode(text, kind, source), source)


def _load_npy(handle: IO[bytes], source: str) -> np.ndarray:
    try:
        arr = np.load(handle, allow_pickle=False)
    except (ValueError, OSError, EOFError) as err:
        raise PointsFileError(f"{source}: not a valid .npy file ({err})") from None
    if not isinstance(arr, np.ndarray) or arr.dtype.kind not in "iuf":
        raise PointsFileError(f"{source}: .npy data must be a numeric array")
    return arr.astype(np.float64)


def _decode(text: str, kind: str, source: str) -> np.ndarray:
    if kind == "json":
        return _from_json(text, source)
    if kind == "tsv":
        return _parse_table(text, "\t", source)
    if kind == "csv":
        delimiter = "," if "," in text else None
        return _parse_table(text, delimiter, source)
    raise PointsFileError(f"cannot read format {kind!r}")


def _check(arr: np.ndarray, source: str) -> np.ndarray:
    if arr.ndim not in (2, 3):
        raise InvalidPointsError(
            f"{source}: points must form an (n, d) table or a (b, n, d) batch; got shape "
            f"{arr.shape}"
        )
    if arr.size == 0:
        raise InvalidPointsError(f"{source}: no points")
    if not np.all(np.isfinite(arr)):
        raise InvalidPointsError(f"{source}: points contain NaN or infinite values")
    return arr


# writing -------------------------------------------------------------------------------

@contextmanager
def atomic_writer(path: str | os.PathLike[str], binary: bool = False) -> Iterator[IO[Any]]:
    """Open a temporary file beside ``path``; rename it onto ``path`` only on success."""
    target = Path(os.fspath(path))
    folder = target.parent if str(target.parent) else Path(".")
    if not folder.is_dir():
        raise PointsFileError(f"output folder {str(folder)!r} does not exist")
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp's 0600 is for the temporary name only
    try:
        with os.fdopen(fd, "wb" if binary else "w", encoding=None if binary else "utf-8",
                       newline=None if binary else "") as handle:
            yield handle
        os.replace(tmp, target)
    except BaseException:
        with suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def _format_float(x: float) -> str:
    return repr(float(x))


def _table_text(points: np.ndarray, delimiter: str, header: list[str] | None) -> str:
    lines = []
    if header:
        lines.append(delimiter.join(header))
    for row in points:
        lines.append(delimiter.join(_format_float(v) for v in row))
    return "\n".join(lines) + "\n"


def render_svg(curves: np.ndarray, control: np.ndarray | None = None, closed: bool = True,
               size: int = 800, stroke: str = "#1f4e9c") -> str:
    """An SVG document drawing each curve as a polyline (first two coordinates).

    ``control`` (optional) is drawn as a dashed grey polygon with its vertices marked.
    One-dimensional data are drawn against the point index.

    Examples
    --------
    >>> svg = render_svg(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]))
    >>> svg.count("<polygon"), svg.rstrip().endswith("</svg>")
    (1, True)
    """
    batch = curves if curves.ndim == 3 else curves[None]
    ctrl = None if control is None else (control if control.ndim == 3 else control[None])

    def planar(arr: np.ndarray) -> np.ndarray:
        if arr.shape[-1] >= 2:
            return arr[..., :2]
        idx = np.linspace(0.0, 1.0, arr.shape[-2]) * max(1.0, float(np.ptp(arr)) or 1.0)
        return np.stack([np.broadcast_to(idx, arr.shape[:-1]), arr[..., 0]], axis=-1)

    shapes = [planar(batch)] + ([planar(ctrl)] if ctrl is not None else [])
    stacked = np.concatenate([s.reshape(-1, 2) for s in shapes])
    lo, hi = stacked.min(axis=0), stacked.max(axis=0)
    span = float(max(hi[0] - lo[0], hi[1] - lo[1])) or 1.0
    margin = 0.05 * span
    scale = size / (span + 2 * margin)

    def coords(poly: np.ndarray) -> str:
        x = (poly[:, 0] - lo[0] + margin) * scale
        y = (hi[1] - poly[:, 1] + margin) * scale  # SVG's y axis points down
        return " ".join(f"{a:.3f},{b:.3f}" for a, b in zip(x, y, strict=True))

    width = (float(hi[0] - lo[0]) + 2 * margin) * scale
    height = (float(hi[1] - lo[1]) + 2 * margin) * scale
    tag = "polygon" if closed else "polyline"
    parts = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height:.0f}" '
        f'viewBox="0 0 {width:.3f} {height:.3f}">',
    ]
    if ctrl is not None:
        for poly in planar(ctrl):
            parts.append(f'<{tag} points="{coords(poly)}" fill="none" stroke="#888888" '
                         'stroke-width="1" stroke-dasharray="4 3"/>')
            for pt in coords(poly).split():
                x, y = pt.split(",")
                parts.append(f'<circle cx="{x}" cy="{y}" r="3" fill="#888888"/>')
    for poly in planar(batch):
        parts.append(f'<{tag} points="{coords(poly)}" fill="none" stroke="{stroke}" '
                     'stroke-width="1.5"/>')
    parts.append("</svg>")
    return "\n".join(parts) + "\n"


def write_points(
    path: str | os.PathLike[str],
    points: np.ndarray,
    fmt: str | None = None,
    *,
    control: np.ndarray | None = None,
    closed: bool = True,
    parameters: np.ndarray | None = None,
    columns: list[str] | None = None,
    stdout: IO[str] | None = None,
) -> None:
    """Write points atomically in the format of the suffix (or ``fmt``); ``"-"`` is stdout.

    Parameters
    ----------
    path : str or path
        Target file or ``"-"``.
    points : ndarray, shape (N, d) or (b, N, d)
        Batches need JSON, .npy or SVG.
    control : ndarray, optional
        SVG only: the control polygon to draw beneath the curve.
    parameters : ndarray, optional
        CSV/TSV/JSON: the parameter of each point, written as an extra first column/key.
    columns : list of str, optional
        CSV/TSV header names (default x, y, z or x0, x1, ...).

    Examples
    --------
    >>> import io as text_io
    >>> out = text_io.StringIO()
    >>> write_points("-", np.array([[0.5, 1.0]]), stdout=out)
    >>> out.getvalue()
    'x,y\\n0.5,1.0\\n'
    """
    points = np.asarray(points, dtype=np.float64)
    target = os.fspath(path)
    kind = detect_format(target, fmt) if target != "-" else (fmt or "csv")
    if kind not in FORMATS:
        raise PointsFileError(f"unknown format {kind!r}; use one of {', '.join(FORMATS)}")
    if points.ndim == 3 and kind in ("csv", "tsv"):
        raise PointsFileError(f"a batch of {points.shape[0]} curves cannot be written as "
                              f"{kind}; use .json, .npy or .svg")
    if kind == "npy":
        if target == "-":
            raise PointsFileError("cannot write .npy to standard output; give a file name")
        with atomic_writer(target, binary=True) as handle:
            np.save(handle, points, allow_pickle=False)
        return
    if columns is not None and len(columns) != points.shape[-1]:
        raise PointsFileError(f"{len(columns)} column names for {points.shape[-1]} columns")
    text = _render_text(points, kind, control, closed, parameters, columns)
    if target == "-":
        (stdout or sys.stdout).write(text)
        return
    with atomic_writer(target) as handle:
        handle.write(text)


def _render_text(points: np.ndarray, kind: str, control: np.ndarray | None, closed: bool,
                 parameters: np.ndarray | None, columns: list[str] | None = None) -> str:
    d = points.shape[-1]
    names = columns or (["x", "y", "z"][:d] if d <= 3 else [f"x{i}" for i in range(d)])
    if kind in ("csv", "tsv"):
        delimiter = "," if kind == "csv" else "\t"
        table = points if parameters is None else np.column_stack([parameters, points])
        header = names if parameters is None else ["t", *names]
        return _table_text(table, delimiter, header)
    if kind == "json":
        payload: dict[str, Any] = {"points": points.tolist()}
        if parameters is not None:
            payload["parameters"] = [float(p) for p in parameters]
        _assert_finite_json(payload)
        return json.dumps(payload) + "\n"
    return render_svg(points, control, closed)


def _assert_finite_json(payload: dict[str, Any]) -> None:
    flat = np.asarray(payload["points"], dtype=np.float64)
    if not np.all(np.isfinite(flat)):
        raise InvalidPointsError("refusing to write NaN or infinite coordinates to JSON")
    if "parameters" in payload and not all(math.isfinite(p) for p in payload["parameters"]):
        raise InvalidPointsError("refusing to write NaN or infinite parameters to JSON")
