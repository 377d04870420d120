"""``subdiv serve``: the interactive scheme designer (needs ``pip install 'subdiv[web]'``).

:mod:`.service` holds the computations (no web framework needed), :mod:`.api` the JSON
endpoints, :mod:`.app` the ASGI app; ``static/`` the page. The command itself is
:mod:`subdiv.cli.serve`.
The endpoints are documented in ``docs/web.md``.
"""

from __future__ import annotations
