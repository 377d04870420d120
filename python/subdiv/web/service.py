"""What the designer computes, without any web framework: one request shape, bounded work.

Every endpoint of :mod:`subdiv.web.api` reads the same JSON object (:func:`parse_request`),
resolves the scheme it names (:func:`resolve`), and calls one function here. The results
are the ``to_dict()`` forms the CLI prints with ``--json``. Expensive results are cached
per scheme, i.e. per exact mask and label (the mask of ``w=1/16`` and of ``w=0.0625`` is
the same exact mask, so they share one entry).

Bounds. A request body is at most :data:`MAX_BODY_BYTES`; it names at most
:data:`MAX_POINTS` control points and a mask of at most :data:`MAX_MASK_LENGTH`
coefficients; a refinement may produce at most :data:`WEB_MEMORY_LIMIT` bytes (the
library's memory budget); the joint-spectral-radius search gets :data:`WEB_JSR_BUDGET`.
Who runs this work, and under which time and memory limits, is :mod:`subdiv.web.jobs`.

Examples
--------
>>> request = parse_request(b'{"scheme": "four-point", "params": {"w": "1/16"}, '
...                         b'"points": [[0, 0], [1, 0], [1, 1], [0, 1]], "levels": 1}')
>>> refine_curve(request)["count"]
8
>>> analyze(request)["certificate"]["smoothness"]
1
"""

from __future__ import annotations

import functools
import io as text_io
import json
import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from subdiv.analysis.jsr import JSRBudget
from subdiv.analysis.norms import DEFAULT_LMAX, certify, check_lmax
from subdiv.analysis.ranges import RangeError, one_parameter_ranges, two_parameter_regions
from subdiv.analysis.regularity import exact_grid, hoelder_regularity, regularity_sweep
from subdiv.analysis.reproduction import reproduction_report
from subdiv.analysis.shape import check as shape_check
from subdiv.analysis.shape import verify as shape_verify
from subdiv.analysis.symbols import analyse_symbol
from subdiv.core.catalog import entries, entry
from subdiv.core.convergence import check_mask, convergence_note
from subdiv.core.errors import InvalidPointsError, ParameterError, ParseError, SubdivError
from subdiv.core.parse import to_text
from subdiv.core.scheme import Scheme
from subdiv.io import read_polygon, write_points
from subdiv.refinement.refine import refine, validate_points

__all__ = [
    "MAX_BODY_BYTES",
    "MAX_MASK_LENGTH",
    "MAX_POINTS",
    "MAX_TEXT_POINTS",
    "WEB_JSR_BUDGET",
    "WEB_MEMORY_LIMIT",
    "DesignRequest",
    "RequestError",
    "analyze",
    "comb_permission",
    "import_points",
    "parse_request",
    "regularity",
    "resolve",
    "scheme_list",
    "stencil",
    "sweep_header",
    "sweep_point",
    "uv_map",
]

MAX_BODY_BYTES = 4 * 2**20
"""Largest request body accepted (bytes)."""
MAX_POINTS = 100_000
"""Most control points in one request."""
MAX_MASK_LENGTH = 256
"""Most coefficients of a typed mask (the catalogue's longest masks stay below this)."""
MAX_MASK_TEXT = 4_000
"""Longest typed mask text (characters)."""
MAX_PARAMETERS = 2
"""The designer draws one slider per free parameter, and a map for at most two."""
MAX_TEXT_POINTS = 2**18
"""Most refined points sent as JSON, CSV or SVG text (``"format": "f64"`` has no such cap:
a 10^6-point curve is 16 MiB of floats and arrives in well under a second)."""
WEB_MEMORY_LIMIT = 32 * 2**20
"""Memory budget of one refinement (bytes): about a million planar points."""
WEB_JSR_BUDGET = JSRBudget(max_length=12, max_time=5.0)
"""Joint-spectral-radius budget of one alpha (the CLI's default allows 20 s)."""
SWEEP_JSR_BUDGET = JSRBudget(max_length=12, max_time=2.0, max_vertices=120, candidates=2)
"""Budget per point of an alpha(t) sweep."""
MAX_SWEEP_POINTS = 201
MAX_MAP_POINTS = 61 * 61
MAX_IMPORT_BYTES = 2 * 2**20
FIELDS = ("scheme", "mask", "mask_params", "arity", "offset", "params", "points", "levels",
          "closed", "boundary", "lmax", "regularity", "over", "count", "grid", "format",
          "text")
DEFAULT_VALUES = {
    # Starting values of the sliders: the special cases each entry's notes name.
    "wang-li-2018": {"t": "1/2"},          # C^3 (Wang & Li 2018)
    "tan-wang-shi-2017": {"u": "1", "v": "0"},  # scheme (5), shape preserving
    "four-point": {"w": "1/16"},           # the Dubuc scheme
    "six-point": {"w": "3/256"},           # the Deslauriers-Dubuc six-point scheme
    "cao-tan-2013": {"v": "1"},            # the Cao-Tan case (u, v) = (0, 1)
    "ternary-four-point": {"mu": "1/11"},  # inside the stated C^2 range 1/15 < mu < 1/9
}


class RequestError(SubdivError):
    """A request the designer's API cannot use: malformed JSON, a wrong field, too large.

    ``status`` is the HTTP status the API answers with (a 4xx).
    """

    def __init__(self, message: str, status: int = 400) -> None:
        super().__init__(message)
        self.status = status


@dataclass(frozen=True)
class DesignRequest:
    """The one request shape of every endpoint (see ``docs/web.md``)."""

    scheme: str | None = None
    mask: str | None = None
    mask_params: tuple[str, ...] = ()
    arity: int = 2
    offset: int | None = None
    params: tuple[tuple[str, Any], ...] = ()
    points: tuple[tuple[float, ...], ...] | None = None
    levels: int = 5
    closed: bool = True
    boundary: str = "reflect"
    lmax: int | None = None
    regularity: bool = True
    over: tuple[str, ...] = ()
    count: int = 36
    grid: tuple[int, int] = (41, 21)
    format: str = "json"
    text: str | None = None


def _reject_constant(name: str) -> float:
    raise RequestError(f"{name} is not a number JSON allows; send finite numbers")


def _int_field(data: dict[str, Any], key: str, default: int, lo: int, hi: int) -> int:
    value = data.get(key, default)
    if isinstance(value, bool) or not isinstance(value, int):
        raise RequestError(f'"{key}" must be an integer {lo}..{hi}, got {value!r}')
    if not lo <= value <= hi:
        raise RequestError(f'"{key}" must be {lo}..{hi}, got {value}')
    return value


def _param_value(name: str, value: Any) -> Any:
    if isinstance(value, bool) or not isinstance(value, str | int | float):
        raise RequestError(f'parameter "{name}" must be text such as "1/16" or a number, '
                           f"got {value!r}")
    if isinstance(value, float) and not math.isfinite(value):
        raise RequestError(f'parameter "{name}" must be finite, got {value!r}')
    if isinstance(value, str) and len(value) > 200:
        raise RequestError(f'parameter "{name}" is {len(value)} characters; at most 200')
    return value


def _points_field(value: Any) -> tuple[tuple[float, ...], ...]:
    if not isinstance(value, list) or not value:
        raise RequestError('"points" must be a non-empty list of [x, y] pairs')
    if len(value) > MAX_POINTS:
        raise RequestError(f'"points" has {len(value):,} points; at most {MAX_POINTS:,} '
                           "per request", status=413)
    rows = []
    width = None
    for i, row in enumerate(value):
        if not isinstance(row, list) or not 1 <= len(row) <= 3 or not all(
                isinstance(x, int | float) and not isinstance(x, bool) for x in row):
            raise RequestError(f'"points"[{i}] must be a list of 1 to 3 numbers, got '
                               f"{str(row)[:60]}")
        if width is None:
            width = len(row)
        elif len(row) != width:
            raise RequestError(f'"points"[{i}] has {len(row)} coordinates, the first point '
                               f"{width}; all points need the same number")
        try:
            rows.append(tuple(float(x) for x in row))
        except OverflowError:  # an integer such as 2**1024: beyond every float
            raise InvalidPointsError(f'"points"[{i}] has a number too large for a float '
                                     "(at most about 1.8e308); points must be finite "
                                     "numbers") from None
    arr = np.asarray(rows, dtype=np.float64)
    if not np.all(np.isfinite(arr)):
        raise InvalidPointsError("points must be finite numbers")
    return tuple(rows)


def parse_request(body: bytes | str | dict[str, Any]) -> DesignRequest:
    """Check a request body (JSON text or an already decoded object) field by field.

    Raises
    ------
    RequestError
        Malformed JSON, an unknown field, a field of the wrong type or out of range, a body
        over :data:`MAX_BODY_BYTES` (status 413).

    Examples
    --------
    >>> parse_request('{"mask": "[1, 3, 3, 1]/4", "levels": 3}').levels
    3
    >>> parse_request('{"levels": 3,}')
    Traceback (most recent call last):
    ...
    subdiv.web.service.RequestError: the request body is not valid JSON: Expecting property ...
    """
    if isinstance(body, bytes | str):
        if len(body) > MAX_BODY_BYTES:
            raise RequestError(f"the request body is {len(body):,} bytes; at most "
                               f"{MAX_BODY_BYTES:,} accepted", status=413)
        try:
            data = json.loads(body or b"{}", parse_constant=_reject_constant)
        except RequestError:
            raise
        except RecursionError:
            raise RequestError("the request body is nested too deeply") from None
        except (ValueError, UnicodeDecodeError) as err:
            raise RequestError(f"the request body is not valid JSON: {err}") from None
    else:
        data = body
    if not isinstance(data, dict):
        raise RequestError("the request body must be a JSON object such as "
                           '{"scheme": "chaikin", "points": [[0, 0], [1, 0], [1, 1]]}')
    unknown = sorted(set(data) - set(FIELDS))
    if unknown:
        raise RequestError(f"unknown field(s) {unknown}; allowed: {', '.join(FIELDS)}")
    name, mask = data.get("scheme"), data.get("mask")
    if name is not None and not isinstance(name, str):
        raise RequestError(f'"scheme" must be a catalogue name, got {name!r}')
    if mask is not None and not isinstance(mask, str):
        raise RequestError(f'"mask" must be text such as "[1, 3, 3, 1]/4", got {mask!r}')
    if mask is not None and len(mask) > MAX_MASK_TEXT:
        raise RequestError(f'"mask" is {len(mask):,} characters; at most {MAX_MASK_TEXT:,}')
    if name is not None and mask is not None:
        raise RequestError('give "scheme" or "mask", not both')
    mask_params = data.get("mask_params", ())
    if isinstance(mask_params, str):
        mask_params = [p.strip() for p in mask_params.split(",") if p.strip()]
    if not isinstance(mask_params, list | tuple) or not all(
            isinstance(p, str) for p in mask_params):
        raise RequestError('"mask_params" must be names such as "w" or ["u", "v"]')
    params = data.get("params", {})
    if not isinstance(params, dict):
        raise RequestError('"params" must be an object such as {"w": "1/16"}')
    offset = data.get("offset")
    if offset is not None:
        offset = _int_field(data, "offset", 0, -10_000, 10_000)
    closed = data.get("closed", True)
    if not isinstance(closed, bool):
        raise RequestError(f'"closed" must be true or false, got {closed!r}')
    want_regularity = data.get("regularity", True)
    if not isinstance(want_regularity, bool):
        raise RequestError(f'"regularity" must be true or false, got {want_regularity!r}')
    boundary = data.get("boundary", "reflect")
    if not isinstance(boundary, str):
        raise RequestError(f'"boundary" must be text, got {boundary!r}')
    over = data.get("over", ())
    if isinstance(over, str):
        over = [p.strip() for p in over.split(",") if p.strip()]
    if not isinstance(over, list | tuple) or not all(isinstance(p, str) for p in over):
        raise RequestError('"over" must be a parameter name or a list of two')
    grid = data.get("grid", [41, 21])
    if (not isinstance(grid, list) or len(grid) != 2 or not all(
            isinstance(g, int) and not isinstance(g, bool) and 2 <= g <= 61 for g in grid)):
        raise RequestError(f'"grid" must be two integers 2..61 such as [41, 21], got {grid!r}')
    fmt = data.get("format", "json")
    if fmt not in ("json", "csv", "svg", "f64"):
        raise RequestError(f'"format" must be "json", "csv", "svg" or "f64", got {fmt!r}')
    text = data.get("text")
    if text is not None and (not isinstance(text, str) or len(text) > MAX_IMPORT_BYTES):
        raise RequestError(f'"text" must be the file text, at most {MAX_IMPORT_BYTES:,} '
                           "characters")
    points = data.get("points")
    return DesignRequest(
        scheme=name, mask=mask, mask_params=tuple(mask_params),
        arity=_int_field(data, "arity", 2, 2, 9), offset=offset,
        params=tuple(sorted((str(k), _param_value(str(k), v)) for k, v in params.items())),
        points=None if points is None else _points_field(points),
        levels=_int_field(data, "levels", 5, 0, 64), closed=closed, boundary=boundary,
        lmax=(None if data.get("lmax") is None  # None: the arity's default
              else _int_field(data, "lmax", DEFAULT_LMAX, 1, 64)),
        regularity=want_regularity, over=tuple(over),
        count=_int_field(data, "count", 36, 2, MAX_SWEEP_POINTS), grid=(grid[0], grid[1]),
        format=fmt, text=text)


# ---------------------------------------------------------------------------------------
# schemes


@functools.lru_cache(maxsize=256)
def _family(name: str | None, mask: str | None, mask_params: tuple[str, ...], arity: int,
            offset: int | None, options: tuple[tuple[str, Any], ...],
            declared: tuple[str, ...]) -> Scheme:
    """The scheme with its free parameters still free (integer options bound)."""
    if mask is not None:
        names = sorted(set(mask_params) | set(declared))
        try:
            family = Scheme.from_mask(mask, offset=offset, arity=arity, params=names,
                                      name="custom")
        except ParseError as err:  # say which field the column refers to
            raise ParseError(f"mask: {err}") from None
        if len(family.mask) > MAX_MASK_LENGTH:
            raise RequestError(f"the mask has {len(family.mask)} coefficients; the designer "
                               f"takes at most {MAX_MASK_LENGTH}")
    else:
        assert name is not None
        family = entry(name).make(**dict(options))
    if len(family.parameters) > MAX_PARAMETERS:
        raise ParameterError(f"the scheme has {len(family.parameters)} free parameters "
                             f"{list(family.parameters)}; the designer takes at most "
                             f"{MAX_PARAMETERS}")
    return family


def _window_text(x: float) -> str:
    """A short exact decimal for a window end (slider ends, sweep grids)."""
    return f"{x:.4g}"


@functools.lru_cache(maxsize=256)
def windows(family: Scheme) -> dict[str, tuple[float, float]]:
    """The sweep window of each free parameter: where its sliders and sweeps range.

    One parameter: the window :func:`.ranges.one_parameter_ranges` scans, the exact
    C^0 set of the norm criterion padded by half its width. Two: the window of
    :func:`.ranges.two_parameter_regions`, the C^0 polygon padded by a tenth. Rounded
    outward to four significant digits.

    Examples
    --------
    >>> from subdiv.core.catalog import scheme
    >>> windows(scheme("four-point"))
    {'w': (-0.75, 0.75)}
    """
    names = family.parameters
    if not names:
        return {}
    try:
        if len(names) == 1:
            win: tuple[Any, ...] = (one_parameter_ranges(family.mask, names[0], lmax=1,
                                                         nmax=0).window,)
        else:
            win = two_parameter_regions(family.mask, (names[0], names[1]), lmax=1,
                                        grid=(2, 2)).window
    except RangeError:  # the sum rules fail generically: no C^0 set to start from
        win = tuple((-10.0, 10.0) for _ in names)
    out = {}
    for name, (lo, hi) in zip(names, win, strict=True):
        lo_r, hi_r = float(_window_text(lo)), float(_window_text(hi))
        lo_r = lo_r if lo_r <= lo else lo_r - abs(lo_r) * 1e-3 - 1e-4
        hi_r = hi_r if hi_r >= hi else hi_r + abs(hi_r) * 1e-3 + 1e-4
        out[name] = (float(_window_text(lo_r)), float(_window_text(hi_r)))
    return out


def _value_float(value: Any) -> float:
    from subdiv.core.mask import exact_value

    return float(exact_value(value))


def _check_request(request: Any) -> None:
    if not isinstance(request, DesignRequest):
        raise RequestError(f"expected a DesignRequest (parse_request(body)), got "
                           f"{type(request).__name__}")


def resolve(request: DesignRequest, bind: bool = True) -> tuple[Scheme, Scheme]:
    """``(family, scheme)``: the named or typed scheme, free and with ``params`` bound.

    Every value must lie in the parameter's window (:func:`windows`); integer options
    (``n``, ``degree``, ``arity`` of a catalogue family) go in ``params`` too.

    Examples
    --------
    >>> family, bound = resolve(parse_request({"scheme": "four-point",
    ...                                        "params": {"w": "1/16"}}))
    >>> family.parameters, bound.label
    (('w',), 'four-point(w=1/16)')
    """
    _check_request(request)
    if (request.scheme is None) == (request.mask is None):
        raise RequestError('give "scheme" (a catalogue name) or "mask" (text such as '
                           '"[1, 3, 3, 1]/4"), exactly one')
    params = dict(request.params)
    options: tuple[tuple[str, Any], ...] = ()
    if request.scheme is not None:
        option_names = {o.name for o in entry(request.scheme).options}
        options = tuple((k, v) for k, v in request.params if k in option_names)
        for k, _ in options:
            params.pop(k)
    family = _family(request.scheme, request.mask, request.mask_params, request.arity,
                     request.offset, options,
                     tuple(sorted(params)) if request.mask is not None else ())
    unknown = sorted(set(params) - set(family.parameters))
    if unknown:
        raise ParameterError(f"{family.label} has no parameter(s) {unknown}; its free "
                             f"parameters are {list(family.parameters) or 'none'}")
    if not bind:
        return family, family
    missing = [p for p in family.parameters if p not in params]
    win = windows(family) if family.parameters else {}
    if missing:
        hint = ", ".join(f'"{p}" in [{win[p][0]:g}, {win[p][1]:g}]' for p in missing)
        raise ParameterError(f"bind the free parameter(s) of {family.label}: give params "
                             f"{hint}")
    scheme = _bind(family, tuple(sorted(params.items())))
    return family, scheme


@functools.lru_cache(maxsize=1024)
def _bind(family: Scheme, params: tuple[tuple[str, Any], ...]) -> Scheme:
    """``family`` with ``params`` bound, each checked against its window (memoised: a
    dragged point re-sends the same values many times)."""
    win = windows(family) if family.parameters else {}
    for name, value in params:
        x = _value_float(value)
        lo, hi = win[name]
        if not lo <= x <= hi:
            # a scheme certified not to converge says so in the words of `subdiv refine`
            bound = family.bind(dict(params))
            verdict = check_mask(bound.mask)
            said = f"{convergence_note(verdict, bound.label)}; " \
                if verdict.status == "divergent" else ""
            raise ParameterError(
                f"{said}{name}={value} is outside the window [{lo:g}, {hi:g}] of "
                f"{family.label} (the norm criterion's C^0 set, padded); choose a value "
                "inside it")
    return family.bind(dict(params)) if params else family


def _options_of(name: str) -> list[dict[str, Any]]:
    return [{"name": o.name, "default": o.default, "minimum": o.minimum,
             "maximum": o.maximum, "note": o.note} for o in entry(name).options]


@functools.lru_cache(maxsize=1)
def scheme_list() -> list[dict[str, Any]]:
    """The catalogue as ``subdiv schemes --json`` lists it, plus what the page needs.

    Extra keys: ``free`` (the free parameters), ``options`` (integer options with their
    ranges) and ``defaults`` (the sliders' starting values). Windows come from
    :func:`stencil`, computed on first use of a scheme.

    Examples
    --------
    >>> rows = scheme_list()
    >>> rows[0]["name"], rows[0]["free"], rows[0]["defaults"]
    ('wang-li-2018', ['t'], {'t': '1/2'})
    """
    rows = []
    for e in entries():
        built = e.make()
        params = [p for p, _ in e.parameters] or list(built.parameters)
        options = [f"{o.name}={o.default}" for o in e.options]
        rows.append({
            "name": e.name,
            "arity": "any" if any(o.name == "arity" for o in e.options) else built.arity,
            "parameters": params + options,
            "aliases": list(e.aliases),
            "citation": e.citation,
            "description": e.description,
            "default": e.default_values(),
            "free": list(built.parameters),
            "notes": dict(e.parameters),
            "options": _options_of(e.name),
            "defaults": dict(DEFAULT_VALUES.get(e.name, {})),
        })
    return rows


def stencil(request: DesignRequest) -> dict[str, Any]:
    """What the page refines with: the bound mask in floats, its arity, start and shift.

    Also the exact coefficients, the free parameters with their windows and defaults.
    ``params`` may be omitted: the scheme's default values (or each window's middle) are
    used, and echoed in ``params``.

    Examples
    --------
    >>> s = stencil(parse_request({"scheme": "chaikin"}))
    >>> s["coefficients"], s["start"], s["arity"]
    (['1/4', '3/4', '3/4', '1/4'], -2, 2)
    """
    _check_request(request)
    family, _ = resolve(request, bind=False)
    win = windows(family)
    given = dict(request.params)
    defaults = DEFAULT_VALUES.get(request.scheme or "", {})
    if request.scheme is not None:
        defaults = DEFAULT_VALUES.get(entry(request.scheme).name, {})
    values: dict[str, Any] = {}
    for p in family.parameters:
        if p in given:
            values[p] = given[p]
        elif p in defaults:
            values[p] = defaults[p]
        else:
            lo, hi = win[p]
            values[p] = "0" if lo <= 0 <= hi else _window_text((lo + hi) / 2)
    options = {k: v for k, v in given.items() if k not in family.parameters}
    _, scheme = resolve(replace(request, params=tuple(sorted({**options, **values}.items()))))
    mask = scheme.mask
    return {
        "scheme": scheme.label,
        "arity": mask.arity,
        "start": mask.start,
        "coefficients": [to_text(c) for c in mask.coefficients],
        "float_coefficients": [float(c) for c in mask.to_numpy()],
        "grid_shift": float(mask.grid_shift()),
        "interpolatory": scheme.is_interpolatory,
        "free": [{"name": p, "value": str(values[p]), "window": list(win[p]),
                  "note": dict(scheme.parameter_notes).get(p, "")}
                 for p in family.parameters],
        "params": {k: str(v) for k, v in {**options, **values}.items()},
        "warnings": _warnings(scheme),
    }


def _warnings(scheme: Scheme) -> list[str]:
    """What ``subdiv refine`` warns for this bound scheme (it does not converge, or its
    convergence is not certified), as a list; the check is cached per scheme."""
    note = convergence_note(check_mask(scheme.mask), scheme.label)
    return [note] if note else []


# ---------------------------------------------------------------------------------------
# curves


def _points(request: DesignRequest) -> np.ndarray:
    if request.points is None:
        raise RequestError('give the control polygon as "points": [[x, y], ...]')
    return validate_points(np.asarray(request.points, dtype=np.float64))


def refine_curve(request: DesignRequest) -> dict[str, Any] | str | bytes:
    """The refined curve: ``{"points", "parameters"}`` as ``subdiv refine --format json
    --parameters`` writes it, plus ``scheme``, ``levels``, ``closed``, ``count`` and
    ``warnings`` (the lines ``subdiv refine`` warns: the scheme does not converge, or its
    convergence is not certified).

    With ``"format": "csv"`` or ``"svg"`` the file text ``subdiv refine`` writes instead
    (the SVG draws the control polygon beneath the curve); with ``"f64"`` the points as
    little-endian float64 bytes, row by row (no float-to-text conversion: the fast path
    for a client that draws the curve).
    """
    _, scheme = resolve(request)
    points = _points(request)
    curve, params = refine(scheme, points, request.levels, closed=request.closed,
                           boundary=request.boundary, return_parameters=True,
                           memory_limit=WEB_MEMORY_LIMIT)
    if request.format == "f64":
        return curve.astype("<f8").tobytes()
    if len(curve) > MAX_TEXT_POINTS:  # text costs 60+ bytes and a microsecond a point
        raise RequestError(f"the curve has {len(curve):,} points; as {request.format} text "
                           f"the designer sends at most {MAX_TEXT_POINTS:,}: ask for "
                           '"format": "f64" (raw float64, 8 bytes a coordinate) or use '
                           "fewer levels", status=422)
    if request.format != "json":
        out = text_io.StringIO()
        write_points("-", curve, request.format, control=points, closed=request.closed,
                     stdout=out)
        return out.getvalue()
    return {"points": curve.tolist(), "parameters": params.tolist(), "scheme": scheme.label,
            "levels": request.levels, "closed": request.closed, "count": len(curve),
            "warnings": _warnings(scheme)}


def import_points(request: DesignRequest) -> dict[str, Any]:
    """Control points from file text (``"text"``, ``"format"``: csv or json) and whether
    they close, read by :func:`subdiv.io.read_polygon`, the reader of ``subdiv refine -i``
    (a ``"closed"`` field, else a last point repeating the first; the repeat is dropped).
    Always plane points: ``"note"`` says what was done with a third column (dropped) or a
    single one (drawn over the point number); empty otherwise.

    Examples
    --------
    >>> import_points(parse_request({"text": "x,y\\n0,0\\n1,2\\n", "format": "csv"}))
    {'points': [[0.0, 0.0], [1.0, 2.0]], 'closed': False, 'note': ''}
    """
    _check_request(request)
    if request.text is None:
        raise RequestError('give the file text as "text" and its "format" (csv or json)')
    if request.format not in ("csv", "json"):
        raise RequestError(f'import reads "csv" or "json" text, not {request.format}')
    pts, closed = read_polygon("-", request.format, stdin=text_io.StringIO(request.text))
    if pts.ndim != 2 or not 1 <= pts.shape[1] <= 3:
        raise InvalidPointsError(f"expected one polygon of 1 to 3 columns, got shape "
                                 f"{pts.shape}")
    if len(pts) > MAX_POINTS:
        raise RequestError(f"the file has {len(pts):,} points; at most {MAX_POINTS:,}",
                           status=413)
    note = ""
    if pts.shape[1] == 3:  # the page edits plane curves: say what happened to z
        note = (f"the file has 3 coordinates per point; the designer edits plane curves, so "
                f"it kept x and y and dropped z (z from {pts[:, 2].min():g} to "
                f"{pts[:, 2].max():g}); subdiv refine -i refines all three")
        pts = pts[:, :2]
    elif pts.shape[1] == 1:
        note = ("the file has 1 coordinate per point; the designer draws it as y over the "
                "point number x = 0, 1, 2, ...")
        pts = np.column_stack([np.arange(len(pts), dtype=float), pts[:, 0]])
    return {"points": pts.tolist(), "closed": closed, "note": note}


# ---------------------------------------------------------------------------------------
# analysis


@functools.lru_cache(maxsize=512)
def _certified(scheme: Scheme, lmax: int) -> dict[str, Any]:
    info = analyse_symbol(scheme.mask)
    return {"scheme": scheme.label, "symbol": info.to_dict(),
            "certificate": certify(scheme.mask, lmax).to_dict()}


def _finite(x: float | None) -> float | str | None:
    if x is None or math.isfinite(x):
        return x
    return "inf" if x > 0 else "-inf"


@functools.lru_cache(maxsize=512)
def _regularity(scheme: Scheme) -> dict[str, Any]:
    """``Regularity.to_dict()`` with the summary ``subdiv analyze --json`` adds."""
    reg = hoelder_regularity(scheme, WEB_JSR_BUDGET)
    out = reg.to_dict()
    out.update({"alpha": _finite(reg.alpha), "alpha_lower": _finite(reg.lower),
                "alpha_upper": _finite(reg.upper), "certified": reg.certified,
                "alpha_bounds": list(reg.alpha_bounds or (_finite(reg.lower),
                                                          _finite(reg.upper))),
                "alpha_exact": reg.alpha_exact, "exact": reg.exact,
                "verdict": reg.message,
                "spectrum_maximising_product": list(reg.product)})
    out["reproduction"] = reproduction_report(scheme).to_dict()
    out["comb"] = comb_permission(reg.lower)
    return out


def comb_permission(alpha_lower: float | None) -> dict[str, Any]:
    """Whether a curvature comb means anything: only where alpha > 2 is certified.

    At alpha <= 2 the curvature of the limit curve need not be continuous or even exist
    (the B-spline of degree 2 has alpha = 2 and jumping curvature), so a comb of the
    refined polygon would show the polygon, not the curve.

    Examples
    --------
    >>> comb_permission(2.0)["allowed"], comb_permission(2.76)["allowed"]
    (False, True)
    """
    if alpha_lower is not None and (isinstance(alpha_lower, bool)
                                    or not isinstance(alpha_lower, int | float)):
        raise RequestError(f"alpha_lower must be a number or None, got {alpha_lower!r}")
    if alpha_lower is not None and alpha_lower > 2:
        return {"allowed": True, "message": f"alpha >= {alpha_lower:.4g} > 2: the curvature "
                                            "is continuous"}
    shown = "unknown" if alpha_lower is None else f"{alpha_lower:.4g}"
    return {"allowed": False,
            "message": f"curvature comb refused: alpha is not certified above 2 (lower "
                       f"bound {shown}), so the curvature of the limit curve need not be "
                       "continuous"}


def _shape(scheme: Scheme, request: DesignRequest) -> dict[str, Any]:
    """The shape checks of ``subdiv shape --json`` when the polygon is function data."""
    pts = None if request.points is None else np.asarray(request.points)
    if pts is None or pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 4:
        return {"applicable": False, "reason": "function data need at least 4 points (x, f)"}
    x, f = pts[:, 0], pts[:, 1]
    steps = np.diff(x)
    if not (np.all(steps > 0) or np.all(steps < 0)):
        return {"applicable": False,
                "reason": "the points are not function data: x is not strictly monotone"}
    if scheme.arity != 2:
        return {"applicable": False, "reason": "the shape checks are for binary schemes"}
    result = shape_check(scheme, x, f)
    checks = []
    for prop in ("monotone", "convex"):
        if getattr(result, prop).applicable:
            try:
                checks.append(shape_verify(scheme, x, f, min(request.levels, 6), prop,
                                           False, "reflect").to_dict())
            except SubdivError as err:
                checks.append({"property": prop, "error": str(err)})
    return {"applicable": True, "check": result.to_dict(), "verification": checks,
            "bounds": []}


def analyze(request: DesignRequest) -> dict[str, Any]:
    """The report of ``subdiv analyze --json``, plus ``shape`` (function data only).

    ``"regularity": false`` leaves out the alpha part (the slower joint spectral radius),
    for a fast first answer; :func:`regularity` gives it.
    """
    _check_request(request)
    _, scheme = resolve(request)
    lmax = check_lmax(request.lmax, scheme.arity)
    report = dict(_certified(scheme, lmax))
    info = report["symbol"]
    if request.regularity and info.get("sum_rules_hold", False):
        report["regularity"] = _regularity(scheme)
    report["shape"] = _shape(scheme, request)
    return report


def regularity(request: DesignRequest) -> dict[str, Any]:
    """alpha with bounds and the reproduction facts, as ``subdiv regularity --json``."""
    _check_request(request)
    _, scheme = resolve(request)
    return _regularity(scheme)


# ---------------------------------------------------------------------------------------
# sweeps


def _sweep_family(request: DesignRequest) -> tuple[Scheme, str, tuple[float, float]]:
    family, _ = resolve(request, bind=False)
    if len(request.over) != 1:
        raise RequestError('"over" names the one parameter to sweep')
    name = request.over[0]
    if name not in family.parameters:
        raise ParameterError(f"{family.label} has no free parameter {name!r}; its free "
                             f"parameters are {list(family.parameters) or 'none'}")
    others = {k: v for k, v in request.params if k != name}
    option_names = ({o.name for o in entry(request.scheme).options}
                    if request.scheme is not None else set())
    bound_others = {k: v for k, v in others.items() if k not in option_names}
    rest = [p for p in family.parameters if p != name and p not in bound_others]
    if rest:
        raise ParameterError(f"bind {rest} to sweep {name!r} (give them in params)")
    # the other parameters, bound and checked against their windows
    for k, v in bound_others.items():
        x, (lo, hi) = _value_float(v), windows(family)[k]
        if not lo <= x <= hi:
            raise ParameterError(f"{k}={v} is outside the window [{lo:g}, {hi:g}]")
    line = family.bind(bound_others) if bound_others else family
    return line, name, windows(family)[name]


def sweep_header(request: DesignRequest) -> tuple[dict[str, Any], Scheme, list[Any]]:
    """The first NDJSON line of an alpha(t) sweep, the family and the exact grid."""
    _check_request(request)
    line, name, (lo, hi) = _sweep_family(request)
    grid = exact_grid(_window_text(lo), _window_text(hi), request.count)
    return ({"parameter": name, "window": [lo, hi], "count": request.count,
             "scheme": line.label}, line, grid)


def sweep_point(line: Scheme, name: str, value: Any) -> dict[str, Any]:
    """One point of ``RegularitySweep.to_dict()["points"]`` (cached per exact value)."""
    if not isinstance(line, Scheme) or not isinstance(name, str):
        raise RequestError("sweep_point takes a Scheme and a parameter name")
    if isinstance(value, list | dict | set | tuple | complex):
        raise RequestError(f"a parameter value is one number or text, got {value!r}")
    return _sweep_point(line, name, value)


@functools.lru_cache(maxsize=4096)
def _sweep_point(line: Scheme, name: str, value: Any) -> dict[str, Any]:
    res = regularity_sweep(line, name, [value], SWEEP_JSR_BUDGET, workers=1)
    return res.to_dict()["points"][0]


@functools.lru_cache(maxsize=64)
def _uv_map(line: Scheme, names: tuple[str, str], lmax: int, grid: tuple[int, int],
            window: tuple[tuple[float, float], tuple[float, float]]) -> dict[str, Any]:
    return two_parameter_regions(line.mask, names, lmax=lmax, grid=grid, window=window,
                                 label=line.label).to_dict()


def uv_map(request: DesignRequest) -> dict[str, Any]:
    """The (u, v) C^k map of ``subdiv ranges --over u,v --json`` on the sweep window."""
    _check_request(request)
    family, _ = resolve(request, bind=False)
    if len(request.over) != 2 or tuple(request.over) != tuple(family.parameters):
        raise ParameterError(f'a map needs "over" = {list(family.parameters)}, the two free '
                             f"parameters of {family.label}")
    if request.grid[0] * request.grid[1] > MAX_MAP_POINTS:
        raise RequestError(f"the grid has more than {MAX_MAP_POINTS} points")
    lmax = check_lmax(min(request.lmax or 4, 4), family.arity)
    win = windows(family)
    u, v = request.over
    return _uv_map(family, (u, v), lmax, request.grid, (win[u], win[v]))
