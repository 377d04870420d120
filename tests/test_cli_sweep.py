"""``subdiv regularity --over``: results file, resume, progress on a terminal only."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from click.testing import CliRunner

from _terminal import run_on_a_terminal
from subdiv.cli.main import main

SWEEP = ["regularity", "four-point", "--over", "w", "--grid", "0:0.125:5", "--orders", "1",
         "--workers", "1"]


def test_results_file_resume_and_refusals(tmp_path: Path) -> None:
    path = tmp_path / "w.jsonl"
    runner = CliRunner()
    first = runner.invoke(main, [*SWEEP, "--results", str(path), "--json"])
    assert first.exit_code == 0, first.output
    lines = path.read_text().splitlines()
    assert json.loads(lines[0])["parameters"] == ["w"] and len(lines) > 5
    again = runner.invoke(main, [*SWEEP, "--results", str(path)])
    assert again.exit_code == 2 and "--resume" in again.output
    assert path.read_text().splitlines() == lines  # nothing touched
    resumed = runner.invoke(main, [*SWEEP, "--results", str(path), "--resume", "--json"])
    assert resumed.exit_code == 0
    assert json.loads(resumed.output)["true_intervals"] == \
        json.loads(first.output)["true_intervals"]
    assert path.read_text().splitlines() == lines  # nothing recomputed, nothing appended
    bad = runner.invoke(main, [*SWEEP, "--resume"])
    assert bad.exit_code == 2 and "--results" in bad.output
    bad = runner.invoke(main, [*SWEEP, "--time-limit", "-1"])
    assert bad.exit_code == 2 and "--time-limit" in bad.output


def test_progress_is_drawn_on_a_terminal_and_nowhere_else() -> None:
    out, term = run_on_a_terminal([*SWEEP, "--json"])
    assert "alpha over w" in term and "5/5" in term
    json.loads(out)  # stdout stays clean JSON
    _, quiet = run_on_a_terminal([*SWEEP, "--json", "--quiet"])
    assert "alpha over w" not in quiet
    piped = subprocess.run([sys.executable, "-m", "subdiv", *SWEEP], capture_output=True,
                           text=True, timeout=300,
                           env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    assert piped.returncode == 0 and piped.stderr == ""


def test_a_single_alpha_shows_a_spinner_on_a_terminal_only() -> None:
    args = ["regularity", "four-point", "-p", "w=1/16", "--json"]
    out, term = run_on_a_terminal(args)
    assert json.loads(out)["alpha"] == 2.0
    # the search usually ends before the first redraw; rich draws the line once at start
    assert "joint spectral radius search (budget 20 s)" in term
    _, quiet = run_on_a_terminal([*args, "--quiet"])
    assert "spectral radius search" not in quiet


def test_ctrl_c_on_a_parallel_sweep_stops_its_workers_at_once() -> None:
    # a real Ctrl-C reaches the whole process group, workers included: only the parent
    # answers (one line, 130) and it stops the workers without waiting for their chunks
    proc = subprocess.Popen([sys.executable, "-m", "subdiv", "regularity", "wang-li-2018",
                             "--over", "t", "--grid", "-1:5/2:20000", "-q"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True,
                            env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    try:
        time.sleep(3.0)  # 20,000 points run for minutes: the sweep is surely running
        assert proc.poll() is None, "the sweep ended before it could be interrupted"
        os.killpg(proc.pid, signal.SIGINT)
        sent = time.monotonic()
        _, err = proc.communicate(timeout=60)
        ended = time.monotonic() - sent
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, (proc.returncode, err)
    assert err == "interrupted\n", repr(err)
    # a correctness bound on shutdown, not a benchmark: it ends in about 0.5 s here, and
    # waiting for the running chunks (the defect) took 7-14 s; 3 s is generous on a busy
    # machine and still far below a chunk's run time
    assert ended < 3.0, ended


def test_the_budget_note_is_printed_whole() -> None:
    # review: the note was cut to one line, leaving "`subdiv regularity NAME -p ... certify"
    done = subprocess.run([sys.executable, "-m", "subdiv", *SWEEP], capture_output=True,
                          text=True, timeout=300,
                          env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    assert done.returncode == 0, done.stderr
    note = done.stdout[done.stdout.index("note: "):]
    assert " ... " not in note and note.count("`") == 2
    assert "`subdiv regularity NAME -p VALUE` uses 20 s" in note
    assert "pass the same --max-time to compare" in note
