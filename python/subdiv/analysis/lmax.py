"""The bounds on L of the L-step norm criterion, with no heavy imports.

The one definition: :mod:`subdiv.analysis.norms` enforces them, and the command line shows
them in ``--lmax`` help without importing sympy (``subdiv --help`` stays fast).

Examples
--------
>>> DEFAULT_LMAX <= LMAX_CAP
True
"""

from __future__ import annotations

__all__ = ["DEFAULT_LMAX", "LMAX_CAP"]

DEFAULT_LMAX = 8
"""Default largest L tried."""
LMAX_CAP = 14
"""Largest L accepted (the L-step mask has about len(a) * m^L coefficients)."""
