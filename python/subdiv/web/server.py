"""How uvicorn runs the designer: one config for ``subdiv serve`` and the test server.

:func:`server_config` is the only place uvicorn is configured; ``subdiv serve`` reaches
it through uvicorn's import string (``subdiv.web.server:server_config``), and
:func:`subdiv.web.app.background_server` calls it directly. It bounds what a client can
hold:

- **Slow requests.** A request (line, headers and body) must arrive whole within
  :data:`REQUEST_TIMEOUT` seconds of its first byte, or of the connection opening; a
  client sending one byte a second is cut off then (:class:`LocalProtocol`).
- **Idle connections.** A kept-alive connection with no new request is closed after
  :data:`KEEP_ALIVE` seconds (uvicorn's ``timeout_keep_alive``).
- **Many connections.** At most :data:`MAX_CONNECTIONS` stay open: a new one closes the
  longest-waiting connection that has no request in progress, so a thousand half-open
  sockets cannot lock a page out; beyond that uvicorn answers 503
  (``limit_concurrency``), and the listen backlog is :data:`BACKLOG`.
- **Log floods.** Each kind of log line (a failed ``accept()``, an invalid request, a
  503) is written once per :data:`LOG_INTERVAL` seconds, with the count of the ones held
  back (:class:`OncePerInterval`).

Examples
--------
>>> config = server_config("127.0.0.1", 8000)
>>> config.timeout_keep_alive, config.backlog == BACKLOG
(5, True)
"""

from __future__ import annotations

import asyncio
import logging
import resource
import time
from typing import Any

import h11
import uvicorn
from uvicorn.protocols.http.h11_impl import H11Protocol

__all__ = ["BACKLOG", "KEEP_ALIVE", "LOG_INTERVAL", "MAX_CONNECTIONS", "REQUEST_TIMEOUT",
           "LocalProtocol", "OncePerInterval", "server_config"]

REQUEST_TIMEOUT = 10.0
"""Seconds a client has to send a whole request (headers and body)."""
KEEP_ALIVE = 5
"""Seconds an idle kept-alive connection stays open."""
MAX_CONNECTIONS = 256
"""Connections held open at once (fewer where the open-file limit is low)."""
BACKLOG = 128
"""Connections the kernel queues before the server accepts them."""
LOG_INTERVAL = 60.0
"""Seconds between two log lines of the same kind."""
_READING = (h11.IDLE, h11.SEND_BODY)


class OncePerInterval(logging.Filter):
    """Let one record of each kind (logger and message template) through per interval.

    The next record let through says how many were held back.

    Examples
    --------
    >>> log = logging.getLogger("subdiv.example")
    >>> gate = OncePerInterval(interval=60)
    >>> [gate.filter(log.makeRecord(log.name, 30, "", 0, "accept failed", (), None))
    ...  for _ in range(3)]
    [True, False, False]
    """

    def __init__(self, interval: float = LOG_INTERVAL) -> None:
        super().__init__()
        self.interval = interval
        self._seen: dict[tuple[str, str], tuple[float, int]] = {}

    def filter(self, record: logging.LogRecord) -> bool:
        key = (record.name, str(record.msg))
        now = time.monotonic()
        last, held = self._seen.get(key, (-float("inf"), 0))
        if now - last < self.interval:
            self._seen[key] = (last, held + 1)
            return False
        self._seen[key] = (now, 0)
        if held:
            record.msg = f"{record.msg} ({held} more like this in the last " \
                         f"{self.interval:g} s were not logged)"
        return True


class LocalProtocol(H11Protocol):
    """uvicorn's h11 protocol with a deadline for reading a request and a connection cap.

    The class attributes are set by :func:`server_config` on a subclass.
    """

    request_timeout: float = REQUEST_TIMEOUT
    max_connections: int = MAX_CONNECTIONS

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._read_timer: asyncio.TimerHandle | None = None
        self._opened = time.monotonic()

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        super().connection_made(transport)
        self._arm()
        if len(self.connections) > self.max_connections:
            self._evict()

    def connection_lost(self, exc: Exception | None) -> None:
        self._disarm()
        super().connection_lost(exc)

    def data_received(self, data: bytes) -> None:
        if self._read_timer is None and self.conn.their_state in _READING:
            self._arm()  # the first bytes of a new request on a kept-alive connection
        super().data_received(data)
        if self.conn.their_state not in _READING:
            self._disarm()  # the request is read (or the connection is done)

    def _arm(self) -> None:
        self._disarm()
        self._read_timer = self.loop.call_later(self.request_timeout, self._read_timeout)

    def _disarm(self) -> None:
        if self._read_timer is not None:
            self._read_timer.cancel()
            self._read_timer = None

    def _read_timeout(self) -> None:
        self._read_timer = None
        if self.conn.their_state in _READING and not self.transport.is_closing():
            self.transport.abort()

    def _waiting(self) -> bool:
        """True while no request of this connection is being answered."""
        return self.cycle is None or self.cycle.response_complete

    def _evict(self) -> None:
        idle = sorted((c for c in self.connections
                       if isinstance(c, LocalProtocol) and c is not self and c._waiting()
                       and not c.transport.is_closing()), key=lambda c: c._opened)
        for victim in idle[:len(self.connections) - self.max_connections]:
            victim.transport.abort()


def _connection_cap(wanted: int) -> int:
    soft, _ = resource.getrlimit(resource.RLIMIT_NOFILE)
    if soft == resource.RLIM_INFINITY:
        return wanted
    # room for the listen backlog, which asyncio accepts in one go, and the server's files
    return max(8, min(wanted, (soft - BACKLOG - 64) // 2))


def server_config(host: str = "127.0.0.1", port: int = 0, *, log_level: str = "warning",
                  request_timeout: float = REQUEST_TIMEOUT, keep_alive: int = KEEP_ALIVE,
                  max_connections: int = MAX_CONNECTIONS,
                  log_interval: float = LOG_INTERVAL, jobs: Any = None) -> uvicorn.Config:
    """The uvicorn config of the designer on ``host:port`` (the app included).

    The keyword arguments exist for tests, which use short timeouts; ``jobs`` is the
    app's :class:`.jobs.JobPool` (a default one if None).

    Examples
    --------
    >>> server_config("::1", 8000, request_timeout=2).http.request_timeout
    2
    """
    from subdiv.web.app import create_app

    cap = _connection_cap(max_connections)
    protocol = type("LocalProtocol", (LocalProtocol,), {"request_timeout": request_timeout,
                                                        "max_connections": cap})
    config = uvicorn.Config(create_app(hosts=[host], jobs=jobs), host=host, port=port,
                            log_level=log_level, http=protocol, ws="none",
                            lifespan="on", timeout_keep_alive=keep_alive, backlog=BACKLOG,
                            limit_concurrency=cap + 64, timeout_graceful_shutdown=5)
    for name in ("asyncio", "uvicorn.error", "uvicorn.access"):
        logger = logging.getLogger(name)
        for old in [f for f in logger.filters if isinstance(f, OncePerInterval)]:
            logger.removeFilter(old)
        logger.addFilter(OncePerInterval(log_interval))
    return config
