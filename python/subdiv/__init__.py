# ruff: noqa: F401  (the TYPE_CHECKING imports at the end exist for type checkers only)
"""subdiv: stationary subdivision curves, exact where the mathematics is exact.

The public API is small; everything here is documented in its own module. Names are
loaded on first use (PEP 562), so ``import subdiv`` and the command line start without
importing sympy, numpy or scipy until a name that needs them is touched.

Examples
--------
>>> import numpy as np
>>> import subdiv
>>> s = subdiv.scheme("wang-li-2018", t="1/2")
>>> subdiv.refine(s, np.eye(5, 2), levels=1).shape
(10, 2)
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from subdiv.core.lazy import lazy_exports

__version__ = "0.1.0"

# public name -> (module, attribute); attribute None means the module itself
_PUBLIC: dict[str, tuple[str, str | None]] = {
    "plotting": ("subdiv.plotting", None),
    "fractal": ("subdiv.analysis.fractal", None),
    "shape": ("subdiv.analysis.shape", None),
    "surface": ("subdiv.surface", None),
    "data": ("subdiv.data", None),
    "catalogue_entries": ("subdiv.core.catalog", "entries"),
    "scheme_names": ("subdiv.core.catalog", "names"),
    "scheme": ("subdiv.core.catalog", "scheme"),
    "Mask": ("subdiv.core.mask", "Mask"),
    "Scheme": ("subdiv.core.scheme", "Scheme"),
    "data_path": ("subdiv.data", "data_path"),
    "subdivision_matrix": ("subdiv.refinement.matrix", "subdivision_matrix"),
    "BOUNDARY_MODES": ("subdiv.refinement.modes", "BOUNDARY_MODES"),
    "DEFAULT_MEMORY_LIMIT": ("subdiv.refinement.refine", "DEFAULT_MEMORY_LIMIT"),
    "refine": ("subdiv.refinement.refine", "refine"),
    "rust_available": ("subdiv.refinement.refine", "rust_available"),
    "StencilTable": ("subdiv.refinement.stencil", "StencilTable"),
    "refinement_table": ("subdiv.refinement.stencil", "refinement_table"),
    "JSRBudget": ("subdiv.analysis.jsr", "JSRBudget"),
    "JSRResult": ("subdiv.analysis.jsr", "JSRResult"),
    "joint_spectral_radius": ("subdiv.analysis.jsr", "joint_spectral_radius"),
    "hoelder_regularity": ("subdiv.analysis.regularity", "hoelder_regularity"),
    "regularity_grid": ("subdiv.analysis.regularity", "regularity_grid"),
    "regularity_ranges": ("subdiv.analysis.regularity", "regularity_ranges"),
    "regularity_sweep": ("subdiv.analysis.regularity", "regularity_sweep"),
    "reproduction_report": ("subdiv.analysis.reproduction", "reproduction_report"),
    "verify": ("subdiv.checker", "verify"),
}
for _name in ("parse_assignment", "parse_expression", "parse_mask", "parse_rules"):
    _PUBLIC[_name] = ("subdiv.core.parse", _name)
for _name in ("LimitError", "basic_limit_function", "limit_points", "limit_stencil",
              "limit_table", "project_to_limit"):
    _PUBLIC[_name] = ("subdiv.analysis.limit", _name)
for _name in ("BoundaryError", "InvalidArgumentError", "InvalidPointsError", "MaskError",
              "MemoryBudgetError", "OutputBufferError", "ParameterError", "ParseError",
              "PointsFileError", "SchemeError", "SubdivError", "SubdivWarning",
              "UnknownSchemeError"):
    _PUBLIC[_name] = ("subdiv.core.errors", _name)

__all__ = sorted([*_PUBLIC, "__version__"])


__getattr__, __dir__ = lazy_exports("subdiv", globals(), _PUBLIC)


if TYPE_CHECKING:  # static checkers see the names the lazy loader gives

    from subdiv import data, plotting
    from subdiv.analysis import fractal, shape
    from subdiv.analysis.jsr import JSRBudget, JSRResult, joint_spectral_radius
    from subdiv.analysis.limit import (
        LimitError,
        basic_limit_function,
        limit_points,
        limit_stencil,
        limit_table,
        project_to_limit,
    )
    from subdiv.analysis.regularity import (
        hoelder_regularity,
        regularity_grid,
        regularity_ranges,
        regularity_sweep,
    )
    from subdiv.analysis.reproduction import reproduction_report
    from subdiv.checker import verify
    from subdiv.core.catalog import entries as catalogue_entries
    from subdiv.core.catalog import names as scheme_names
    from subdiv.core.catalog import scheme
    from subdiv.core.errors import (
        BoundaryError,
        InvalidArgumentError,
        InvalidPointsError,
        MaskError,
        MemoryBudgetError,
        OutputBufferError,
        ParameterError,
        ParseError,
        PointsFileError,
        SchemeError,
        SubdivError,
        SubdivWarning,
        UnknownSchemeError,
    )
    from subdiv.core.mask import Mask
    from subdiv.core.parse import parse_assignment, parse_expression, parse_mask, parse_rules
    from subdiv.core.scheme import Scheme
    from subdiv.data import data_path
    from subdiv.refinement.matrix import subdivision_matrix
    from subdiv.refinement.modes import BOUNDARY_MODES
    from subdiv.refinement.refine import DEFAULT_MEMORY_LIMIT, refine, rust_available
    from subdiv.refinement.stencil import StencilTable, refinement_table
