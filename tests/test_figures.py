"""Tests of the figures and the plotting CLI: every figure is produced, files are atomic."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import pytest
from click.testing import CliRunner

from subdiv.cli.main import main
from subdiv.core.errors import PointsFileError
from subdiv.data import data_path
from subdiv.plotting.figures import FIGURES, make_figures


def test_every_figure_is_written(tmp_path: Path) -> None:
    written = make_figures(tmp_path)
    assert [p.stem for p in written] == list(FIGURES)
    for path in written:
        assert path.stat().st_size > 10_000
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in written)


def test_figures_cli_and_svg(tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["figures", "--out", str(tmp_path), "--format", "svg",
                                       "--only", "wang-li-fig1"])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "wang-li-fig1.svg").read_text().lstrip().startswith("<?xml")
    bad = CliRunner().invoke(main, ["figures", "--out", str(tmp_path), "--only", "nope"])
    assert bad.exit_code == 2 and "unknown figure" in bad.output
    with pytest.raises(PointsFileError):
        make_figures(tmp_path, fmt="gif")


@pytest.mark.parametrize("kind", ["curve", "curvature", "comb", "basis"])
def test_plot_command(tmp_path: Path, kind: str) -> None:
    out = tmp_path / f"{kind}.png"
    result = CliRunner().invoke(main, ["plot", "b-spline", "-i", str(data_path("blob.csv")),
                                       "--kind", kind, "-o", str(out), "-k", "4"])
    assert result.exit_code == 0, result.output
    assert out.stat().st_size > 5_000


def test_plot_command_errors_write_nothing(tmp_path: Path) -> None:
    out = tmp_path / "x.gif"
    result = CliRunner().invoke(main, ["plot", "chaikin", "-i", str(data_path("blob.csv")),
                                       "-o", str(out)])
    assert result.exit_code == 2 and "unknown figure format" in result.output
    assert list(tmp_path.iterdir()) == []
    family = CliRunner().invoke(main, ["plot", "wang-li-2018", "--family", "t=0,1/2,x",
                                       "-i", str(data_path("star.csv")),
                                       "-o", str(tmp_path / "f.png")])
    assert family.exit_code == 2 and "error:" in family.output
    assert list(tmp_path.iterdir()) == []


def test_smoothness_figure_shows_every_claim_of_theorem_4() -> None:
    from subdiv.plotting.figures import wang_li_smoothness

    ax = wang_li_smoothness().axes[0]
    red = [ln for ln in ax.lines if ln.get_color() == "tab:red"]
    # C^0, C^1, C^2 as bars and the two isolated C^3 values t = 1/2 and t = 1 as markers
    assert len(red) == 5
    points = sorted(float(ln.get_xdata()[0]) for ln in red if ln.get_marker() == "o")
    assert points == [0.5, 1.0]


def test_plot_alpha_and_region_kinds(tmp_path: Path) -> None:
    alpha = tmp_path / "alpha.png"
    result = CliRunner().invoke(main, ["plot", "four-point", "--kind", "alpha", "--over", "w",
                                       "--interval", "0,0.2", "--points", "5", "-o",
                                       str(alpha)])
    assert result.exit_code == 0, result.output
    assert alpha.stat().st_size > 5_000
    region = tmp_path / "region.png"
    result = CliRunner().invoke(main, ["plot", "tan-wang-shi-2017", "--kind", "region",
                                       "--over", "u,v", "--interval=-1,2", "--points", "9",
                                       "-o", str(region)])
    assert result.exit_code == 0, result.output
    bad = CliRunner().invoke(main, ["plot", "four-point", "--kind", "alpha", "-o",
                                    str(tmp_path / "x.png")])
    assert bad.exit_code == 2 and "--over" in bad.output
    assert not (tmp_path / "x.png").exists()
