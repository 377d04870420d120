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

from subdiv.core.lazy import lazy_exports

# public name -> the module under subdiv.analysis that defines it
_PUBLIC: dict[str, str] = {
    **dict.fromkeys(("AnalysisError", "LmaxError", "NotConvergentError", "RangeError"),
                    "errors"),
    **dict.fromkeys(("DEFAULT_LMAX", "LMAX_CAP"), "lmax"),
    **dict.fromkeys(("Certificate", "Witness", "certify", "lstep_norm"), "norms"),
    **dict.fromkeys(("BRACKET", "BracketedInterval", "ExactInterval", "OneParameterRanges",
                     "OrderRange", "Polygon", "TwoParameterRegions", "exact_l1_set",
                     "one_parameter_ranges", "restrict_to_line", "two_parameter_regions"),
                    "ranges"),
    **dict.fromkeys(("SpecialValue", "SymbolAnalysis", "analyse_symbol", "difference_mask"),
                    "symbols"),
}

__all__ = sorted(_PUBLIC)


__getattr__, __dir__ = lazy_exports(
    "subdiv.analysis", globals(),
    {name: (f"subdiv.analysis.{module}", name) for name, module in _PUBLIC.items()})


if TYPE_CHECKING:  # static checkers see the names the lazy loader gives
    from subdiv.analysis.errors import AnalysisError, LmaxError, NotConvergentError, RangeError
    from subdiv.analysis.lmax import DEFAULT_LMAX, LMAX_CAP
    from subdiv.analysis.norms import Certificate, Witness, certify, lstep_norm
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
    from subdiv.analysis.symbols import (
        SpecialValue,
        SymbolAnalysis,
        analyse_symbol,
        difference_mask,
    )
