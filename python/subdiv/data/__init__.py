"""Control polygons shipped with subdiv (used by the README, the figures and the tests).

They are our own polygons: the papers do not list theirs. A closed polygon repeats its
first point as its last row (as GeoJSON and SVG paths do); :func:`split_closing_point`
reads that convention, and the command line applies it to every polygon it reads.

Examples
--------
>>> from subdiv.data import data_path, load
>>> data_path("star").name
'star.csv'
>>> points, closed = load("star")
>>> points.shape, closed
((10, 2), True)
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from subdiv.core.errors import PointsFileError
from subdiv.core.lazy import lazy_exports

__all__ = ["data_path", "load", "names", "split_closing_point"]

_HERE = Path(__file__).resolve().parent
_SUFFIXES = (".csv", ".json")


def names() -> list[str]:
    """File names of the shipped polygons.

    Examples
    --------
    >>> "star.csv" in names()
    True
    """
    return sorted(p.name for p in _HERE.iterdir() if p.suffix in _SUFFIXES)


def data_path(name: str) -> Path:
    """Path of a shipped polygon file, by file name or bare name (``"star"``).

    Raises
    ------
    PointsFileError
        No shipped polygon of that name; the message lists them.

    Examples
    --------
    >>> data_path("zigzag.csv") == data_path("zigzag")
    True
    """
    if not isinstance(name, str):
        raise PointsFileError(f"a shipped polygon name must be text, got {type(name).__name__}")
    candidates = [name] if Path(name).suffix in _SUFFIXES else [name + s for s in _SUFFIXES]
    for candidate in candidates:
        path = _HERE / candidate
        if path.parent == _HERE and path.is_file():
            return path
    available = ", ".join(Path(n).stem for n in names())
    raise PointsFileError(f"no shipped polygon {name!r}; available: {available}")


def split_closing_point(points: np.ndarray) -> tuple[np.ndarray, bool]:
    """Apply the closing convention: a polygon whose last point repeats its first is closed.

    Returns the points without the repeated last row and ``True``, or the points unchanged
    and ``False``. A batch ``(b, n, d)`` is closed only when every curve repeats its first
    point. The comparison is exact: a closed file repeats the first row digit for digit.

    Examples
    --------
    >>> split_closing_point(np.array([[0.0, 0], [1, 0], [0, 1], [0, 0]]))[1]
    True
    >>> split_closing_point(np.array([[0.0, 0], [1, 0], [0, 1]]))[1]
    False
    """
    try:
        arr = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise PointsFileError("points must be a numeric array of shape (n, d) or "
                              f"(b, n, d), got {type(points).__name__}") from None
    if arr.ndim < 2 or arr.shape[-2] < 3:
        return arr, False
    if np.array_equal(arr[..., 0, :], arr[..., -1, :]):
        return arr[..., :-1, :], True
    return arr, False


def load(name: str) -> tuple[np.ndarray, bool]:
    """A shipped polygon as ``(points, closed)``, the closing repeat removed.

    Examples
    --------
    >>> points, closed = load("zigzag")
    >>> points.shape, closed
    ((7, 2), False)
    """
    rows = np.loadtxt(data_path(name), delimiter=",", skiprows=1, ndmin=2)
    return split_closing_point(rows)

# submodules load on first use: `subdiv.data.<module>` works without importing it
__getattr__, __dir__ = lazy_exports(__name__, globals(), {})
