"""Closed or open: how a point file's closedness is read, and what the readers return.

A file records closedness in its format's own way (see :func:`subdiv.io.write_points`):
OBJ and PLY by their segments (a loop is closed), JSON and ``.npz`` by a ``closed`` field,
CSV, TSV and ``.npy`` by the README's closing rule (the last point repeats the first). A
reader gives the points and what the file recorded: ``True``, ``False`` or ``None`` (nothing
recorded: the closing rule decides). These helpers turn that into what
:func:`~subdiv.io.read_points` and :func:`~subdiv.io.read_polygon` return.

Examples
--------
>>> import numpy as np
>>> square = np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]])
>>> with_closing_repeat(square).shape
(5, 2)
>>> [(len(p), c) for p, c in (polygon_from_file(square, True, None),
...                           polygon_from_file(square, True, False))]
[(4, True), (5, False)]
"""

from __future__ import annotations

import numpy as np

from subdiv.core.errors import PointsFileError
from subdiv.data import split_closing_point

# Nothing here is public: subdiv.io.read_points and subdiv.io.read_polygon call these with
# arrays they have already checked.
__all__: list[str] = []


def repeats_first(points: np.ndarray) -> bool:
    """Whether every curve's last point repeats its first (exactly), with 3+ points each."""
    return points.ndim >= 2 and points.shape[-2] >= 3 and bool(
        np.array_equal(points[..., 0, :], points[..., -1, :]))


def with_closing_repeat(points: np.ndarray) -> np.ndarray:
    """The points of a closed curve (or batch) with each first point repeated at the end,
    as a CSV file writes it; unchanged when they already repeat it."""
    if repeats_first(points):
        return points
    return np.concatenate([points, points[..., :1, :]], axis=-2)


def polygon_from_file(points: np.ndarray, recorded: bool | None, closed: bool | None
                      ) -> tuple[np.ndarray, bool]:
    """``(points, closed)`` of a file's points, the closing repeat removed.

    ``recorded`` is what the file says (None: nothing); ``closed`` is the caller's override
    (``--closed`` True, ``--open`` False, None: the file decides). Without an override a
    recorded closedness is honoured, else the closing rule applies. ``--open`` keeps every
    point of the polyline the file describes, so a closed loop keeps its return to the
    start, as a CSV file's repeated last row is kept; ``--closed`` drops such a repeat.
    """
    if closed is None:
        closed = recorded
    if closed is None:
        return split_closing_point(points)
    if closed:
        return split_closing_point(points)[0], True
    return (with_closing_repeat(points) if recorded else points), False


def npz_flag(value: np.ndarray, source: str) -> bool:
    """The ``closed`` member of an ``.npz`` file: one boolean (or integer 0 or 1)."""
    if value.size != 1 or value.dtype.kind not in "biu" or int(value.reshape(-1)[0]) not in (0, 1):
        raise PointsFileError(f"{source}: the 'closed' array must hold one true/false value, "
                              f"got shape {value.shape} of {value.dtype}")
    return bool(value.reshape(-1)[0])
