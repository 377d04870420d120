"""Reading and writing control polygons and refined points (CSV, TSV, JSON, NPY, SVG).

Examples
--------
>>> from subdiv.io import FORMATS
>>> "csv" in FORMATS
True
"""

from subdiv.io.points import FORMATS, detect_format, read_points, render_svg, write_points

__all__ = ["FORMATS", "detect_format", "read_points", "render_svg", "write_points"]
