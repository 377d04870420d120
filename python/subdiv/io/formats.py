"""The point-file format names, with no heavy imports.

The one definition of the format lists: :mod:`subdiv.io.points` reads and writes them, and
the command line builds its ``--format`` choices from them without importing numpy.

Examples
--------
>>> "ply" in READ_FORMATS and "svg" not in READ_FORMATS
True
>>> set(READ_FORMATS) < set(FORMATS)
True
"""

from __future__ import annotations

__all__ = ["FORMATS", "READ_FORMATS"]

FORMATS = ("csv", "tsv", "json", "npy", "npz", "obj", "ply", "svg")
"""Formats points can be written in."""

READ_FORMATS = ("csv", "tsv", "json", "npy", "npz", "obj", "ply")
"""Formats points can be read from (every written format but SVG)."""
