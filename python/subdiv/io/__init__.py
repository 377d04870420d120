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

from typing import TYPE_CHECKING, Any

from subdiv.core.lazy import lazy_exports

# public name -> the module under subdiv.io that defines it
_PUBLIC: dict[str, str] = {
    **dict.fromkeys(("FORMATS", "READ_FORMATS"), "formats"),
    **dict.fromkeys(("WRITE_OVERHEAD_BYTES", "column_names", "detect_format", "read_points",
                     "read_polygon", "render_svg", "write_points"), "points"),
}

__all__ = sorted(_PUBLIC)


__getattr__, __dir__ = lazy_exports(
    "subdiv.io", globals(),
    {name: (f"subdiv.io.{module}", name) for name, module in _PUBLIC.items()})


if TYPE_CHECKING:  # static checkers see the names the lazy loader gives
    from subdiv.io.formats import FORMATS, READ_FORMATS
    from subdiv.io.points import (
        WRITE_OVERHEAD_BYTES,
        column_names,
        detect_format,
        read_points,
        read_polygon,
        render_svg,
        write_points,
    )
