"""``subdiv plot`` draws only the derivatives that exist, unless ``--force`` says otherwise;
``subdiv limit`` and ``subdiv refine`` say on stderr what is undetermined or not convergent.

Run as a subprocess-free click invocation; stderr is kept apart from stdout.
"""

from __future__ import annotations

import pytest
from click.testing import CliRunner

from subdiv.cli.main import main
from subdiv.data import data_path

pytest.importorskip("matplotlib")

STAR = str(data_path("star.csv"))
ZIGZAG = str(data_path("zigzag.csv"))


def run(*args: str):
    return CliRunner().invoke(main, list(args))


@pytest.mark.parametrize("extra", [["--kind", "basis", "--derivatives", "3"],
                                   ["--kind", "basis", "--derivatives", "2"],
                                   ["--kind", "curvature", "-i", STAR],
                                   ["--kind", "comb", "-i", STAR]])
def test_plot_refuses_what_a_c1_scheme_lacks(tmp_path, extra) -> None:
    out = tmp_path / "p.png"
    result = run("plot", "four-point", "-p", "w=1/16", *extra, "-o", str(out))
    assert result.exit_code == 2
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ")
    assert "alpha = 2" in lines[0] and "--force" in lines[0]
    assert not out.exists()  # no partial output


def test_plot_force_draws_and_says_unproven(tmp_path) -> None:
    out = tmp_path / "p.png"
    result = run("plot", "four-point", "-p", "w=1/16", "--kind", "comb", "-i", STAR,
                 "--force", "-o", str(out))
    assert result.exit_code == 0, result.stderr
    assert out.stat().st_size > 0
    assert "not proven C^2" in result.stderr and "--force" in result.stderr


def test_plot_draws_what_exists(tmp_path) -> None:
    out = tmp_path / "p.png"
    result = run("plot", "four-point", "-p", "w=1/16", "--kind", "basis", "--derivatives",
                 "1", "-o", str(out))
    assert result.exit_code == 0, result.stderr
    assert "unproven" not in result.stderr


def test_limit_interior_ends_are_nan_with_a_note() -> None:
    result = run("limit", "four-point", "-p", "w=1/16", "-i", ZIGZAG, "--open",
                 "--boundary", "interior")
    assert result.exit_code == 0, result.stderr
    rows = [line.split(",") for line in result.stdout.strip().splitlines()[1:]]
    assert rows[0][2:] == ["nan", "nan"] and rows[-1][2:] == ["nan", "nan"]
    assert rows[3][2:] != ["nan", "nan"]
    assert "tangents undetermined (NaN) at control points 0, 1, 5, 6" in result.stderr


def test_refine_warns_in_one_line_for_a_non_convergent_mask(tmp_path) -> None:
    out = tmp_path / "r.csv"
    result = run("refine", "--mask", "[1, 4, 6, 4, 1]", "-i", STAR, "-o", str(out), "-k",
                 "2")
    assert result.exit_code == 0, result.stderr
    warnings = [line for line in result.stderr.splitlines() if line.startswith("warning:")]
    assert len(warnings) == 1 and "not normalised" in warnings[0]
    assert "divide the mask by 8" in warnings[0]
    quiet = run("refine", "--mask", "[1, 4, 6, 4, 1]/8", "-i", STAR, "-o", str(out))
    assert "warning" not in quiet.stderr
