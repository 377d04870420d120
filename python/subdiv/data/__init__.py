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
from typing import TYPE_CHECKING

from subdiv.core.errors import PointsFileError
from subdiv.core.lazy import lazy_exports

if TYPE_CHECKING:
    import numpy as np

# numpy is imported by the functions that need it: `subdiv data` lists the polygons
# without it (its start-up target is 0.2 s)

__all__ = ["data_path", "describe", "load", "names", "split_closing_point"]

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
    import difflib  # only on this error path: `subdiv data` starts without it

    stems = [Path(n).stem for n in names()]
    near = difflib.get_close_matches(Path(name).stem, stems, n=1, cutoff=0.6)
    hint = f"; did you mean {near[0]}?" if near else ""
    raise PointsFileError(f"no shipped polygon {name!r}{hint} (available: "
                          f"{', '.join(stems)})")


def split_closing_point(points: np.ndarray) -> tuple[np.ndarray, bool]:
    """Apply the closing convention: a polygon whose last point repeats its first is closed.

    Returns the points without the repeated last row and ``True``, or the points unchanged
    and ``False``. A batch ``(b, n, d)`` is closed only when every curve repeats its first
    point. The comparison is exact: a closed file repeats the first row digit for digit.

    Examples
    --------
    >>> import numpy as np
    >>> split_closing_point(np.array([[0.0, 0], [1, 0], [0, 1], [0, 0]]))[1]
    True
    >>> split_closing_point(np.array([[0.0, 0], [1, 0], [0, 1]]))[1]
    False
    """
    import numpy as np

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


def describe(name: str) -> tuple[int, bool, str]:
    """``(points, closed, header)`` of a shipped polygon, read without numpy: the count
    after the closing repeat is dropped, as :func:`load` gives it, and the header row.

    The shipped files are plain comma-separated numbers; the closing rule compares the
    first and last rows as numbers, as :func:`split_closing_point` does.

    Examples
    --------
    >>> describe("star")
    (10, True, 'x,y')
    >>> describe("zigzag")[:2] == (len(load("zigzag")[0]), load("zigzag")[1])
    True
    """
    path = data_path(name)
    lines = [ln for ln in path.read_text(encoding="utf-8").splitlines() if ln.strip()]
    if path.suffix != ".csv":  # only CSV files are read without numpy
        points, closed = load(name)
        return len(points), closed, lines[0] if lines else ""
    header, rows = lines[0], [tuple(float(x) for x in ln.split(",")) for ln in lines[1:]]
    closed = len(rows) >= 3 and rows[0] == rows[-1]
    return len(rows) - closed, closed, header


def load(name: str) -> tuple[np.ndarray, bool]:
    """A shipped polygon as ``(points, closed)``, the closing repeat removed.

    Examples
    --------
    >>> points, closed = load("zigzag")
    >>> points.shape, closed
    ((7, 2), False)
    """
    import numpy as np

    rows = np.loadtxt(data_path(name), delimiter=",", skiprows=1, ndmin=2)
    return split_closing_point(rows)


# submodules load on first use: `subdiv.data.<module>` works without importing it
__getattr__, __dir__ = lazy_exports(__name__, globals(), {})
