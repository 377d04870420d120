"""Errors of :mod:`subdiv.surface`: bad control nets and unusable mesh files.

Examples
--------
>>> from subdiv.core.errors import InvalidPointsError, PointsFileError
>>> issubclass(NetError, InvalidPointsError), issubclass(MeshError, PointsFileError)
(True, True)
"""

from __future__ import annotations

from subdiv.core.errors import InvalidPointsError, PointsFileError

__all__ = ["MeshDependencyError", "MeshError", "NetError"]


class NetError(InvalidPointsError):
    """A control net that is not a finite (m, n, d) or (b, m, n, d) array of usable size."""


class MeshError(PointsFileError):
    """A net or mesh file that cannot be read or written as asked (format, faces, layout)."""


class MeshDependencyError(MeshError):
    """The mesh-file libraries are missing; the message says how to install them."""
