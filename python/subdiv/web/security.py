"""What keeps ``subdiv serve`` local: one ASGI middleware for Host, Origin and headers.

A web page the user opens elsewhere can make the browser send requests to the designer
(a cross-site ``POST`` with ``text/plain`` needs no preflight), or rename itself to the
designer's address by DNS rebinding. :class:`LocalOnly` refuses both:

- **Host.** Only a ``Host`` header naming the server itself is served: ``127.0.0.1``,
  ``localhost``, ``[::1]``, the IP address the connection arrived at, or a name given in
  ``hosts`` (the ``--host`` value), each with the server's port. Anything else gets 421.
- **POST.** A body must be ``application/json`` (415 otherwise), which a cross-site page
  cannot send without a preflight the server never grants; an ``Origin`` header, when
  present, must be the page's own origin (403 otherwise).
- **Headers.** Every answer carries :data:`HEADERS`: a Content-Security-Policy of
  ``default-src 'self'`` with ``frame-ancestors 'none'`` (no framing, no foreign scripts),
  ``X-Content-Type-Options: nosniff``, ``X-Frame-Options: DENY`` and
  ``Referrer-Policy: no-referrer``.

Refusals are ``{"error": message}`` as every API failure is.

Examples
--------
>>> from starlette.applications import Starlette
>>> from starlette.testclient import TestClient
>>> app = LocalOnly(Starlette(), hosts=["127.0.0.1"])
>>> with TestClient(app, base_url="http://evil.example:8000") as client:
...     reply = client.get("/")
>>> reply.status_code, reply.json()["error"][:34]
(421, "Host 'evil.example:8000' is not th")
"""

from __future__ import annotations

import contextlib
import ipaddress
import json
from collections.abc import Awaitable, Callable, Iterable, MutableMapping
from typing import Any

__all__ = ["CSP", "HEADERS", "LOCAL_NAMES", "LocalOnly", "allowed_host", "same_origin"]

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]

LOCAL_NAMES = ("127.0.0.1", "localhost", "::1")
"""Host names always taken as this machine."""
CSP = ("default-src 'self'; img-src 'self' data: blob:; object-src 'none'; "
       "base-uri 'none'; form-action 'self'; frame-ancestors 'none'")
"""The page's Content-Security-Policy: its own files only (the favicon is a data: URL)."""
HEADERS = (
    (b"content-security-policy", CSP.encode()),
    (b"x-content-type-options", b"nosniff"),
    (b"x-frame-options", b"DENY"),
    (b"referrer-policy", b"no-referrer"),
    (b"cross-origin-resource-policy", b"same-origin"),
)
"""Headers added to every answer."""
_BODY_METHODS = {"POST", "PUT", "PATCH", "DELETE"}


def _split_host(value: str) -> tuple[str, int | None] | None:
    """``("name", port)`` of a Host header value, or None where it is malformed."""
    value = value.strip().lower()
    if value.startswith("["):
        end = value.find("]")
        if end < 0:
            return None
        name, rest = value[1:end], value[end + 1:]
    else:
        name, sep, port_text = value.rpartition(":")
        if not sep:
            name, port_text = value, ""
        rest = ":" + port_text if sep else ""
    if not name:
        return None
    if not rest:
        return name, None
    if not rest.startswith(":") or not rest[1:].isdigit() or len(rest) > 6:
        return None
    return name, int(rest[1:])


def allowed_host(value: str, server: tuple[str, int | None] | None,
                 hosts: Iterable[str] = ()) -> bool:
    """Whether a ``Host`` header value names this server (see the module docstring).

    ``server`` is the ASGI scope's ``(address, port)`` of the socket the request came in
    on; a Host without a port stands for port 80.

    Examples
    --------
    >>> allowed_host("localhost:8000", ("127.0.0.1", 8000))
    True
    >>> allowed_host("localhost:8001", ("127.0.0.1", 8000))
    False
    >>> allowed_host("attacker.example:8000", ("127.0.0.1", 8000))
    False
    >>> allowed_host("[::1]:8000", ("::1", 8000)), allowed_host("box.lan:80", ("10.0.0.2", 80),
    ...                                                         hosts=["box.lan"])
    (True, True)
    """
    parsed = _split_host(value)
    if parsed is None:
        return False
    name, port = parsed
    names = {*LOCAL_NAMES, *(h.strip("[]").lower() for h in hosts)}
    server_port = None
    if server is not None:
        server_port = server[1]
        with contextlib.suppress(ValueError):  # a socket's address, not a test client's name
            names.add(str(ipaddress.ip_address(str(server[0]).strip("[]"))))
    if name not in names or name in ("0.0.0.0", "::"):
        return False
    return server_port is None or (port if port is not None else 80) == server_port


def same_origin(origin: str, host: str, scheme: str = "http") -> bool:
    """Whether an ``Origin`` header is the page's own origin, ``scheme://host``.

    Examples
    --------
    >>> same_origin("http://127.0.0.1:8000", "127.0.0.1:8000")
    True
    >>> same_origin("https://attacker.example", "127.0.0.1:8000"), same_origin("null", "x")
    (False, False)
    """
    return origin.strip().lower() == f"{scheme}://{host.strip().lower()}"


def _header(scope: Scope, name: bytes) -> str | None:
    for key, value in scope.get("headers", ()):
        if key.lower() == name:
            return bytes(value).decode("latin-1")
    return None


class LocalOnly:
    """ASGI middleware: the Host and Origin checks and the security headers.

    Parameters
    ----------
    app
        The ASGI app it guards.
    hosts
        Further host names the server answers to (the ``--host`` value); the local names
        and the address of the socket are always allowed.

    Examples
    --------
    >>> from starlette.applications import Starlette
    >>> from starlette.testclient import TestClient
    >>> with TestClient(LocalOnly(Starlette()), base_url="http://127.0.0.1") as client:
    ...     reply = client.post("/api/x", content=b"{}", headers={"content-type": "text/plain"})
    >>> reply.status_code, reply.headers["x-content-type-options"]
    (415, 'nosniff')
    """

    def __init__(self, app: ASGIApp, hosts: Iterable[str] = ()) -> None:
        self.app = app
        self.hosts = tuple(hosts)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        refusal = self.refusal(scope)
        if refusal is not None:
            status, message = refusal
            await self._refuse(send, status, message)
            return

        async def send_with_headers(message: Message) -> None:
            if message["type"] == "http.response.start":
                present = {bytes(k).lower() for k, _ in message.get("headers", ())}
                message["headers"] = [*message.get("headers", ()),
                                      *(h for h in HEADERS if h[0] not in present)]
            await send(message)

        await self.app(scope, receive, send_with_headers)

    def refusal(self, scope: Scope) -> tuple[int, str] | None:
        """``(status, message)`` when the request must be refused, else None."""
        host = _header(scope, b"host")
        server = scope.get("server")
        if host is None:
            return 400, "the request has no Host header"
        if not allowed_host(host, server, self.hosts):
            port = server[1] if server else ""
            return 421, (f"Host {host!r} is not this server's address; open the designer "
                         f"at http://127.0.0.1:{port}/ (or the address given to --host)")
        if scope["method"] in _BODY_METHODS:
            origin = _header(scope, b"origin")
            if origin is not None and not same_origin(origin, host, scope.get("scheme",
                                                                              "http")):
                return 403, (f"a request from the page at {origin!r} is refused: the "
                             "designer answers its own page only")
            kind = (_header(scope, b"content-type") or "").split(";")[0].strip().lower()
            if kind != "application/json":
                return 415, (f"the request body must be sent as application/json, not "
                             f"{kind or 'without a Content-Type'}")
        return None

    @staticmethod
    async def _refuse(send: Send, status: int, message: str) -> None:
        body = json.dumps({"error": message}).encode()
        await send({"type": "http.response.start", "status": status,
                    "headers": [(b"content-type", b"application/json"),
                                (b"content-length", str(len(body)).encode()),
                                (b"connection", b"close"), *HEADERS]})
        await send({"type": "http.response.body", "body": body})
