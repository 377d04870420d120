"""The point-file format names, with no heavy imports.

The one definition of the format lists: :mod:`subdiv.io.points` reads and writes them, and
the command line builds its ``--format`` choices from them without importing numpy.

Examples
--------
>>> "ply" in READ_FORMATS and "svg" not in READ_FORMATS
True
>>> set(READ_FORMATS) < set(FORMATS)
True
>>> special_file("/"), special_file("/no/such/file")
('a directory', None)
"""

from __future__ import annotations

import os
import stat

__all__ = ["FORMATS", "READ_FORMATS", "special_file"]

FORMATS = ("csv", "tsv", "json", "npy", "npz", "obj", "ply", "svg")
"""Formats points can be written in."""

READ_FORMATS = ("csv", "tsv", "json", "npy", "npz", "obj", "ply")
"""Formats points can be read from (every written format but SVG)."""


def special_file(path: str | os.PathLike[str]) -> str | None:
    """What an existing path is when it is not a regular file: ``"a directory"``,
    ``"a device"``, ``"a named pipe"`` or ``"a socket"``; None otherwise (a regular file, a
    path that does not exist). Errors about a format no suffix gives name it.

    Raises
    ------
    PointsFileError
        When ``path`` is not a file name (text or an ``os.PathLike``).
    """
    if not isinstance(path, str | os.PathLike):
        from subdiv.core.errors import PointsFileError

        raise PointsFileError(f"path must be a file name (text or a path), got "
                              f"{type(path).__name__}")
    try:
        mode = os.stat(path).st_mode
    except (OSError, ValueError, TypeError):
        return None
    for test, kind in ((stat.S_ISDIR, "a directory"), (stat.S_ISCHR, "a device"),
                       (stat.S_ISBLK, "a device"), (stat.S_ISFIFO, "a named pipe"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return kind
    return None
