"""Polylines in the mesh formats people load: Wavefront OBJ and PLY (2-D and 3-D).

*OBJ* (Wavefront "Object Files (.obj)", Appendix B1 of the Advanced Visualizer manual):
``v x y z`` lines give vertices, ``l i j k ...`` lines give polylines by 1-based vertex
index (negative indices count back from the last vertex; ``i/t`` forms use ``i``). subdiv
writes one ``l`` line per curve, repeating the first index at the end for a closed curve,
and for 2-D data writes ``z = 0`` with a ``# subdiv: 2-D`` comment, so reading the file
back gives two columns again.

*PLY* (Turk, "The PLY Polygon File Format", 1994): a header naming an ``element vertex``
with ``x``, ``y`` (and ``z``) properties and, for polylines, an ``element edge`` with
``vertex1``/``vertex2``, as in the format's own example. subdiv writes ASCII PLY with double
vertices (2-D data have no ``z`` property) and one edge per segment; it reads ASCII and
binary (little- and big-endian) files.

Reading joins the segments (``l`` elements, PLY edges; Blender writes one two-index ``l``
per edge) into chains: each vertex may be on at most two segments. One chain gives an
``(n, d)`` array, several chains of equal length a batch ``(b, n, d)``. A chain whose
segments return to its start (an ``l`` line repeating its first index, a PLY edge from the
last vertex back to the first, or any loop of segments) is closed, any other chain open; a
file mixing both is refused. A file without segments gives its vertices in file order and
leaves closedness to the closing rule (the last point repeating the first).

Examples
--------
>>> import io, numpy as np
>>> text = b"".join(obj_chunks(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]), True)).decode()
>>> print(text.splitlines()[-1])
l 1 2 3 1
>>> points, closed = read_obj(io.StringIO(text), "<doc>")
>>> points.tolist(), closed
([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], True)
"""

from __future__ import annotations

import itertools
import warnings
from collections.abc import Iterator
from typing import IO

import numpy as np

from subdiv.core.errors import PointsFileError
from subdiv.io.text import format_rows, rows_per_chunk

# Nothing here is public: these are the streaming internals of subdiv.io, called by
# subdiv.io.points with arguments it has already checked. Users call subdiv.io.read_points
# and subdiv.io.write_points, which refuse bad input with SubdivError subclasses.
__all__: list[str] = []

MAX_OBJ_INDEX = 2**31
"""Largest vertex index an OBJ polyline may name (a file cannot hold more vertices here)."""

_PLY_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
    "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}
_MAX_HEADER_BYTES = 64 * 1024
_INDEX_CHUNK = 1 << 16


def _check_dims(points: np.ndarray, what: str) -> None:
    if points.shape[-1] not in (2, 3):
        raise PointsFileError(f"{what} polylines need 2-D or 3-D points; got "
                              f"{points.shape[-1]} coordinates (use .csv, .json or .npy)")


def _curves(points: np.ndarray) -> list[np.ndarray]:
    return [points] if points.ndim == 2 else list(points)


# segments -> chains ------------------------------------------------------------------------

def chains(n: int, pairs: np.ndarray, source: str) -> list[np.ndarray]:
    """Vertex orders of the polylines made by ``pairs`` (m, 2) of 0-based indices.

    Examples
    --------
    >>> [c.tolist() for c in chains(4, np.array([[2, 3], [0, 1], [1, 2]]), "x")]
    [[0, 1, 2, 3]]
    """
    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    if pairs.shape[0] == 0:
        return [np.arange(n)]
    outside = (pairs < 0) | (pairs >= n)
    if outside.any():
        bad = int(pairs[outside][0])
        raise PointsFileError(f"{source}: segment refers to vertex {bad + 1}, but there are "
                              f"{n} vertices")
    if (pairs[:, 0] == pairs[:, 1]).any():
        k = int(np.flatnonzero(pairs[:, 0] == pairs[:, 1])[0])
        raise PointsFileError(f"{source}: segment {k + 1} joins vertex {pairs[k, 0] + 1} to "
                              "itself")
    degree = np.bincount(pairs.ravel(), minlength=n)
    if (degree > 2).any():
        v = int(np.flatnonzero(degree > 2)[0])
        raise PointsFileError(f"{source}: vertex {v + 1} is on {degree[v]} segments; a "
                              "polyline vertex is on at most two (branching curves are not "
                              "polylines)")
    if (degree == 0).any():
        v = int(np.flatnonzero(degree == 0)[0])
        raise PointsFileError(f"{source}: vertex {v + 1} is on no segment")
    # Neighbour slots; a stable sort puts the forward neighbour of each vertex (from a
    # segment (v, w)) in slot 0, so chains keep the order the file lists them in.
    src = np.concatenate([pairs[:, 0], pairs[:, 1]])
    dst = np.concatenate([pairs[:, 1], pairs[:, 0]])
    order = np.argsort(src, kind="stable")
    src, dst = src[order], dst[order]
    slot = np.arange(src.size) - np.searchsorted(src, src)
    neighbours = np.full((n, 2), -1, dtype=np.int64)
    neighbours[src, slot] = dst
    first, second = neighbours[:, 0].tolist(), neighbours[:, 1].tolist()
    visited = bytearray(n)
    result: list[np.ndarray] = []
    starts = np.flatnonzero(degree == 1).tolist() + list(range(n))
    for start in starts:
        if visited[start]:
            continue
        path = [start]
        visited[start] = 1
        prev, cur = -1, start
        while True:
            nxt = first[cur] if first[cur] != prev else second[cur]
            if nxt < 0 or visited[nxt]:
                break
            visited[nxt] = 1
            path.append(nxt)
            prev, cur = cur, nxt
        result.append(np.array(path, dtype=np.int64))
    return result


def _assemble(vertices: np.ndarray, pairs: np.ndarray, source: str
              ) -> tuple[np.ndarray, bool | None]:
    """The chains' points, and whether they close (None: the file has no segments)."""
    if vertices.shape[0] == 0:
        raise PointsFileError(f"{source}: no vertices")
    found = chains(vertices.shape[0], pairs, source)
    if pairs.shape[0] == 0:
        return vertices[found[0]], None  # bare vertices: the closing rule decides
    # every vertex is on one or two segments, so a chain is a cycle exactly when it has as
    # many segments as vertices (the sum of its vertices' degrees is twice its length)
    degree = np.bincount(pairs.ravel(), minlength=vertices.shape[0])
    cycles = [int(degree[c].sum()) == 2 * len(c) for c in found]
    if any(cycles) and not all(cycles):
        raise PointsFileError(f"{source}: {sum(cycles)} of {len(found)} polylines are closed "
                              "loops and the others open; subdiv reads polylines that are "
                              "all closed or all open")
    if len(found) == 1:
        return vertices[found[0]], cycles[0]
    lengths = sorted({len(c) for c in found})
    if len(lengths) > 1:
        raise PointsFileError(f"{source}: {len(found)} polylines of different lengths "
                              f"({', '.join(map(str, lengths[:5]))}, ...); subdiv reads one "
                              "polyline or several of equal length")
    return np.stack([vertices[c] for c in found]), cycles[0]


def _segments(curves: list[np.ndarray], closed: bool) -> Iterator[tuple[int, int, int, bool]]:
    """(offset, begin, end, last) index ranges of the segments (i, i+1) of each curve."""
    offset = 0
    for curve in curves:
        n = curve.shape[0]
        yield offset, 0, max(n - 1, 0), closed and n > 1
        offset += n


# OBJ ----------------------------------------------------------------------------------------

def obj_chunks(points: np.ndarray, closed: bool, precision: int | None = None
               ) -> Iterator[bytes]:
    """The OBJ text of one curve (n, d) or a batch (b, n, d), d in {2, 3}, in chunks."""
    _check_dims(points, "OBJ")
    curves = _curves(points)
    d = points.shape[-1]
    yield (f"# written by subdiv: {len(curves)} polyline(s), "
           f"{'closed' if closed else 'open'}\n").encode()
    if d == 2:
        yield b"# subdiv: 2-D (z is written as 0)\n"
    row_end = " 0\n" if d == 2 else "\n"
    for curve in curves:
        step = rows_per_chunk(d, precision)
        for begin in range(0, curve.shape[0], step):
            yield format_rows(curve[begin:begin + step], " ", "v ", row_end, precision)
    offset = 0
    for curve in curves:
        n = curve.shape[0]
        yield b"l"
        for begin in range(0, n, _INDEX_CHUNK):
            stop = min(n, begin + _INDEX_CHUNK)
            yield ("".join(f" {i}" for i in range(offset + begin + 1, offset + stop + 1))
                   ).encode()
        yield (f" {offset + 1}\n" if closed and n > 1 else "\n").encode()
        offset += n


def read_obj(stream: IO[str], source: str) -> tuple[np.ndarray, bool | None]:
    """Polyline(s) of an OBJ file and whether they close (see the module notes)."""
    vertices: list[list[float]] = []
    pairs: list[tuple[int, int]] = []
    two_d = faces = False
    width: int | None = None
    for lineno, raw in enumerate(stream, start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("#"):
            two_d = two_d or line.lower().startswith("# subdiv: 2-d")
            continue
        keyword, _, rest = line.partition(" ")
        fields = rest.split()
        if keyword == "v":
            try:
                coords = [float(f) for f in fields[:3]]
            except ValueError:
                raise PointsFileError(f"{source}: line {lineno}: {line[:60]!r} is not a "
                                      "vertex (v x y z)") from None
            if len(coords) < 2 or (width is not None and len(coords) != width):
                raise PointsFileError(f"{source}: line {lineno}: vertex with {len(coords)} "
                                      "coordinates; every vertex needs x y z")
            width = len(coords)
            vertices.append(coords)
        elif keyword == "l":
            count = len(vertices)
            index: list[int] = []
            for field in fields:
                try:
                    k = int(field.split("/", 1)[0])
                except ValueError:
                    raise PointsFileError(f"{source}: line {lineno}: {field[:20]!r} is not a "
                                          "vertex index") from None
                k = count + k if k < 0 else k - 1
                if not 0 <= k < MAX_OBJ_INDEX:  # checked here: beyond int64 before _assemble
                    raise PointsFileError(f"{source}: line {lineno}: index {field[:20]} "
                                          "refers to no vertex (indices start at 1)")
                index.append(k)
            pairs.extend(itertools.pairwise(index))
        elif keyword == "f":
            faces = True
    if faces and not pairs:
        raise PointsFileError(f"{source}: the OBJ file has faces but no polyline ('l') "
                              "elements; subdiv reads polylines")
    arr = np.array(vertices, dtype=np.float64).reshape(-1, width or 3)
    if two_d and arr.shape[1] == 3 and not arr[:, 2].any():
        arr = arr[:, :2]
    return _assemble(arr, np.array(pairs, dtype=np.int64).reshape(-1, 2), source)


# PLY ----------------------------------------------------------------------------------------

def ply_chunks(points: np.ndarray, closed: bool, precision: int | None = None
               ) -> Iterator[bytes]:
    """ASCII PLY of one curve or a batch: a vertex element and an edge element."""
    _check_dims(points, "PLY")
    curves = _curves(points)
    d = points.shape[-1]
    n_vertices = sum(c.shape[0] for c in curves)
    n_edges = sum(end - begin + last for _, begin, end, last in _segments(curves, closed))
    axes = "xyz"[:d]
    header = ["ply", "format ascii 1.0",
              f"comment written by subdiv: {len(curves)} polyline(s), "
              f"{'closed' if closed else 'open'}",
              f"element vertex {n_vertices}",
              *(f"property double {a}" for a in axes),
              f"element edge {n_edges}", "property int vertex1", "property int vertex2",
              "end_header"]
    yield ("\n".join(header) + "\n").encode()
    for curve in curves:
        step = rows_per_chunk(d, precision)
        for begin in range(0, curve.shape[0], step):
            yield format_rows(curve[begin:begin + step], " ", "", "\n", precision)
    for offset, begin, end, last in _segments(curves, closed):
        for lo in range(begin, end, _INDEX_CHUNK):
            hi = min(end, lo + _INDEX_CHUNK)
            yield "".join(f"{offset + i} {offset + i + 1}\n" for i in range(lo, hi)).encode()
        if last:
            yield f"{offset + end} {offset}\n".encode()


def _ply_header(handle: IO[bytes], source: str
                ) -> tuple[str, list[tuple[str, int, list[tuple[str, str, str | None]]]]]:
    if handle.readline(16).rstrip(b"\r\n") != b"ply":
        raise PointsFileError(f"{source}: not a PLY file (it must start with 'ply')")
    fmt = ""
    elements: list[tuple[str, int, list[tuple[str, str, str | None]]]] = []
    read = 0
    while True:
        raw = handle.readline(_MAX_HEADER_BYTES)
        read += len(raw)
        if not raw or read > _MAX_HEADER_BYTES:
            raise PointsFileError(f"{source}: PLY header has no 'end_header' in its first "
                                  f"{_MAX_HEADER_BYTES} bytes")
        try:
            words = raw.decode("ascii").split()
        except UnicodeDecodeError:
            raise PointsFileError(f"{source}: PLY header is not ASCII") from None
        if not words or words[0] in ("comment", "obj_info"):
            continue
        if words[0] == "end_header":
            break
        if words[0] == "format" and len(words) == 3:
            fmt = words[1]
        elif words[0] == "element" and len(words) == 3 and words[2].isdigit():
            elements.append((words[1], int(words[2]), []))
        elif words[0] == "property" and elements and len(words) == 3 \
                and words[1] in _PLY_TYPES:
            elements[-1][2].append((words[2], _PLY_TYPES[words[1]], None))
        elif words[0] == "property" and elements and len(words) == 5 and words[1] == "list" \
                and words[2] in _PLY_TYPES and words[3] in _PLY_TYPES:
            elements[-1][2].append((words[4], _PLY_TYPES[words[3]], _PLY_TYPES[words[2]]))
        else:
            raise PointsFileError(f"{source}: PLY header line {' '.join(words)[:60]!r} is "
                                  "not understood")
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise PointsFileError(f"{source}: PLY format {fmt or '(none)'!r}; expected ascii, "
                              "binary_little_endian or binary_big_endian")
    return fmt, elements


def read_ply(handle: IO[bytes], size: int, source: str) -> tuple[np.ndarray, bool | None]:
    """Polyline(s) of a PLY file of ``size`` bytes and whether they close (module notes)."""
    fmt, elements = _ply_header(handle, source)
    names = [e[0] for e in elements]
    for twice in ("vertex", "edge"):
        if names.count(twice) > 1:
            raise PointsFileError(f"{source}: PLY file has {names.count(twice)} {twice!r} "
                                  "elements; expected one")
    if "vertex" not in names:
        raise PointsFileError(f"{source}: PLY file has no 'vertex' element")
    vertex_props = [p[0] for p in elements[names.index("vertex")][2]]
    if "x" not in vertex_props or "y" not in vertex_props:
        raise PointsFileError(f"{source}: PLY vertices need 'x' and 'y' properties")
    axes = ["x", "y"] + (["z"] if "z" in vertex_props else [])
    vertices: np.ndarray | None = None
    pairs = np.empty((0, 2), dtype=np.int64)
    remaining = size - handle.tell()
    for name, count, props in elements:
        wanted = name == "vertex" or (name == "edge" and {"vertex1", "vertex2"} <=
                                      {p[0] for p in props})
        if fmt == "ascii":
            table = _ply_ascii_element(handle, name, count, props, wanted, source)
        else:
            if any(p[2] is not None for p in props):
                if wanted or vertices is None:
                    raise PointsFileError(f"{source}: binary PLY element {name!r} has list "
                                          "properties before the vertices/edges; not read")
                break  # faces after what we need
            order = "<" if fmt == "binary_little_endian" else ">"
            dtype = np.dtype([(p[0], order + p[1]) for p in props])
            need = count * dtype.itemsize
            if need > remaining:
                raise PointsFileError(f"{source}: PLY header claims {count:,} {name} "
                                      f"elements ({need:,} bytes) but only {remaining:,} "
                                      "bytes follow")
            data = handle.read(need)
            remaining -= need
            table = np.frombuffer(data, dtype=dtype) if wanted else None
        if table is None:
            continue
        if name == "vertex":
            vertices = np.column_stack([np.asarray(table[a], dtype=np.float64) for a in axes])
        else:
            ends = np.column_stack([table["vertex1"], table["vertex2"]])
            if not np.array_equal(ends, np.round(ends)):
                raise PointsFileError(f"{source}: PLY edge vertex indices must be integers")
            pairs = ends.astype(np.int64)
    assert vertices is not None
    return _assemble(vertices, pairs, source)


def _ply_ascii_element(handle: IO[bytes], name: str, count: int,
                       props: list[tuple[str, str, str | None]], wanted: bool,
                       source: str) -> np.ndarray | None:
    lines: list[bytes] = []
    for _ in range(count):
        line = handle.readline()
        if not line:
            raise PointsFileError(f"{source}: PLY file ends before its {count:,} {name} "
                                  "elements")
        if wanted:
            lines.append(line)
    if not wanted:
        return None
    if any(p[2] is not None for p in props):
        raise PointsFileError(f"{source}: PLY {name} element with list properties")
    if count == 0:
        return np.zeros(0, dtype=[(p[0], "f8") for p in props])
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            table = np.loadtxt([ln.decode("ascii") for ln in lines], ndmin=2,
                               dtype=np.float64, comments=None)
    except (ValueError, UnicodeDecodeError):
        raise PointsFileError(f"{source}: PLY {name} data are not rows of numbers") from None
    if table.shape[0] != count:
        raise PointsFileError(f"{source}: PLY {name} element: {table.shape[0]:,} rows of "
                              f"numbers where the header declares {count:,}")
    if table.shape[1] != len(props):
        raise PointsFileError(f"{source}: PLY {name} rows have {table.shape[1]} values, the "
                              f"header declares {len(props)}")
    out = np.zeros(count, dtype=[(p[0], "f8") for p in props])
    for k, p in enumerate(props):
        out[p[0]] = table[:, k]
    return out
