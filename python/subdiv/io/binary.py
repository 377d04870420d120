"""Reading ``.npy`` and ``.npz`` inputs for :mod:`.points`, checked before any read.

An ``.npy`` header is checked against the bytes that follow it (a claimed shape larger
than the file is refused before anything is allocated) and against
:data:`MAX_ARRAY_BYTES`; only plain numeric arrays (integers or floats) are accepted. An
``.npz`` archive gives its first array (or the one named), and the ``closed`` flag that
``write_points`` records. Every failure is a :class:`~subdiv.core.errors.PointsFileError`.

Examples
--------
>>> import io, numpy as np
>>> buffer = io.BytesIO()
>>> np.save(buffer, np.arange(6).reshape(3, 2))
>>> size = buffer.tell()
>>> _ = buffer.seek(0)
>>> _read_binary(buffer, "npy", size, "<memory>", None)[0].tolist()
[[0.0, 1.0], [2.0, 3.0], [4.0, 5.0]]
"""

from __future__ import annotations

import math
import zipfile
from typing import IO

import numpy as np

from subdiv.core.errors import PointsFileError
from subdiv.io.closing import npz_flag
from subdiv.io.meshes import read_ply

__all__: list[str] = []

MAX_ARRAY_BYTES = 4 * 1024**3
"""Largest float64 array a binary input may expand to (4 GiB)."""


def _npy_header(handle: IO[bytes], source: str) -> tuple[tuple[int, ...], bool, np.dtype]:
    fmt = np.lib.format
    try:
        version = fmt.read_magic(handle)
        if version == (1, 0):
            return fmt.read_array_header_1_0(handle)
        if version == (2, 0):
            return fmt.read_array_header_2_0(handle)
    except Exception as err:  # numpy's header parser raises ValueError, SyntaxError,
        # tokenize.TokenError, TypeError ... for malformed headers: all mean "not .npy"
        raise PointsFileError(f"{source}: not a valid .npy file ({err})") from None
    # 3.0 differs only by a UTF-8 header, which numpy writes for structured field names
    raise PointsFileError(f"{source}: .npy format version {version[0]}.{version[1]} holds "
                          "structured data; points need a plain numeric array (version 1 or 2)")


def _load_npy(handle: IO[bytes], available: int, source: str) -> np.ndarray:
    """An .npy array, its header checked against the bytes that follow before any read."""
    start = handle.tell()
    shape, fortran, dtype = _npy_header(handle, source)
    if dtype.hasobject or dtype.kind not in "iuf" or dtype.fields is not None:
        raise PointsFileError(f"{source}: .npy data must be a numeric array (integers or "
                              f"floats), not {dtype}")
    count = math.prod(shape)
    need = count * dtype.itemsize
    follows = available - (handle.tell() - start)
    if need > follows:
        raise PointsFileError(f"{source}: the .npy header claims shape {shape} "
                              f"({need:,} bytes) but only {follows:,} bytes of data follow")
    if count * 8 > MAX_ARRAY_BYTES:
        raise PointsFileError(f"{source}: {count:,} values would take {count * 8:,} bytes as "
                              f"float64; at most {MAX_ARRAY_BYTES:,}")
    data = handle.read(need)
    if len(data) != need:
        raise PointsFileError(f"{source}: the .npy data end early")
    flat = np.frombuffer(data, dtype=dtype, count=count)
    arr = flat.reshape(shape[::-1]).T if fortran else flat.reshape(shape)
    return arr.astype(np.float64)


def _read_binary(handle: IO[bytes], kind: str, size: int, source: str,
                 key: str | None) -> tuple[np.ndarray, bool | None]:
    if kind == "npy":
        return _load_npy(handle, size, source), None
    if kind == "ply":
        return read_ply(handle, size, source)
    try:
        return _read_npz(handle, source, key)
    except PointsFileError:
        raise
    except Exception as err:  # zipfile/zlib raise BadZipFile, ValueError, struct.error,
        # zlib.error, EOFError, OverflowError, ... on damaged archives: all mean "not .npz"
        raise PointsFileError(f"{source}: not a valid .npz file ({type(err).__name__}: "
                              f"{str(err)[:200]})") from None


def _read_npz(handle: IO[bytes], source: str, key: str | None
              ) -> tuple[np.ndarray, bool | None]:
    archive = zipfile.ZipFile(handle)
    with archive:
        members = [m for m in archive.infolist() if m.filename.endswith(".npy")]
        names = [m.filename[:-4] for m in members]
        if not members:
            raise PointsFileError(f"{source}: the .npz file holds no arrays")
        if key is not None and key not in names:
            raise PointsFileError(f"{source}: no array {key!r} in the .npz file; it holds "
                                  f"{', '.join(names[:10])}")
        closed = None
        if "closed" in names:  # the flag subdiv writes (one boolean), not points
            flag = members[names.index("closed")]
            if flag.file_size > 4096:
                raise PointsFileError(f"{source}: the 'closed' array must hold one "
                                      "true/false value")
            with archive.open(flag) as stream:
                closed = npz_flag(np.lib.format.read_array(stream, allow_pickle=False),
                                  f"{source}:closed")
            if key is None and len(members) > 1:
                del members[names.index("closed")]
        member = members[0] if key is None else members[names.index(key)]
        with archive.open(member) as stream:
            return _load_npy(stream, member.file_size,  # type: ignore[arg-type]
                             f"{source}:{member.filename[:-4]}"), closed
