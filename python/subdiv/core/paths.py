"""What a path names when it is not a regular file, with no heavy imports.

Errors about a format that no suffix gives (``-o /dev/full``, ``-i somedir``) say what the
path is: every layer that reads or writes files asks :func:`special_file`.
"""

from __future__ import annotations

import os
import stat

from subdiv.core.errors import PointsFileError

__all__ = ["special_file"]


def special_file(path: str | os.PathLike[str]) -> str | None:
    """What an existing path is when it is not a regular file: ``"a directory"``,
    ``"a device"``, ``"a named pipe"`` or ``"a socket"``; None otherwise (a regular file, a
    path that does not exist). Errors about a format no suffix gives name it.

    Raises
    ------
    PointsFileError
        When ``path`` is not a file name (text or an ``os.PathLike``).

    Examples
    --------
    >>> special_file("/"), special_file("/dev/null"), special_file("/no/such/file")
    ('a directory', 'a device', None)
    """
    if not isinstance(path, str | os.PathLike):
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
