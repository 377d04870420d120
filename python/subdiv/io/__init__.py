# ruff: noqa: F401  (the TYPE_CHECKING imports at the end exist for type checkers only)
"""Reading and writing control polygons and refined points.

Formats: CSV, TSV, JSON, .npy, .npz, OBJ and PLY polylines (read and write) and SVG (write).
Text is written in chunks with a fast float formatter; outputs are replaced atomically
(:mod:`subdiv.core.atomic`).

Examples
--------
>>> from subdiv.io import FORMATS
>>> "csv" in FORMATS and "ply" in FORMATS
True

The names are loaded on first use (PEP 562), so the light :mod:`.formats` (the command
line's ``--format`` choices) does not import numpy.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

# public name -> the module under subdiv.io that defines it
_PUBLIC: dict[str, str] = {
    **dict.fromkeys(("FORMATS", "READ_FORMATS"), "formats"),
    **dict.fromkeys(("WRITE_OVERHEAD_BYTES", "column_names", "detect_format", "read_points",
                     "render_svg", "write_points"), "points"),
}

__all__ = sorted(_PUBLIC)


def __getattr__(name: str) -> Any:
    try:
        module_name = _PUBLIC[name]
    except KeyError:
        raise AttributeError(f"module 'subdiv.io' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f"subdiv.io.{module_name}"), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_PUBLIC))


if TYPE_CHECKING:  # static checkers see the names the lazy loader gives
    from subdiv.io.formats import FORMATS, READ_FORMATS
    from subdiv.io.points import (
        WRITE_OVERHEAD_BYTES,
        column_names,
        detect_format,
        read_points,
        render_svg,
        write_points,
    )
