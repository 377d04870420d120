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

from subdiv.core.lazy import package_exports, public_names

# the public names: one table for every package (subdiv.core.lazy.EXPORTS)
__all__ = public_names("subdiv.io")


__getattr__, __dir__ = package_exports("subdiv.io", globals())


if TYPE_CHECKING:  # static checkers see the names the lazy loader gives
    from subdiv.io.formats import FORMATS, READ_FORMATS
    from subdiv.io.points import (
        WRITE_OVERHEAD_BYTES,
        column_names,
        detect_format,
        read_points,
        read_polygon,
        write_points,
    )
    from subdiv.io.svg import render_svg
