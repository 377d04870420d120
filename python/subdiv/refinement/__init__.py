"""Refinement: plans, the numpy reference backend, the fused Rust kernel, matrices and
stencil tables. Needs only :mod:`subdiv.core`.
"""

from __future__ import annotations

from subdiv.core.lazy import lazy_exports

# submodules load on first use: `subdiv.refinement.<module>` works without importing it
__getattr__, __dir__ = lazy_exports(__name__, globals(), {})
