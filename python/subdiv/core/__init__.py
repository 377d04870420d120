"""Exact core: the expression grammar, masks, schemes, the catalogue and the error types.

Pure Python with sympy and fractions; nothing here imports numpy-heavy layers, prints or
reads files. Every layer above converts what a user names into a scheme through
:mod:`subdiv.core.convert`.
"""

from __future__ import annotations

from subdiv.core.lazy import lazy_exports

# submodules load on first use: `subdiv.core.<module>` works without importing it
__getattr__, __dir__ = lazy_exports(__name__, globals(), {})
