"""The point-file format names, with no heavy imports.

The one definition of the format lists: :mod:`subdiv.io.points` reads and writes them, and
the command line builds its ``--format`` choices from them without importing numpy.

Examples
--------
>>> "ply" in READ_FORMATS and "svg" not in READ_FORMATS
True
>>> set(READ_FORMATS) < set(FORMATS)
True
>>> special_file("/"), special_file("/no/such/file")
('a directory', None)
"""

from __future__ import annotations

from subdiv.core.paths import special_file

__all__ = ["FORMATS", "READ_FORMATS", "special_file"]

FORMATS = ("csv", "tsv", "json", "npy", "npz", "obj", "ply", "svg")
"""Formats points can be written in."""

READ_FORMATS = ("csv", "tsv", "json", "npy", "npz", "obj", "ply")
"""Formats points can be read from (every written format but SVG)."""
