"""Error types of :mod:`subdiv.design` (subclasses of :class:`subdiv.core.errors.SubdivError`).

Examples
--------
>>> from subdiv.core.errors import SubdivError
>>> issubclass(InfeasibleDesignError, DesignError) and issubclass(DesignError, SubdivError)
True
"""

from __future__ import annotations

from subdiv.core.errors import SubdivError

__all__ = ["DesignError", "InfeasibleDesignError"]


class DesignError(SubdivError):
    """A design request that cannot be served as asked (bad constraint, too many free
    parameters to search, a family that is not affine in its parameters)."""


class InfeasibleDesignError(DesignError):
    """Constraints that no mask satisfies.

    Attributes
    ----------
    conflicting : tuple of str
        A smallest set of the constraints that already has no solution (dropping any one
        of them leaves a solvable system).
    """

    def __init__(self, message: str, conflicting: tuple[str, ...] = ()) -> None:
        self.conflicting = conflicting
        super().__init__(message)
