"""``subdiv serve``: start the interactive scheme designer in the browser.

The command gets the server's config (the app, its timeouts and connection cap) by its
import path, ``subdiv.web.server:server_config``, through uvicorn's importer, the way
``uvicorn module:app`` finds an app, so the CLI does not import the web layer (both sit at
the top of the package and import only what is below them). Without the ``web`` extra it
prints one line naming the command that installs it and exits 2.

Examples
--------
>>> import click
>>> from click.testing import CliRunner
>>> group = click.Group()
>>> register(group)
>>> result = CliRunner().invoke(group, ["serve", "--port", "70000"])
>>> result.exit_code
2
"""

from __future__ import annotations

import importlib.util
import sys

import click

from subdiv.cli.options import _one_line_errors
from subdiv.core.errors import SubdivError

__all__ = ["APP", "CONFIG", "MISSING_EXTRA", "register"]

APP = "subdiv.web.app:create_app"
"""The ASGI app factory uvicorn imports."""
CONFIG = "subdiv.web.server:server_config"
"""The server's config (app, timeouts, connection cap), shared with the test server."""
MISSING_EXTRA = "subdiv serve needs the web extra: pip install 'subdiv[web]'"


class ServeError(SubdivError):
    """The server cannot start: the extra is missing, or the port is taken."""


def _web_available() -> bool:
    return all(importlib.util.find_spec(m) is not None for m in ("starlette", "uvicorn"))


def _bind(host: str, port: int) -> int:
    """Check that ``host:port`` is free (0: pick a free port) and return the port."""
    import errno
    import socket  # here, not at the top: every subdiv command imports this module

    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    try:
        with socket.socket(family) as sock:
            sock.bind((host, port))
            return int(sock.getsockname()[1])
    except OSError as err:
        if err.errno == errno.EADDRINUSE:
            raise ServeError(f"port {port} on {host} is in use; choose another with --port "
                             "(or leave --port out for a free one)") from None
        raise ServeError(f"cannot listen on {host}:{port} ({err.strerror}); check --host"
                         ) from None


def register(main: click.Group) -> None:
    """Add ``subdiv serve`` to the command group."""

    @main.command("serve")
    @click.option("--port", type=click.IntRange(0, 65535), default=0,
                  help="Port to listen on [default: a free one].")
    @click.option("--host", default="127.0.0.1", show_default=True,
                  help="Address to listen on (127.0.0.1 keeps it on this machine).")
    @click.option("--open", "open_browser", is_flag=True,
                  help="Open the page in the default browser.")
    @_one_line_errors
    def serve_command(port: int, host: str, open_browser: bool) -> None:
        """Start the interactive scheme designer and print its URL (Ctrl+C stops it)."""
        import contextlib
        import threading
        import webbrowser

        if not _web_available():
            raise ServeError(MISSING_EXTRA)
        import uvicorn
        from uvicorn.importer import import_from_string

        chosen = _bind(host, port)
        shown = f"[{host}]" if ":" in host else host
        url = f"http://{shown}:{chosen}/"
        configure = import_from_string(CONFIG)
        server = uvicorn.Server(configure(host, chosen))

        def announce() -> None:
            while not server.started and not server.should_exit:
                threading.Event().wait(0.05)
            if server.started:
                click.echo(f"subdiv designer at {url}  (Ctrl+C stops it)")
                if open_browser:
                    webbrowser.open(url)

        threading.Thread(target=announce, daemon=True).start()
        # uvicorn turns Ctrl+C (SIGINT) and SIGTERM into a clean shutdown, then raises the
        # signal again once it has stopped: for the server that is the way to stop
        with contextlib.suppress(KeyboardInterrupt):
            server.run()
        if not server.started:
            sys.exit(2)
        click.echo("subdiv designer stopped", err=True)  # exit status 0: asked to stop
