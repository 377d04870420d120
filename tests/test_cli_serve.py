"""``subdiv serve``: prints its URL and serves; without the extra or on a taken port it
prints one error line and exits 2."""

from __future__ import annotations

import json
import os
import socket
import subprocess
import sys
import urllib.request
from pathlib import Path

import pytest
from click.testing import CliRunner

from subdiv.cli import main
from subdiv.cli import serve as serve_module

ROOT = Path(__file__).resolve().parents[1]


def test_serve_prints_the_url_and_answers():
    pytest.importorskip("uvicorn")
    env = {**os.environ, "PYTHONPATH": str(ROOT / "python")}
    proc = subprocess.Popen([sys.executable, "-m", "subdiv", "serve"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)
    try:
        line = proc.stdout.readline()
        assert line.startswith("subdiv designer at http://127.0.0.1:"), line
        url = line.split()[3]
        with urllib.request.urlopen(url + "api/schemes", timeout=30) as reply:
            names = [row["name"] for row in json.load(reply)]
        assert "wang-li-2018" in names
        with urllib.request.urlopen(url, timeout=30) as reply:
            assert "subdiv designer" in reply.read().decode()
    finally:
        proc.terminate()
        proc.wait(timeout=20)


def test_serve_without_the_extra_names_the_install_command(monkeypatch):
    monkeypatch.setattr(serve_module, "_web_available", lambda: False)
    result = CliRunner().invoke(main, ["serve"])
    assert result.exit_code == 2
    assert result.output.strip() == ("error: subdiv serve needs the web extra: "
                                     "pip install 'subdiv[web]'")


def test_serve_on_a_taken_port_is_one_error_line():
    pytest.importorskip("uvicorn")
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        sock.listen()
        port = sock.getsockname()[1]
        result = CliRunner().invoke(main, ["serve", "--port", str(port)])
    assert result.exit_code == 2
    assert result.output.count("\n") == 1 and f"port {port}" in result.output
    assert "--port" in result.output


def test_serve_refuses_a_port_out_of_range():
    result = CliRunner().invoke(main, ["serve", "--port", "70000"])
    assert result.exit_code == 2 and "70000" in result.output
