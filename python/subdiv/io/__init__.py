"""Reading and writing control polygons and refined points.

Formats: CSV, TSV, JSON, .npy, .npz, OBJ and PLY polylines (read and write) and SVG (write).
Text is written in chunks with a fast float formatter; outputs are replaced atomically
(:mod:`subdiv.core.atomic`).

Examples
--------
>>> from subdiv.io import FORMATS
>>> "csv" in FORMATS and "ply" in FORMATS
True
"""

from subdiv.io.points import (
    FORMATS,
    READ_FORMATS,
    WRITE_OVERHEAD_BYTES,
    detect_format,
    read_points,
    render_svg,
    write_points,
)

__all__ = ["FORMATS", "READ_FORMATS", "WRITE_OVERHEAD_BYTES", "detect_format", "read_points",
           "render_svg", "write_points"]
