"""Tests of the command-line interface (in process, through click's runner)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
from click.testing import CliRunner

from subdiv.cli.main import main
from subdiv.data import data_path

EXAMPLES = data_path("star.csv").parent


def run(*args: str, input: str | None = None):
    return CliRunner().invoke(main, list(args), input=input)


def test_schemes_table_and_json() -> None:
    result = run("schemes")
    assert result.exit_code == 0
    assert result.output.splitlines()[0].split()[:5] == ["name", "arity", "parameters",
                                                         "default", "citation"]
    assert "wang-li-2018" in result.output
    rows = json.loads(run("schemes", "--json").output)
    assert {r["name"] for r in rows} >= {"wang-li-2018", "chaikin", "ternary-four-point"}


def test_show_rules_mask_and_sum_rules() -> None:
    result = run("show", "wang-li-2018", "-p", "t=1")
    assert result.exit_code == 0, result.output
    assert "P_{2i} = 5/16 P_{i} + 5/8 P_{i+1} + 1/16 P_{i+2}" in result.output
    assert "(z + 1)^5/(16*z^4)" in result.output
    info = json.loads(run("show", "four-point", "--json").output)
    assert info["parameters"] == ["w"] and info["sum_rules_hold"]
    assert info["sum_factor_multiplicity"] == 2


def test_show_custom_mask() -> None:
    result = run("show", "--mask", "[-1, 0, 9, 16, 9, 0, -1]/16")
    assert result.exit_code == 0
    assert "(1+z) divides a(z) 4 time(s)" in result.output
    bad = run("show", "--mask", "[1, 1, 1]")
    assert "sum rules FAIL" in bad.output


def test_refine_writes_every_format(tmp_path: Path) -> None:
    for suffix in ("csv", "tsv", "json", "npy", "svg"):
        out = tmp_path / f"r.{suffix}"
        result = run("refine", "wang-li-2018", "-p", "t=1/2", "-i",
                     str(EXAMPLES / "star.csv"), "-o", str(out), "--levels", "3")
        assert result.exit_code == 0, result.output
        assert out.exists()
    refined = np.load(tmp_path / "r.npy")
    assert refined.shape == (81, 2)  # 80 points, closed: the first repeated at the end
    np.testing.assert_array_equal(refined[0], refined[-1])


def test_refine_open_with_mask_and_stdout() -> None:
    result = run("refine", "--mask", "[1, 3, 3, 1]/4", "-i", str(EXAMPLES / "zigzag.csv"),
                 "--open", "--boundary", "interior", "-k", "1", "--parameters")
    assert result.exit_code == 0
    lines = result.output.strip().splitlines()
    assert lines[0] == "t,x,y" and len(lines) == 13


def test_refine_from_stdin() -> None:
    # the square repeats its first point, so it is closed: 4 corners -> 8 points
    result = run("refine", "chaikin", "-i", "-", "-k", "1",
                 input="0,0\n1,0\n1,1\n0,1\n0,0\n")
    assert result.exit_code == 0
    assert len(result.output.strip().splitlines()) == 10  # header, 8 points, the repeat
    closed = run("refine", "chaikin", "-i", "-", "-k", "1", "--closed",
                 input="0,0\n1,0\n1,1\n0,1\n")
    assert closed.output == result.output


def one_line_error(result) -> str:
    assert result.exit_code == 2
    lines = [ln for ln in result.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    return lines[0]


def test_errors_are_one_line_and_write_nothing(tmp_path: Path) -> None:
    out = tmp_path / "out.csv"
    nan = tmp_path / "nan.csv"
    nan.write_text("0,0\nnan,1\n2,2\n")
    short = tmp_path / "short.csv"
    short.write_text("0,0\n1,1\n")
    cases = [
        (["refine", "wang-lee", "-i", str(EXAMPLES / "star.csv")], "did you mean"),
        (["refine", "--mask", "[-w, 0, 1/2+w, 1, 1/2+w, 0, -w]", "--mask-params", "w",
          "-i", str(EXAMPLES / "star.csv")], "not bound; give values with -p w="),
        (["refine", "wang-li-2018", "-p", "x=1", "-i", str(EXAMPLES / "star.csv")],
         "no parameter"),
        (["refine", "chaikin", "-i", str(nan)], "NaN"),
        (["refine", "wang-li-2018", "-p", "t=1/2", "-i", str(short), "--open",
          "--boundary", "interior"], "too short"),
        (["refine", "chaikin", "-i", str(EXAMPLES / "star.csv"), "-k", "40"],
         "memory budget"),
        (["refine", "--mask", "[1, x]", "-i", str(EXAMPLES / "star.csv")],
         "add --mask-params x"),
        (["refine", "chaikin", "-i", str(tmp_path / "missing.csv")], "cannot read"),
        (["show", "wang-li-2018", "-p", "t=1/0"], "division by zero"),
        (["show", "wang-li-2018", "-p", "t=1/2", "-p", "t=1"], "given twice"),
    ]
    for args, fragment in cases:
        line = one_line_error(run(*args, "-o", str(out)) if args[0] == "refine"
                              else run(*args))
        assert fragment in line, line
        assert not out.exists()


def test_python_dash_m_entry_point() -> None:
    proc = subprocess.run([sys.executable, "-m", "subdiv", "schemes"], capture_output=True,
                          text=True, check=False)
    assert proc.returncode == 0 and "chaikin" in proc.stdout
    bad = subprocess.run([sys.executable, "-m", "subdiv", "show", "nope"], capture_output=True,
                         text=True, check=False)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1


def test_analyze_reports_alpha_and_reproduction() -> None:
    result = run("analyze", "four-point", "-p", "w=1/16")
    assert result.exit_code == 0, result.output
    assert "true smoothness" in result.output and "alpha = 2" in result.output
    assert "reproduces degree 3" in result.output
    data = json.loads(run("analyze", "chaikin", "--json").output)
    assert data["regularity"]["alpha"] == 2.0
    assert data["regularity"]["reproduction"]["generation_degree"] == 2


def test_refine_to_limit(tmp_path: Path) -> None:
    out = tmp_path / "limit.npy"
    result = run("refine", "b-spline", "-i", str(EXAMPLES / "star.csv"), "-o", str(out),
                 "-k", "2", "--to-limit")
    assert result.exit_code == 0, result.output
    plain = tmp_path / "plain.npy"
    run("refine", "b-spline", "-i", str(EXAMPLES / "star.csv"), "-o", str(plain), "-k", "2")
    a, b = np.load(out)[:-1], np.load(plain)[:-1]  # closed: the last row repeats the first
    # cubic B-spline limit position: (p_{i-1} + 4 p_i + p_{i+1}) / 6 of the level's points
    expected = (np.roll(b, 1, axis=0) + 4 * b + np.roll(b, -1, axis=0)) / 6
    np.testing.assert_allclose(a, expected, atol=1e-12)


def test_usage_errors_are_one_line_too(tmp_path: Path) -> None:
    out = tmp_path / "o.csv"
    star = str(EXAMPLES / "star.csv")
    for args in (["refine", "chaikin", "-i", star, "--boundary", "bogus", "-o", str(out)],
                 ["refine", "chaikin", "-i", star, "--levels", "abc", "-o", str(out)],
                 ["refine", "chaikin", "--mask", "[1, 1]", "-i", star, "-o", str(out)],
                 ["refine", "chaikin", "-o", str(out)],
                 ["no-such-command"]):
        line = one_line_error(run(*args))
        assert "see --help" in line
        assert not out.exists()
    assert run("--help").exit_code == 0 and run("--version").exit_code == 0


def test_refine_write_progress_on_a_terminal_only(tmp_path) -> None:
    from _terminal import run_on_a_terminal

    out = tmp_path / "r.csv"
    args = ["refine", "four-point", "-i", "star", "-k", "3", "-o", str(out)]
    _, term = run_on_a_terminal(args)
    assert f"writing {out}" in term and out.exists()
    _, quiet = run_on_a_terminal([*args, "--quiet"])
    assert f"writing {out}" not in quiet and "wrote" in quiet  # the result line stays


def test_a_reader_that_goes_away_ends_the_command_quietly() -> None:
    """``subdiv ... | head -1``: no 'error: Broken pipe', the status of SIGPIPE (141)."""
    import os

    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    for args in (["refine", "four-point", "-i", "star", "-k", "14", "-o", "-"],
                 ["refine", "four-point", "-i", "star", "-k", "14", "-o", "-", "--format",
                  "npy"]):
        proc = subprocess.Popen([sys.executable, "-m", "subdiv", *args], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, env=env)
        assert proc.stdout is not None and proc.stdout.read(10)
        proc.stdout.close()  # as `head -c 10` does
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 141, err
        assert b"error" not in err and b"Traceback" not in err, err


def test_schemes_table_lists_names_and_puts_every_default_under_default() -> None:
    lines = CliRunner().invoke(main, ["schemes"]).output.splitlines()
    row = next(line for line in lines if line.startswith("dubuc-deslauriers "))
    assert row.split()[1:6] == ["any", "n,", "arity", "n=2,", "arity=2"], row
    row = next(line for line in lines if line.startswith("four-point "))
    assert row.split()[1:4] == ["2", "w", "w=1/16"], row


def test_memory_refusal_names_the_budget_the_user_set(tmp_path: Path) -> None:
    # review: the refusal said 2,032 MiB (the budget less the write's reserve), not 2,048
    import os

    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    for extra, budget in (([], "2,048"), (["--memory-limit", "100"], "100")):
        done = subprocess.run([sys.executable, "-m", "subdiv", "refine", "chaikin", "-i", "star",
                               "-k", "30", "-o", str(tmp_path / "x.csv"), *extra],
                              capture_output=True, text=True, timeout=300, env=env)
        line = done.stderr.strip().splitlines()[-1]
        assert done.returncode == 2 and " ... " not in line, done.stderr
        assert f"over the memory budget of {budget} MiB (write included)" in line
        assert not (tmp_path / "x.csv").exists()
