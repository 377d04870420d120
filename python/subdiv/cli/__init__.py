"""The ``subdiv`` command line: one module per command group, shared options in
:mod:`subdiv.cli.options`, the group in :mod:`subdiv.cli.main`.
"""

from subdiv.cli.main import main
from subdiv.core.lazy import lazy_exports

__all__ = ["main"]

# submodules load on first use: `subdiv.cli.<module>` works without importing it
__getattr__, __dir__ = lazy_exports(__name__, globals(), {})
