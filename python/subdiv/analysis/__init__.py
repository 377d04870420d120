# ruff: noqa: F401  (the TYPE_CHECKING imports at the end exist for type checkers only)
"""Smoothness analysis as in the papers: exact symbols, norm certificates, parameter ranges.

* :mod:`.symbols` -- sum rules, the factor ``1 + z + ... + z^{m-1}``, difference masks.
* :mod:`.norms` -- ``||((1/m) S_{n+1})^L||_inf`` and the C^n certificate (sufficient only).
* :mod:`.ranges` -- exact L = 1 ranges of one parameter, bracketed L > 1 ranges, exact
  polygons and grid maps for two parameters.

Examples
--------
>>> from subdiv.core.catalog import scheme
>>> from subdiv.analysis import certify
>>> certify(scheme("chaikin").mask).smoothness
1

The names below are loaded on first use (PEP 562), so importing a light module such as
:mod:`.lmax` (the command line's ``--lmax`` help) does not import sympy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from subdiv.core.lazy import package_exports, public_names

# the public names: one table for every package (subdiv.core.lazy.EXPORTS)
__all__ = public_names("subdiv.analysis")


__getattr__, __dir__ = package_exports("subdiv.analysis", globals())


if TYPE_CHECKING:  # static checkers see the names the lazy loader gives
    from subdiv.analysis.errors import AnalysisError, LmaxError, NotConvergentError, RangeError
    from subdiv.analysis.lmax import DEFAULT_LMAX, LMAX_CAP
    from subdiv.analysis.norms import Certificate, Witness, certify, lstep_norm
    from subdiv.analysis.ranges import (
        BRACKET,
        BracketedInterval,
        OneParameterRanges,
        OrderRange,
        one_parameter_ranges,
        restrict_to_line,
    )
    from subdiv.analysis.ranges_exact import ExactInterval, exact_l1_set
    from subdiv.analysis.ranges_regions import Polygon, TwoParameterRegions, two_parameter_regions
    from subdiv.analysis.symbols import (
        SpecialValue,
        SymbolAnalysis,
        analyse_symbol,
        difference_mask,
    )
