"""The command line says when a scheme does not converge, as a user meets it: `refine`,
`plot`, `limit` and `fit` with a divergent parameter print one `warning:` line on stderr
and otherwise do what they did (refine and plot still write; limit and fit still refuse),
and the JSON reports carry `warnings`."""

from __future__ import annotations

import json
import re

import pytest
from click.testing import CliRunner

from subdiv.cli.main import main

WARNING = re.compile(r"^warning: (.*)$", re.M)


def run(*args: str):
    return CliRunner().invoke(main, list(args))


def warnings_of(result) -> list[str]:
    lines = WARNING.findall(result.stderr)
    assert all(len(line) <= 200 for line in lines), lines
    return lines


@pytest.mark.parametrize(("scheme", "values", "label"), [
    ("four-point", ["-p", "w=5"], "four-point(w=5)"),
    ("four-point", ["-p", "w=5 + 0"], "four-point(w=5)"),  # an expression: the sympy path
    ("wang-li-2018", ["-p", "t=3"], "wang-li-2018(t=3)"),
    ("tan-wang-shi-2017", ["-p", "u=10", "-p", "v=0"], "tan-wang-shi-2017(u=10, v=0)"),
    ("ternary-four-point", ["-p", "mu=7"], "ternary-four-point(mu=7)"),
], ids=lambda x: x if isinstance(x, str) else " ".join(x))
def test_refine_with_a_divergent_parameter_warns_and_still_writes(tmp_path, scheme, values,
                                                                   label) -> None:
    out = tmp_path / "x.csv"
    result = run("refine", scheme, *values, "-i", "star", "-k", "5", "-o", str(out))
    assert result.exit_code == 0, result.stderr
    (line,) = warnings_of(result)
    assert line.startswith(f"{label} does not converge: its difference scheme is not "
                           "contractive (no continuous limit): ")
    assert "spectral radius" in line and "exact Schur-Cohn test" in line
    assert out.is_file() and "wrote " in result.stderr


@pytest.mark.parametrize("args", [
    ["wang-li-2018", "-p", "t=1/2"], ["four-point"], ["tan-wang-shi-2017"],
    ["dubuc-deslauriers", "-p", "n=3"], ["b-spline", "-p", "degree=4"],
    ["b-spline", "-p", "degree=2", "-p", "arity=3"], ["--mask", "[1, 4, 6, 4, 1]/8"],
], ids=" ".join)
def test_a_convergent_scheme_refines_without_a_warning(tmp_path, args) -> None:
    result = run("refine", *args, "-i", "star", "-o", str(tmp_path / "star.svg"),
                 "--levels", "5")
    assert result.exit_code == 0, result.stderr
    assert warnings_of(result) == []


def test_refine_says_when_convergence_is_not_certified(tmp_path) -> None:
    result = run("refine", "four-point", "-p", "w=0.49", "-i", "star", "-o",
                 str(tmp_path / "x.csv"))
    assert result.exit_code == 0, result.stderr
    (line,) = warnings_of(result)
    assert line.startswith("four-point(w=49/100): convergence not certified: ")


def test_refine_with_a_mask_failing_the_sum_rules(tmp_path) -> None:
    result = run("refine", "--mask", "[1, 2, 1, 1]/2", "-i", "star", "-o",
                 str(tmp_path / "x.csv"))
    assert result.exit_code == 0, result.stderr
    (line,) = warnings_of(result)
    assert line.startswith("the mask does not converge: it fails the sum rules: ")


def test_plot_with_a_divergent_parameter_warns_and_still_draws(tmp_path) -> None:
    pytest.importorskip("matplotlib")
    out = tmp_path / "x.png"
    result = run("plot", "four-point", "-p", "w=5", "-i", "star", "-o", str(out))
    assert result.exit_code == 0, result.stderr
    (line,) = warnings_of(result)
    assert line.startswith("four-point(w=5) does not converge: ")
    assert out.stat().st_size > 0


@pytest.mark.parametrize("command", ["limit", "fit"])
def test_limit_and_fit_say_why_before_they_refuse(tmp_path, command) -> None:
    extra = ["-o", str(tmp_path / "f.csv")] if command == "fit" else []
    result = run(command, "wang-li-2018", "-p", "t=3", "-i", "star", *extra)
    assert result.exit_code == 2  # as before: no continuous limit, nothing to compute
    (line,) = warnings_of(result)
    assert line.startswith("wang-li-2018(t=3) does not converge: ")
    assert result.stderr.splitlines()[-1].startswith("error: ")


@pytest.mark.parametrize("command", ["limit", "fit"])
def test_limit_and_fit_json_reports_carry_warnings(tmp_path, command) -> None:
    extra = ["-o", str(tmp_path / "f.csv")] if command == "fit" else []
    # w = 0.49: the quick check is not sure, but both certify C^0 by the joint spectral
    # radius before they compute, so neither warns; the list is there, and empty
    result = run(command, "four-point", "-p", "w=0.49", "-i", "star", "--json", *extra)
    assert result.exit_code == 0, result.stderr
    assert json.loads(result.stdout)["warnings"] == []
    assert warnings_of(result) == []
