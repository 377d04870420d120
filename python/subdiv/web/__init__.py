"""``subdiv serve``: the interactive scheme designer (needs ``pip install 'subdiv[web]'``).

:mod:`.service` holds the computations (no web framework needed), :mod:`.api` the JSON
endpoints, :mod:`.app` the ASGI app; ``static/`` the page. The command itself is
:mod:`subdiv.cli.serve`.
The endpoints are documented in ``docs/web.md``.
"""

from __future__ import annotations

from subdiv.core.lazy import lazy_exports

# submodules load on first use: `subdiv.web.<module>` works without importing it
__getattr__, __dir__ = lazy_exports(__name__, globals(), {})
