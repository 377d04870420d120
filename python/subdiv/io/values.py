"""Checks shared by the readers and writers of :mod:`.points`: file names, format names,
numeric arrays, and whether an array is finite (a chunk at a time, without a copy).

Internal: the public functions of :mod:`.points` call them on their arguments.

Examples
--------
>>> import numpy as np
>>> _numeric([[0, 1], [2, 3]], "points").dtype, _all_finite(np.array([1.0, np.inf]))
(dtype('float64'), False)
"""

from __future__ import annotations

import math
import os
from typing import Any

import numpy as np

from subdiv.core.errors import InvalidPointsError, PointsFileError

__all__: list[str] = []


def _path(path: Any) -> str:
    """A file name (str or os.PathLike), or ``"-"``."""
    if not isinstance(path, str | os.PathLike):
        raise PointsFileError(f"a file name must be text or a path, got {type(path).__name__}")
    return os.fspath(path)


def _format(fmt: Any, name: str = "fmt") -> str | None:
    if fmt is not None and not isinstance(fmt, str):
        raise PointsFileError(f"{name} must be a format name such as 'csv', got {fmt!r}")
    return fmt


def _numeric(values: Any, name: str, ndims: tuple[int, ...] = (2, 3),
             finite: bool = True) -> np.ndarray:
    """A float array of one of the given dimensions (NaN allowed unless ``finite``)."""
    try:
        if isinstance(values, str) or np.iscomplexobj(values):
            raise TypeError
        arr = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidPointsError(f"{name} must be a numeric array, got {values!r:.80}"
                                 ) from None
    if arr.ndim not in ndims or arr.size == 0:
        raise InvalidPointsError(f"{name} must be a non-empty array with "
                                 f"{' or '.join(map(str, ndims))} dimensions, got shape "
                                 f"{arr.shape}")
    if finite and not np.all(np.isfinite(arr)):
        raise InvalidPointsError(f"{name} contain NaN or infinite values")
    return arr


def _all_finite(arr: np.ndarray) -> bool:
    flat = arr.reshape(-1)
    with np.errstate(over="ignore", invalid="ignore"):
        if math.isfinite(float(np.sum(flat))):  # NaN and inf would make the sum non-finite
            return True
    step = 1 << 20  # the sum overflowed or a value is not finite: look, a chunk at a time
    return all(np.isfinite(flat[i:i + step]).all() for i in range(0, flat.size, step))
