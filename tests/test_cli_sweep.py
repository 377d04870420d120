"""``subdiv regularity --over``: results file, resume, progress on a terminal only."""

from __future__ import annotations

import json
import os
import subprocess
import sys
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
