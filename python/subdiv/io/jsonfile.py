"""JSON point files: ``[...]``, ``[[...], ...]`` or ``{"points": ..., "closed": ...}``.

Reading refuses everything that is not a list of numbers with the position it was found at;
writing streams the text ``json.dumps`` would give, a chunk at a time.

Examples
--------
>>> import numpy as np
>>> b"".join(json_chunks(np.array([[0.5, 1.0]]), None, None, closed=False))
b'{"points": [[0.5, 1.0]], "closed": false}\\n'
>>> read_json('{"points": [[0, 1], [2, 3]], "closed": true}', "<doc>")[1]
True
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator

import numpy as np

from subdiv.core.errors import PointsFileError
from subdiv.io.text import table_chunks

# Nothing here is public: these are the internals of subdiv.io, called by subdiv.io.points
# with arguments it has already checked. Users call subdiv.io.read_points / read_polygon
# and subdiv.io.write_points, which refuse bad input with SubdivError subclasses.
__all__: list[str] = []

MAX_JSON_DEPTH = 3
"""Deepest nesting of lists in a points file: a list of polygons of points."""


class _NumberRangeError(Exception):
    def __init__(self, literal: str) -> None:
        super().__init__(literal)
        self.literal = literal


def _json_number(literal: str) -> float:
    value = float(literal)  # a 400-digit integer gives inf here, not OverflowError
    if not math.isfinite(value):
        raise _NumberRangeError(literal)
    return value


def _position(text: str, index: int) -> str:
    line = text.count("\n", 0, index) + 1
    column = index - (text.rfind("\n", 0, index) + 1) + 1
    return f"line {line} column {column}"


def _first_too_deep(text: str, limit: int) -> int:
    depth, in_string, escaped = 0, False, False
    for index, char in enumerate(text):
        if in_string:
            if escaped:
                escaped = False
            elif char == "\\":
                escaped = True
            elif char == '"':
                in_string = False
        elif char == '"':
            in_string = True
        elif char in "[{":
            depth += 1
            if depth > limit:
                return index
        elif char in "]}":
            depth -= 1
    return 0


_JSON_KINDS = {bool: "true/false", str: "a string", type(None): "null", dict: "an object",
               list: "a list (ragged or too deeply nested points)"}


def read_json(text: str, source: str) -> tuple[np.ndarray, bool | None]:
    """The points of a JSON text, and its ``"closed"`` field (None when it has none)."""
    text = text.removeprefix("\ufeff")
    try:
        data = json.loads(text, parse_constant=_reject_constant, parse_int=_json_number,
                          parse_float=_json_number)
    except json.JSONDecodeError as err:
        raise PointsFileError(f"{source}: invalid JSON at line {err.lineno} column "
                              f"{err.colno}: {err.msg}") from None
    except _NumberRangeError as err:
        where = _position(text, max(text.find(err.literal), 0))
        shown = err.literal if len(err.literal) <= 24 else \
            f"{err.literal[:12]}...({len(err.literal)} characters)"
        raise PointsFileError(f"{source}: JSON number {shown} at {where} is beyond the "
                              "float64 range (about 1.8e308)") from None
    except RecursionError:
        where = _position(text, _first_too_deep(text, MAX_JSON_DEPTH + 1))
        raise PointsFileError(f"{source}: JSON nested too deeply (at {where}); points are "
                              f"lists nested at most {MAX_JSON_DEPTH} deep") from None
    except ValueError as err:  # a constant such as NaN, or an over-long integer literal
        raise PointsFileError(f"{source}: invalid JSON: {err}") from None
    closed = None
    if isinstance(data, dict):
        if "points" not in data:
            raise PointsFileError(f"{source}: a JSON object needs a 'points' key")
        closed = data.get("closed")
        if closed is not None and not isinstance(closed, bool):
            raise PointsFileError(f"{source}: \"closed\" must be true or false, got "
                                  f"{json.dumps(closed)[:40]}")
        data = data["points"]
    if not isinstance(data, list) or not data:
        raise PointsFileError(f"{source}: expected a non-empty list of points")
    try:
        cells = np.array(data, dtype=object)
    except (ValueError, TypeError, RecursionError):
        raise PointsFileError(f"{source}: points must be lists of numbers of equal length "
                              "(ragged data found)") from None
    if cells.ndim > MAX_JSON_DEPTH:
        raise PointsFileError(f"{source}: points nested {cells.ndim} deep; expected a list of "
                              "points or a list of polygons")
    flat = cells.reshape(-1)
    kinds = set(map(type, flat))
    if kinds - {float}:
        wrong = next(k for k in kinds if k is not float)
        first = next(i for i, v in enumerate(flat) if type(v) is wrong)
        where = np.unravel_index(first, cells.shape)
        raise PointsFileError(
            f"{source}: coordinate {list(map(int, where))} is "
            f"{_JSON_KINDS.get(wrong, wrong.__name__)}; coordinates must be numbers")
    return cells.astype(np.float64), closed


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not allowed in coordinates")


def _json_list(table: np.ndarray, precision: int | None, scalar: bool = False
               ) -> Iterator[bytes]:
    """``[a, b, ...]`` of a (n, d) table (rows as lists) or of a (n, 1) column (scalars)."""
    start, end = (", ", "") if scalar else (", [", "]")
    yield b"["
    first = True
    for chunk in table_chunks(table, ", ", row_start=start, row_end=end, precision=precision):
        yield chunk[2:] if first else chunk
        first = False
    yield b"]"


def json_chunks(points: np.ndarray, parameters: np.ndarray | None, precision: int | None,
                closed: bool | None = None) -> Iterator[bytes]:
    """The JSON ``json.dumps`` would give, without building it in memory.

    ``closed`` (when not None) is written as a ``"closed"`` field after the points.
    """
    yield b'{"points": '
    if points.ndim == 2:
        yield from _json_list(points, precision)
    else:
        yield b"["
        for k, curve in enumerate(points):
            if k:
                yield b", "
            yield from _json_list(curve, precision)
        yield b"]"
    if closed is not None:
        yield b', "closed": true' if closed else b', "closed": false'
    if parameters is not None:
        yield b', "parameters": '
        yield from _json_list(parameters.reshape(-1, 1), precision, scalar=True)
    yield b"}\n"
