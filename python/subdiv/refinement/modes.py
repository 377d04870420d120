"""Boundary modes of open refinement, with no heavy imports.

The one definition of the mode names: :mod:`subdiv.refinement.plan` uses them, and the
command line builds its ``--boundary`` choices from them without importing numpy or sympy
(``subdiv --help`` stays fast).

Examples
--------
>>> BOUNDARY_MODES
('interior', 'reflect', 'linear')
>>> GHOST_MODE_CODES["linear"]
2
"""

from __future__ import annotations

__all__ = ["BOUNDARY_MODES", "GHOST_MODE_CODES"]

BOUNDARY_MODES = ("interior", "reflect", "linear")
"""End treatments of open polygons (:mod:`subdiv.refinement.plan` describes each)."""

GHOST_MODE_CODES = {"interior": 0, "reflect": 1, "linear": 2}
"""The kernels' integer code of each boundary mode."""
