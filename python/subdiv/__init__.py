"""subdiv: stationary subdivision curves, exact where the mathematics is exact.

The public API is small; everything here is documented in its own module.

Examples
--------
>>> import numpy as np
>>> import subdiv
>>> s = subdiv.scheme("wang-li-2018", t="1/2")
>>> subdiv.refine(s, np.eye(5, 2), levels=1).shape
(10, 2)
"""

from __future__ import annotations

from subdiv import plotting
from subdiv.analysis import fractal, shape
from subdiv.core.catalog import entries as catalogue_entries
from subdiv.core.catalog import names as scheme_names
from subdiv.core.catalog import scheme
from subdiv.core.errors import (
    BoundaryError,
    InvalidPointsError,
    MaskError,
    MemoryBudgetError,
    ParameterError,
    ParseError,
    PointsFileError,
    SchemeError,
    SubdivError,
    UnknownSchemeError,
)
from subdiv.core.mask import Mask
from subdiv.core.parse import parse_assignment, parse_expression, parse_mask, parse_rules
from subdiv.core.scheme import Scheme
from subdiv.data import data_path
from subdiv.refinement.matrix import subdivision_matrix
from subdiv.refinement.plan import BOUNDARY_MODES
from subdiv.refinement.refine import DEFAULT_MEMORY_LIMIT, refine, rust_available

__version__ = "0.1.0"

__all__ = [
    "BOUNDARY_MODES",
    "DEFAULT_MEMORY_LIMIT",
    "BoundaryError",
    "InvalidPointsError",
    "Mask",
    "MaskError",
    "MemoryBudgetError",
    "ParameterError",
    "ParseError",
    "PointsFileError",
    "Scheme",
    "SchemeError",
    "SubdivError",
    "UnknownSchemeError",
    "__version__",
    "catalogue_entries",
    "data_path",
    "fractal",
    "parse_assignment",
    "parse_expression",
    "parse_mask",
    "parse_rules",
    "plotting",
    "refine",
    "rust_available",
    "scheme",
    "scheme_names",
    "shape",
    "subdivision_matrix",
]
from subdiv.analysis.jsr import JSRBudget, JSRResult, joint_spectral_radius
from subdiv.analysis.limit import (
    LimitError,
    basic_limit_function,
    limit_points,
    limit_stencil,
    project_to_limit,
)
from subdiv.analysis.regularity import (
    hoelder_regularity,
    regularity_grid,
    regularity_ranges,
    regularity_sweep,
)
from subdiv.analysis.reproduction import reproduction_report

__all__ += [
    "JSRBudget",
    "JSRResult",
    "LimitError",
    "basic_limit_function",
    "hoelder_regularity",
    "joint_spectral_radius",
    "limit_points",
    "limit_stencil",
    "project_to_limit",
    "regularity_grid",
    "regularity_ranges",
    "regularity_sweep",
    "reproduction_report",
]
from subdiv.analysis.limit import limit_table  # noqa: E402
from subdiv.refinement.refine import InvalidArgumentError, OutputBufferError  # noqa: E402
from subdiv.refinement.stencil import StencilTable, refinement_table  # noqa: E402

__all__ += ["InvalidArgumentError", "OutputBufferError", "StencilTable", "limit_table",
            "refinement_table"]
