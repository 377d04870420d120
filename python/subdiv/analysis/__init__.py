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

import importlib
from typing import TYPE_CHECKING, Any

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


def __getattr__(name: str) -> Any:
    try:
        module_name = _PUBLIC[name]
    except KeyError:
        raise AttributeError(f"module 'subdiv.analysis' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f"subdiv.analysis.{module_name}"), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_PUBLIC))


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
