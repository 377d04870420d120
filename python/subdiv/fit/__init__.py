"""From data to control points: interpolation, least-squares fitting, decomposition.

* :func:`interpolate`: control points whose limit curve passes through the data;
* :func:`least_squares`: fewer control points fitted to many data points, with a penalty on
  the k-th differences of the control points; :func:`gcv_smoothing` picks its weight;
* :func:`decompose` / :func:`reconstruct`: coarse polygon plus details, and back.

Examples
--------
>>> import numpy as np
>>> import subdiv.fit
>>> t = np.linspace(0, 2 * np.pi, 12, endpoint=False)
>>> fit = subdiv.fit.interpolate("b-spline", np.c_[np.cos(t), np.sin(t)])
>>> fit.control.shape
(12, 2)
"""

from __future__ import annotations

from subdiv.core.lazy import lazy_exports

from .basis import LimitBasis, limit_basis
from .decompose import Decomposition, decompose, reconstruct
from .errors import FitDataError, FitError, IllConditionedError, TooFewPointsError
from .interpolate import InterpolationResult, interpolate
from .least_squares import (
    GCVResult,
    LeastSquaresResult,
    evaluate,
    gcv_smoothing,
    least_squares,
)

__all__ = [
    "Decomposition",
    "FitDataError",
    "FitError",
    "GCVResult",
    "IllConditionedError",
    "InterpolationResult",
    "LeastSquaresResult",
    "LimitBasis",
    "TooFewPointsError",
    "decompose",
    "evaluate",
    "gcv_smoothing",
    "interpolate",
    "least_squares",
    "limit_basis",
    "reconstruct",
]

# submodules load on first use: `subdiv.fit.<module>` works without importing it
__getattr__, __dir__ = lazy_exports(__name__, globals(), {})
