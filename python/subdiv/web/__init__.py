"""``subdiv serve``: the interactive scheme designer (needs ``pip install 'subdiv[web]'``).

:mod:`.service` holds the computations (no web framework needed), :mod:`.api` the JSON
endpoints, :mod:`.app` the ASGI app and :func:`.app.serve`; ``static/`` the page.
The endpoints are documented in ``docs/web.md``.
"""

from __future__ import annotations

MISSING_EXTRA = "subdiv serve needs the web extra: pip install 'subdiv[web]'"
"""What ``subdiv serve`` says when starlette or uvicorn is not installed."""


def available() -> bool:
    """True when starlette and uvicorn can be imported.

    Examples
    --------
    >>> isinstance(available(), bool)
    True
    """
    import importlib.util

    return all(importlib.util.find_spec(m) is not None for m in ("starlette", "uvicorn"))
