"""Error types of :mod:`subdiv.analysis` (subclasses of :class:`subdiv.core.errors.SubdivError`).

Examples
--------
>>> from subdiv.core.errors import SubdivError
>>> issubclass(RangeError, SubdivError)
True
"""

from __future__ import annotations

from subdiv.core.errors import SubdivError

__all__ = ["AnalysisError", "LmaxError", "NotConvergentError", "RangeError"]


class AnalysisError(SubdivError):
    """A request the smoothness analysis cannot serve as asked."""


class NotConvergentError(AnalysisError):
    """The mask fails the sum rules (or a difference scheme asked for does not exist)."""


class RangeError(AnalysisError):
    """A parameter-range request on a missing parameter, or an empty or reversed interval."""


class LmaxError(AnalysisError):
    """An iteration count L outside ``1 .. LMAX_CAP``."""
