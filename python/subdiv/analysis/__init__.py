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
"""

from __future__ import annotations

from subdiv.analysis.errors import AnalysisError, LmaxError, NotConvergentError, RangeError
from subdiv.analysis.norms import DEFAULT_LMAX, LMAX_CAP, Certificate, Witness, certify, lstep_norm
from subdiv.analysis.ranges import (
    BRACKET,
    BracketedInterval,
    ExactInterval,
    OneParameterRanges,
    OrderRange,
    Polygon,
    TwoParameterRegions,
    exact_l1_set,
    one_parameter_ranges,
    restrict_to_line,
    two_parameter_regions,
)
from subdiv.analysis.symbols import SpecialValue, SymbolAnalysis, analyse_symbol, difference_mask

__all__ = [
    "BRACKET",
    "DEFAULT_LMAX",
    "LMAX_CAP",
    "AnalysisError",
    "BracketedInterval",
    "Certificate",
    "ExactInterval",
    "LmaxError",
    "NotConvergentError",
    "OneParameterRanges",
    "OrderRange",
    "Polygon",
    "RangeError",
    "SpecialValue",
    "SymbolAnalysis",
    "TwoParameterRegions",
    "Witness",
    "analyse_symbol",
    "certify",
    "difference_mask",
    "exact_l1_set",
    "lstep_norm",
    "one_parameter_ranges",
    "restrict_to_line",
    "two_parameter_regions",
]
