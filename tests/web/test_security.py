"""A local server that stays local: Host and Origin checks, body type, security headers,
timeouts for slow and idle clients, and a connection cap, against the real server.

Requests a browser cannot send (a foreign Host, one byte a second, a socket that never
speaks) go through raw sockets. No timing assertions: a slow client must be cut off
before it has sent its request, an idle one before the test's own socket timeout.
"""

from __future__ import annotations

import json
import os
import resource
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path
from urllib.parse import urlsplit

import pytest

pytest.importorskip("uvicorn")

from subdiv.web import security
from subdiv.web.app import background_server

ROOT = Path(__file__).resolve().parents[2]
CHAIKIN = json.dumps({"scheme": "chaikin", "points": [[0, 0], [1, 0], [1, 1]],
                      "levels": 1}).encode()


@pytest.fixture(scope="module")
def server():
    with background_server(request_timeout=2, keep_alive=1) as url:
        yield url


def address(url: str) -> tuple[str, int]:
    parts = urlsplit(url)
    return parts.hostname, parts.port


def raw(url: str, head: str, body: bytes = b"", timeout: float = 20) -> tuple[int, dict, bytes]:
    """Send one request as bytes; return (status, headers, body) of the answer."""
    with socket.create_connection(address(url), timeout=timeout) as sock:
        sock.sendall(head.replace("\n", "\r\n").encode() + b"\r\n" + body)
        data = b""
        while b"\r\n\r\n" not in data or len(data.split(b"\r\n\r\n", 1)[1]) < int(
                _headers(data).get("content-length", "0")):
            chunk = sock.recv(65536)
            if not chunk:
                break
            data += chunk
    head_part, _, rest = data.partition(b"\r\n\r\n")
    return int(head_part.split()[1]), _headers(data), rest


def _headers(data: bytes) -> dict[str, str]:
    lines = data.split(b"\r\n\r\n", 1)[0].decode("latin-1").split("\r\n")[1:]
    return {k.strip().lower(): v.strip() for k, _, v in (line.partition(":") for line in lines)}


def closed_within(sock: socket.socket, seconds: float) -> bool:
    """Whether the server closes ``sock`` (EOF or reset) before ``seconds`` pass."""
    sock.settimeout(seconds)
    try:
        while sock.recv(65536):
            pass
    except TimeoutError:
        return False
    except ConnectionResetError:
        return True
    return True


# --- Host and Origin -------------------------------------------------------------------


@pytest.mark.parametrize("name", ["127.0.0.1", "localhost", "LOCALHOST"])
def test_the_local_names_are_served(server, name):
    _, port = address(server)
    status, _, body = raw(server, f"GET /api/schemes HTTP/1.1\nHost: {name}:{port}\n"
                                  "Connection: close\n")
    assert status == 200 and b"wang-li-2018" in body


@pytest.mark.parametrize("host", ["attacker.example:{port}", "127.0.0.1:{other}",
                                  "attacker.example", "0.0.0.0:{port}", "127.0.0.1:x",
                                  "127.0.0.1.attacker.example:{port}"])
def test_a_foreign_host_header_is_refused(server, host):
    # DNS rebinding: the browser sends the attacker's name with the server's address
    _, port = address(server)
    value = host.format(port=port, other=port + 1)
    status, headers, body = raw(server, f"GET /api/schemes HTTP/1.1\nHost: {value}\n"
                                        "Connection: close\n")
    assert status == 421, body
    assert "not this server's address" in json.loads(body)["error"]
    assert "content-security-policy" in headers


def test_a_missing_host_header_is_refused(server):
    status, _, body = raw(server, "GET /api/schemes HTTP/1.0\n")
    assert status == 400 and "Host" in json.loads(body)["error"]


def test_a_cross_site_text_plain_post_is_not_computed(server):
    # what a form or fetch() from another site can send without a preflight
    _, port = address(server)
    for kind in ("text/plain", "application/x-www-form-urlencoded", "multipart/form-data"):
        status, _, body = raw(server, f"POST /api/refine HTTP/1.1\nHost: 127.0.0.1:{port}\n"
                                      f"Content-Type: {kind}\nOrigin: https://attacker.example\n"
                                      f"Content-Length: {len(CHAIKIN)}\nConnection: close\n",
                              CHAIKIN)
        assert status in (403, 415), (kind, body)
        assert "points" not in json.loads(body)


def test_a_post_needs_the_json_content_type(server):
    _, port = address(server)
    for kind in ("text/plain", None):
        line = f"Content-Type: {kind}\n" if kind else ""
        status, _, body = raw(server, f"POST /api/refine HTTP/1.1\nHost: 127.0.0.1:{port}\n"
                                      f"{line}Content-Length: {len(CHAIKIN)}\n"
                                      "Connection: close\n", CHAIKIN)
        assert status == 415 and "application/json" in json.loads(body)["error"]


def test_a_post_from_another_origin_is_refused_and_from_the_page_served(server):
    _, port = address(server)
    for origin, expected in ((f"http://127.0.0.1:{port}", 200), ("null", 403),
                             ("https://attacker.example", 403),
                             (f"http://127.0.0.1:{port + 1}", 403)):
        status, _, body = raw(server, f"POST /api/refine HTTP/1.1\nHost: 127.0.0.1:{port}\n"
                                      f"Content-Type: application/json; charset=utf-8\n"
                                      f"Origin: {origin}\nContent-Length: {len(CHAIKIN)}\n"
                                      "Connection: close\n", CHAIKIN)
        assert status == expected, (origin, body)
        if status == 200:
            assert json.loads(body)["count"] == 6


@pytest.mark.parametrize("path", ["/", "/js/main.js", "/style.css", "/api/schemes",
                                  "/api/nothing", "/missing.txt"])
def test_every_answer_carries_the_security_headers(server, path):
    _, port = address(server)
    _, headers, _ = raw(server, f"GET {path} HTTP/1.1\nHost: 127.0.0.1:{port}\n"
                                "Connection: close\n")
    csp = headers["content-security-policy"]
    assert "default-src 'self'" in csp and "frame-ancestors 'none'" in csp
    assert headers["x-content-type-options"] == "nosniff"
    assert headers["x-frame-options"] == "DENY"


def test_allowed_host_takes_the_host_option_and_the_socket_address():
    assert security.allowed_host("box.lan:8000", ("10.0.0.7", 8000), hosts=["box.lan"])
    assert security.allowed_host("10.0.0.7:8000", ("10.0.0.7", 8000))
    assert not security.allowed_host("box.lan:8000", ("10.0.0.7", 8000))
    assert security.allowed_host("[::1]:8000", ("::1", 8000))
    assert not security.allowed_host("[::1:8000", ("::1", 8000))


# --- slow, idle and many clients -------------------------------------------------------


def test_slow_headers_are_cut_off(server):
    # one byte a second: the request would take a minute; the server gives 2 s
    _, port = address(server)
    request = (f"GET /api/schemes HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
               f"X-Padding: {'p' * 40}\r\n\r\n").encode()
    start = time.perf_counter()
    with socket.create_connection(address(server), timeout=30) as sock:
        sent = 0
        for byte in request:
            try:
                sock.sendall(bytes([byte]))
            except (BrokenPipeError, ConnectionResetError):
                break
            sent += 1
            if closed_within(sock, 1.0):
                break
        print(f"slow headers: cut off after {sent} of {len(request)} bytes, "
              f"{time.perf_counter() - start:.1f} s")
    assert sent < len(request)


def test_a_slow_body_is_cut_off(server):
    _, port = address(server)
    head = (f"POST /api/refine HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
            f"Content-Type: application/json\r\nContent-Length: {len(CHAIKIN)}\r\n\r\n")
    with socket.create_connection(address(server), timeout=30) as sock:
        sock.sendall(head.encode())
        sent = 0
        for byte in CHAIKIN:
            try:
                sock.sendall(bytes([byte]))
            except (BrokenPipeError, ConnectionResetError):
                break
            sent += 1
            if closed_within(sock, 1.0):
                break
    assert sent < len(CHAIKIN)


def test_a_connection_that_never_speaks_is_closed(server):
    with socket.create_connection(address(server), timeout=30) as sock:
        assert closed_within(sock, 15)


def test_an_idle_keep_alive_connection_is_closed(server):
    _, port = address(server)
    with socket.create_connection(address(server), timeout=30) as sock:
        sock.sendall(f"GET /api/schemes HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n\r\n".encode())
        data = b""
        while b"\r\n\r\n" not in data:
            data += sock.recv(65536)
        assert data.startswith(b"HTTP/1.1 200")
        assert _headers(data).get("connection", "keep-alive") != "close"
        assert closed_within(sock, 15)  # keep_alive=1 here; 5 s in subdiv serve


def _low_file_limit() -> None:
    resource.setrlimit(resource.RLIMIT_NOFILE, (256, 256))


def test_many_half_open_connections_do_not_lock_out_a_request_or_flood_the_log(tmp_path):
    # 1,100 sockets that send half a request and wait, against `subdiv serve` with 256
    # open files: the server keeps answering, and its log stays small
    env = {**os.environ, "PYTHONPATH": str(ROOT / "python")}
    log = tmp_path / "stderr.txt"
    with log.open("w") as err:
        proc = subprocess.Popen([sys.executable, "-m", "subdiv", "serve"],
                                stdout=subprocess.PIPE, stderr=err, text=True, env=env,
                                preexec_fn=_low_file_limit)
    sockets: list[socket.socket] = []
    try:
        url = proc.stdout.readline().split()[3]
        host, port = address(url)
        for _ in range(1100):
            try:
                sock = socket.create_connection((host, port), timeout=2)
                sock.sendall(f"GET /api/schemes HTTP/1.1\r\nHost: {host}:{port}\r\n".encode())
                sockets.append(sock)
            except OSError:
                pass
        start = time.perf_counter()
        with urllib.request.urlopen(url + "api/schemes", timeout=60) as reply:
            assert reply.status == 200 and b"wang-li-2018" in reply.read()
        print(f"{len(sockets)} half-open connections; a request answered in "
              f"{time.perf_counter() - start:.3f} s")
        time.sleep(1)
    finally:
        for sock in sockets:
            sock.close()
        proc.terminate()
        proc.wait(timeout=20)
    text = log.read_text()
    print(f"server log: {len(text)} bytes: {text[:300]!r}")
    assert len(text.splitlines()) < 50, text[:2000]
