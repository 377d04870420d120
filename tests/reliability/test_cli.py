"""CLI reliability for the parser and option findings of issue 11 (W1, E1, E6, E7, H1, K1,
K3, K6): each bad input prints one ``error:`` line and exits 2."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from subdiv.cli.main import main
from subdiv.data import data_path

STAR = str(data_path("star.csv"))
RADICALS_32 = "t=(sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7))^32"


def run(*args: str):
    return CliRunner().invoke(main, list(args))


def assert_one_line_error(result, *needles: str) -> None:
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    for needle in needles:
        assert needle in lines[0], lines[0]


@pytest.mark.parametrize("args, needles", [
    (["show", "--mask", "[1/w,1,1]", "--mask-params", "w", "-p", "w=0"],
     ["w=0", "coefficient 0", "not finite"]),
    (["show", "--mask", "[sqrt(w),1,1]", "--mask-params", "w", "-p", "w=-1"],
     ["coefficient 0", "not real"]),
    (["analyze", "--mask", "[1/w,1,1]", "--mask-params", "w", "-p", "w=0"], ["not finite"]),
    (["show", "wang-li-2018", "-p", RADICALS_32], ["parameter t", "terms"]),
    (["show", "--mask", "[(a+b+c+d)^32, 1, 1]", "--mask-params", "a,b,c,d"],
     ["coefficient 0", "terms"]),
    (["show", "--mask", "[1,1]", "--offset", "1180591620717411303424"], ["start"]),
    (["show", "--mask", "[1,1]", "--arity", "1180591620717411303424"], ["arity"]),
    (["show", "--mask", "[(10^64)^5, 1, 1]", "--json"], []),  # exact: shown, not refused
])
def test_exact_value_refusals(args: list[str], needles: list[str]) -> None:
    result = run(*args)
    if not needles:
        assert result.exit_code == 0, result.output
        return
    assert_one_line_error(result, *needles)


def test_refine_refuses_huge_offset_and_float_overflow(tmp_path: Path) -> None:
    out = tmp_path / "x.csv"
    assert_one_line_error(run("refine", "--mask", "[1,1]", "--offset",
                              "1180591620717411303424", "-i", STAR, "-o", str(out)), "start")
    assert_one_line_error(run("refine", "--mask", "[(10^64)^5, 1, 1]", "-i", STAR, "-o",
                              str(out)), "beyond the float range")
    assert not out.exists()


def test_ranges_with_irrational_coefficients() -> None:
    assert_one_line_error(run(
        "ranges", "--mask", "[-w*sqrt(2)/32, 0, 1/2+w*sqrt(2)/32, 1, 1/2+w*sqrt(2)/32, 0, "
        "-w*sqrt(2)/32]", "--mask-params", "w", "--over", "w"), "rational coefficients")


@pytest.mark.parametrize("args, flag", [
    (["regularity", "four-point", "--over", "w", "--grid", "0:0.1:3", "--orders", "-1"],
     "--orders"),
    (["regularity", "four-point", "--over", "w", "--grid", "0:0.1:3", "--orders",
      "1000000"], "--orders"),
    (["regularity", "four-point", "--over", "w", "--grid", "0:0.1:3", "--workers", "0"],
     "--workers"),
    (["regularity", "four-point", "--over", "w", "--grid", "0:0.1:3", "--workers", "-1"],
     "--workers"),
    (["ranges", "four-point", "--over", "w", "--nmax", "-1"], "--nmax"),
    (["plot", "chaikin", "--kind", "basis", "--derivatives", "50", "-o", "pb.png"],
     "--derivatives"),
])
def test_invalid_option_values_are_refused(args: list[str], flag: str, tmp_path: Path,
                                           monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    assert_one_line_error(run(*args), flag)
    assert not (tmp_path / "pb.png").exists()


def test_shape_levels_must_be_positive(tmp_path: Path) -> None:
    data = tmp_path / "f.csv"
    data.write_text("x,f\n0,0\n1,1\n2,4\n3,9\n4,16\n5,25\n")
    assert_one_line_error(run("shape", "tws-four-point", "-k", "-1", "-i", str(data)),
                          "--levels")


def test_limit_open_needs_two_points(tmp_path: Path) -> None:
    one = tmp_path / "one.csv"
    one.write_text("x,y\n0,0\n")
    out = tmp_path / "out.csv"
    assert_one_line_error(run("limit", "chaikin", "--open", "-i", str(one), "-o", str(out)),
                          "--open", "2 control points")
    assert not out.exists()
    two = tmp_path / "two.csv"
    two.write_text("x,y\n0,0\n1,0\n")
    assert run("limit", "chaikin", "--open", "-i", str(two), "-o", str(out)).exit_code == 0


def test_derivatives_at_the_cap_draw(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    out = tmp_path / "pb.png"
    # chaikin is C^1 only (alpha = 2): without --force its higher derivatives are refused
    # (issue 10); with it they are drawn, titled unproven
    refused = run("plot", "chaikin", "--kind", "basis", "--derivatives", "4", "-o", str(out))
    assert refused.exit_code == 2 and not out.exists()
    result = run("plot", "chaikin", "--kind", "basis", "--derivatives", "4", "--force", "-o",
                 str(out))
    # the cap is about a readable figure (one axes, five curves), not about smoothness
    assert result.exit_code == 0, result.output
    assert "unproven" in result.output
    assert out.stat().st_size > 1000


def test_bad_memory_limit_environment_does_not_break_the_cli() -> None:
    env = dict(os.environ, SUBDIV_MEMORY_LIMIT="abc",
               PYTHONPATH=str(Path(__file__).resolve().parents[2] / "python"))
    proc = subprocess.run([sys.executable, "-m", "subdiv", "show", "chaikin"],
                          capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "P_{2i}" in proc.stdout
    # the budget is read where it is used (show does not load the refinement, so it starts
    # faster); refine says, in one line, that it ignores the unusable value
    proc = subprocess.run([sys.executable, "-m", "subdiv", "refine", "chaikin", "-i", "star",
                           "-k", "1", "-o", "-"], capture_output=True, text=True, env=env,
                          timeout=120)
    assert proc.returncode == 0, proc.stderr
    warned = [line for line in proc.stderr.splitlines() if "SUBDIV_MEMORY_LIMIT='abc'" in line]
    assert len(warned) == 1 and warned[0].startswith("warning: "), proc.stderr
    assert proc.stdout.startswith("x,y\n")


@pytest.mark.parametrize("args", [
    ["refine", "b-spline", "-i", "star", "-o", "OUT", "--memory-limit", "nan"],
    ["refine", "b-spline", "-i", "star", "-o", "OUT", "--memory-limit", "inf"],
    ["regularity", "four-point", "-p", "w=1/16", "--max-time", "nan"],
    ["regularity", "four-point", "--over", "w", "--time-limit", "inf"],
])
def test_non_finite_budgets_are_option_errors(args, tmp_path) -> None:
    """E5: --memory-limit nan/inf was a traceback (ValueError/OverflowError)."""
    out = tmp_path / "out.csv"
    result = CliRunner().invoke(main, [str(out) if a == "OUT" else a for a in args])
    assert result.exit_code == 2, result.output
    assert "positive finite number" in result.output
    assert len(result.output.strip().splitlines()) == 1
    assert not out.exists()


def test_refine_with_a_huge_arity_is_one_line(tmp_path: Path) -> None:
    """Crash: `refine --arity 2147483648` aborted with a Rust backtrace (exit 134). In a
    subprocess, so that a regression fails this test instead of killing pytest."""
    out = tmp_path / "x.csv"
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[2] / "python"),
               RUST_BACKTRACE="0")
    proc = subprocess.run([sys.executable, "-m", "subdiv", "refine", "--mask", "[1,1]",
                           "--arity", "2147483648", "-k", "0", "-i", STAR, "-o", str(out)],
                          capture_output=True, text=True, env=env, timeout=120)
    assert proc.returncode == 2, (proc.returncode, proc.stderr[-2000:])
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and "arity" in lines[0], lines
    assert not out.exists()


def test_refine_of_a_complex_mask_is_one_line(tmp_path: Path) -> None:
    """Wrong result: a mask made complex by its binding reached refine, which failed with
    `TypeError: Cannot convert complex to float` (traceback, exit 1)."""
    out = tmp_path / "x.csv"
    assert_one_line_error(run("refine", "--mask", "[sqrt(w),1,1]", "--mask-params", "w",
                              "-p", "w=-1", "-i", STAR, "-o", str(out)), "not real")
    assert_one_line_error(run("refine", "--mask", "[1/w,1,1]", "--mask-params", "w",
                              "-p", "w=0", "-i", STAR, "-o", str(out)), "not finite")
    assert not out.exists()
