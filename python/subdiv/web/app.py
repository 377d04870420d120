"""The ``subdiv serve`` application: the JSON API and the page, from one ASGI app.

The page (``static/``) is plain HTML, CSS and ES modules shipped inside the package: no
build step, nothing fetched from elsewhere, so it works offline.

Examples
--------
>>> from starlette.testclient import TestClient
>>> with TestClient(create_app()) as client:
...     page = client.get("/")
>>> page.status_code, "subdiv designer" in page.text
(200, True)
"""

from __future__ import annotations

import contextlib
import socket
import threading
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.exceptions import HTTPException
from starlette.requests import Request
from starlette.responses import JSONResponse, Response
from starlette.routing import Mount
from starlette.staticfiles import StaticFiles

from subdiv.web.api import routes

__all__ = ["STATIC", "background_server", "create_app"]

STATIC = Path(__file__).with_name("static")
"""The page's files."""


async def _http_error(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, HTTPException)
    return JSONResponse({"error": f"{exc.detail} ({request.method} {request.url.path})"},
                        status_code=exc.status_code)


async def _internal_error(request: Request, exc: Exception) -> Response:
    # A bug, not bad input: say so in the same shape the page shows inline.
    return JSONResponse({"error": f"internal error: {type(exc).__name__}: {exc}"},
                        status_code=500)


def create_app() -> Starlette:
    """The ASGI app: ``/api/...`` (see ``docs/web.md``) and the page at ``/``."""
    app_routes: list[Any] = [*routes, Mount("/", StaticFiles(directory=STATIC, html=True))]
    return Starlette(routes=app_routes,
                     exception_handlers={HTTPException: _http_error,
                                         Exception: _internal_error})


def _free_port(host: str) -> int:
    with socket.socket(socket.AF_INET6 if ":" in host else socket.AF_INET) as sock:
        sock.bind((host, 0))
        return int(sock.getsockname()[1])


@contextlib.contextmanager
def background_server(host: str = "127.0.0.1") -> Iterator[str]:
    """The real uvicorn server on a free port in a daemon thread; yields its base URL.

    For tests, benchmarks and the screenshot script: the server stops when the block ends.

    Examples
    --------
    >>> import urllib.request
    >>> with background_server() as url:
    ...     reply = urllib.request.urlopen(url + "api/schemes")
    >>> reply.status
    200
    """
    import uvicorn

    port = _free_port(host)
    config = uvicorn.Config(create_app(), host=host, port=port, log_level="warning",
                            lifespan="off")
    server = uvicorn.Server(config)
    thread = threading.Thread(target=server.run, daemon=True)
    thread.start()
    waited = 0.0
    while not server.started:
        if not thread.is_alive() or waited > 20:
            raise RuntimeError(f"the designer server did not start on {host}:{port}")
        threading.Event().wait(0.02)
        waited += 0.02
    try:
        yield f"http://{host}:{port}/"
    finally:
        server.should_exit = True
        thread.join(timeout=10)
