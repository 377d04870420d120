"""Scheme design: families of masks from linear constraints, and the members with the
best certified smoothness (issue 24; docs/design.md).

Examples
--------
>>> from subdiv.design import family
>>> family(length=7, symmetric=True, interpolatory=True, sum_rules=2).parameters
('t',)
"""

from __future__ import annotations

from subdiv.core.lazy import lazy_exports
from subdiv.design.errors import DesignError, InfeasibleDesignError
from subdiv.design.family import Family, design_family, family
from subdiv.design.optimise import DesignResult, optimise

__all__ = ["DesignError", "DesignResult", "Family", "InfeasibleDesignError", "design_family",
           "family", "optimise"]

# submodules load on first use: `subdiv.design.table` works without importing it
__getattr__, __dir__ = lazy_exports(__name__, globals(), {})
