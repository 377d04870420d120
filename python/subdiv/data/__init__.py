"""Control polygons shipped with subdiv (used by the README, the figures and the tests).

They are our own polygons: the papers do not list theirs.

Examples
--------
>>> from subdiv.data import data_path
>>> data_path("star.csv").name
'star.csv'
"""

from __future__ import annotations

from pathlib import Path

from subdiv.core.errors import PointsFileError

__all__ = ["data_path", "names"]

_HERE = Path(__file__).resolve().parent


def names() -> list[str]:
    """File names of the shipped polygons."""
    return sorted(p.name for p in _HERE.iterdir() if p.suffix in (".csv", ".json"))


def data_path(name: str) -> Path:
    """Path of a shipped polygon file, e.g. ``data_path("star.csv")``."""
    if not isinstance(name, str):
        raise PointsFileError(f"a shipped polygon is named by text, got {name!r}")
    path = _HERE / name
    if path.parent != _HERE or not path.is_file():
        raise PointsFileError(f"no shipped polygon {name!r}; available: {', '.join(names())}")
    return path
