"""Ctrl-C (issue 20, item 4): a command ends with one line, ``interrupted``, and status 130
(the shell's 128 + SIGINT), no blank line and no traceback; ``subdiv serve``, whose way to
stop is Ctrl-C, says it stopped and exits 0."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "PYTHONPATH": str(ROOT / "python"), "MPLBACKEND": "Agg"}


def _interrupt(args: list[str], wait_for_line: bool, delay: float) -> tuple[int, str]:
    proc = subprocess.Popen([sys.executable, "-m", "subdiv", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=ENV)
    try:
        if wait_for_line:
            assert proc.stdout is not None
            proc.stdout.readline()  # serve prints its URL once it listens
        time.sleep(delay)
        assert proc.poll() is None, "the command ended before it could be interrupted"
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    return proc.returncode, err


def test_ctrl_c_ends_a_command_with_one_line_and_130() -> None:
    # a sweep of 20,000 points runs for minutes: it is surely running after 3 s
    code, err = _interrupt(["regularity", "wang-li-2018", "--over", "t", "--grid",
                            "-1:5/2:20000", "-q"], wait_for_line=False, delay=3.0)
    assert code == 130, (code, err)
    assert err == "interrupted\n", repr(err)


def test_ctrl_c_stops_serve_with_a_line_and_status_0() -> None:
    pytest.importorskip("uvicorn")
    code, err = _interrupt(["serve"], wait_for_line=True, delay=0.5)
    assert code == 0, (code, err)
    assert err == "subdiv designer stopped\n", repr(err)
