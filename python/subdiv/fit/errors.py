"""Exception types of :mod:`subdiv.fit`.

All are :class:`subdiv.core.errors.SubdivError` subclasses, so ``except SubdivError`` catches them.

Examples
--------
>>> from subdiv.core.errors import SubdivError
>>> issubclass(IllConditionedError, FitError) and issubclass(FitError, SubdivError)
True
"""

from __future__ import annotations

from subdiv.core.errors import InvalidPointsError, SubdivError

__all__ = ["FitDataError", "FitError", "IllConditionedError", "TooFewPointsError"]


class FitError(SubdivError):
    """A fitting request that cannot be carried out as asked."""


class FitDataError(FitError, InvalidPointsError):
    """Data unusable for a fit: not a finite (n, d) array, NaN or inf, repeated consecutive
    points under chord-length or centripetal parameters, bad parameter values."""


class TooFewPointsError(FitDataError):
    """Fewer data points than the scheme's stencil, the boundary rule or ``n_control`` needs."""


class IllConditionedError(FitError):
    """A linear system that is singular or too ill-conditioned to solve reliably.

    Attributes
    ----------
    condition : float
        The (estimated) condition number; ``inf`` for a singular system.
    """

    def __init__(self, message: str, condition: float) -> None:
        self.condition = condition
        super().__init__(message)
