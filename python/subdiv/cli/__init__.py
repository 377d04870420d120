"""The ``subdiv`` command line: one module per command group, shared options in
:mod:`subdiv.cli.options`, the group in :mod:`subdiv.cli.main`.
"""

from subdiv.cli.main import main

__all__ = ["main"]
