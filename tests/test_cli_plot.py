"""``subdiv plot`` draws only the derivatives that exist, unless ``--force`` says otherwise;
``subdiv limit`` and ``subdiv refine`` say on stderr what is undetermined or not convergent.

Run as a subprocess-free click invocation; stderr is kept apart from stdout.
"""

from __future__ import annotations

import numpy as np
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
    assert "alpha = 2" in lines[0] and lines[0].count("--force") == 1
    assert "force=True" not in lines[0]  # CLI words only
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


# --- readability: --dpi, 3-D, discrete region legend, progressive file list (issue 12) ---

HELIX = "x,y,z\n" + "\n".join(f"{c},{s},{0.4 * k}" for k, (c, s) in enumerate(
    [(1, 0), (0, 1), (-1, 0), (0, -1), (1, 0), (0, 1), (-1, 0)])) + "\n"


def _png_size(path) -> tuple[int, int]:
    import matplotlib.image

    height, width = matplotlib.image.imread(path).shape[:2]
    return width, height


def test_dpi_sets_the_png_pixel_size(tmp_path) -> None:
    sizes = {}
    for dpi in ("50", "100"):
        out = tmp_path / f"p{dpi}.png"
        result = run("plot", "chaikin", "-i", STAR, "-k", "3", "--dpi", dpi, "-o", str(out))
        assert result.exit_code == 0, result.output
        sizes[dpi] = _png_size(out)
    assert sizes["100"] == (2 * sizes["50"][0], 2 * sizes["50"][1])
    out = tmp_path / "fig.png"
    result = run("figures", "--out", str(tmp_path), "--only", "tws-fig2", "--dpi", "40")
    assert result.exit_code == 0, result.output
    width, _ = _png_size(tmp_path / "tws-fig2.png")
    assert width == round(2 * 4.2 * 40)  # two panels 4.2 inches wide


@pytest.mark.parametrize("bad", ["0", "0.5", "9", "-3", "nan", "inf", "5000", "lots"])
def test_bad_dpi_is_one_cli_error_and_writes_nothing(tmp_path, bad) -> None:
    for args in (["plot", "chaikin", "-i", STAR, "-o", str(tmp_path / "p.png")],
                 ["figures", "--out", str(tmp_path / "figs"), "--only", "tws-fig2"]):
        result = run(*args, "--dpi", bad)
        assert result.exit_code == 2
        (line,) = result.stderr.strip().splitlines()
        assert line.startswith("error:") and "--dpi" in line and "Traceback" not in line
    assert list(tmp_path.iterdir()) == []


def test_dpi_defaults_agree_between_cli_and_library() -> None:
    from subdiv.cli import plot as cli_plot
    from subdiv.plotting import figures

    assert (cli_plot.DEFAULT_DPI, cli_plot.MAX_DPI, cli_plot.MIN_DPI) == (
        figures.DEFAULT_DPI, figures.MAX_DPI, figures.MIN_DPI)


@pytest.fixture
def saved(monkeypatch):
    """The figures the CLI saves, kept for inspection (the file is still written)."""
    from subdiv.plotting import figures

    kept = []
    real = figures.save_figure

    def keep(fig, path, dpi=figures.DEFAULT_DPI):
        kept.append(fig)
        return real(fig, path, dpi)

    monkeypatch.setattr(figures, "save_figure", keep)
    return kept


def test_plot_draws_3d_points_in_a_3d_axes(tmp_path, saved) -> None:
    data = tmp_path / "helix.csv"
    data.write_text(HELIX)
    for kind in ("curve", "comb"):
        out = tmp_path / f"{kind}.png"
        result = run("plot", "b-spline", "-i", str(data), "--open", "--kind", kind,
                     "-o", str(out))
        assert result.exit_code == 0, result.output
        ax = saved[-1].axes[0]
        assert ax.name == "3d"
        z = max((ln.get_data_3d()[2] for ln in ax.lines), key=len)
        assert np.ptp(z) > 2  # the heights are drawn, not dropped
    four = tmp_path / "four.csv"
    four.write_text("a,b,c,d\n0,0,0,0\n1,0,1,2\n1,1,2,1\n0,1,3,0\n")
    result = run("plot", "b-spline", "-i", str(four), "-o", str(tmp_path / "x.png"))
    assert result.exit_code == 2 and "2-D or 3-D" in result.stderr
    assert not (tmp_path / "x.png").exists()


def test_region_plot_has_a_discrete_legend(tmp_path, saved) -> None:
    from matplotlib.collections import QuadMesh

    out = tmp_path / "region.png"
    result = run("plot", "tan-wang-shi-2017", "--kind", "region", "--over", "u,v",
                 "--interval=-1,2", "--points", "9", "-o", str(out))
    assert result.exit_code == 0, result.output
    (fig,) = saved
    assert not [a for a in fig.axes if a.get_label() == "<colorbar>"]
    ax = fig.axes[0]
    mesh = next(c for c in ax.collections if isinstance(c, QuadMesh))
    orders = sorted({int(k) for k in np.asarray(mesh.get_array()).reshape(-1)})
    texts = [t.get_text() for t in ax.get_legend().get_texts()]
    assert texts == ["none certified (may still be smooth)" if k < 0 else
                     f"$C^{{{k}}}$ certified" for k in orders]
    # an --interval is both axes' window, as given
    assert ax.get_xlim() == pytest.approx((-1, 2)) and ax.get_ylim() == pytest.approx((-1, 2))


def test_plot_alpha_samples_and_marks_the_exact_special_values(tmp_path, saved) -> None:
    """The default 41-point grid misses t = 1/2 and t = 1 (alpha = 4); the plot does not."""
    out = tmp_path / "alpha.png"
    result = run("plot", "wang-li-2018", "--kind", "alpha", "--over", "t", "-o", str(out))
    assert result.exit_code == 0, result.output
    ax = saved[-1].axes[0]
    alpha = next(ln for ln in ax.lines if ln.get_label().startswith("Hölder"))
    xs = np.asarray(alpha.get_xdata(), dtype=float)
    ys = np.asarray(alpha.get_ydata(), dtype=float)
    assert 0.5 in xs and 1.0 in xs
    assert float(np.nanmax(ys)) == pytest.approx(4.0, abs=1e-9)
    for end in (0.0, (-3 + 57 ** 0.5) / 4, (1 + 89 ** 0.5) / 8):  # exact range ends
        assert np.isclose(xs, end, rtol=0, atol=1e-12).any()
    notes = [t.get_text() for t in ax.texts]
    assert "t = 1/2\n$\\alpha$ = 4" in notes and "t = 1\n$\\alpha$ = 4" in notes
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("special member" in t for t in legend)
    assert ax.get_title() == "wang-li-2018: Hölder exponent $\\alpha$ over t"


def test_plot_region_window_fits_the_region(tmp_path, saved) -> None:
    from matplotlib.collections import QuadMesh

    out = tmp_path / "region.png"
    result = run("plot", "tan-wang-shi-2017", "--kind", "region", "--over", "u,v",
                 "--points", "31", "-o", str(out))
    assert result.exit_code == 0, result.output
    ax = saved[-1].axes[0]
    assert ax.get_title() == ("tan-wang-shi-2017: $C^k$ by the L-step norm criterion, "
                              "$L \\leq 2$")
    assert ax.get_legend().get_title().get_text().startswith("certified: ")
    mesh = next(c for c in ax.collections if isinstance(c, QuadMesh))
    ok = np.asarray(mesh.get_array()).reshape(31, 31) >= 0
    # certified cells reach neither edge (the margin) but span most of each axis
    assert not (ok[0].any() or ok[-1].any() or ok[:, 0].any() or ok[:, -1].any())
    assert ok.any(axis=0).sum() > 0.7 * 31 and ok.any(axis=1).sum() > 0.7 * 31
    assert ax.get_xlim() != ax.get_ylim()  # fitted per axis, not one square


def test_figures_prints_each_file_as_it_is_written(tmp_path, monkeypatch) -> None:
    """The first name is out before the second figure is drawn: a failing second figure
    leaves the first file and its name printed."""
    from subdiv.plotting import figures

    def broken():
        raise figures.PointsFileError("second figure failed")

    monkeypatch.setitem(figures.FIGURES, "tws-fig3", broken)
    result = run("figures", "--out", str(tmp_path), "--only", "tws-fig2", "--only",
                 "tws-fig3")
    assert result.exit_code == 2
    assert result.stdout.splitlines() == [str(tmp_path / "tws-fig2.png")]
    assert (tmp_path / "tws-fig2.png").is_file()


@pytest.mark.parametrize("quiet", [[], ["--quiet"]])
def test_figures_piped_prints_only_the_file_list(tmp_path, quiet) -> None:
    result = run("figures", "--out", str(tmp_path), "--only", "tws-fig2", "--only",
                 "tws-fig4", *quiet)
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines() == [str(tmp_path / "tws-fig2.png"),
                                          str(tmp_path / "tws-fig4.png")]
    assert result.stderr == ""


def test_refine_to_svg_states_the_projection_of_3d_points(tmp_path) -> None:
    data = tmp_path / "helix.csv"
    data.write_text(HELIX)
    out = tmp_path / "h.svg"
    result = run("refine", "b-spline", "-i", str(data), "--open", "-k", "2", "-o", str(out))
    assert result.exit_code == 0, result.output
    notes = [line for line in result.stderr.splitlines() if line.startswith("note:")]
    assert len(notes) == 1 and "z is not drawn" in notes[0] and "(x, y)" in notes[0]
    assert out.read_text().count("z is not drawn") == 2  # <desc> and the visible caption
    flat = tmp_path / "flat.svg"
    result = run("refine", "b-spline", "-i", STAR, "-k", "2", "-o", str(flat))
    assert result.exit_code == 0 and "note:" not in result.stderr
    assert "not drawn" not in flat.read_text()
    csv = tmp_path / "h.csv"
    result = run("refine", "b-spline", "-i", str(data), "--open", "-k", "2", "-o", str(csv))
    assert "note:" not in result.stderr and csv.read_text().startswith("x,y,z\n")


def test_figures_output_errors_name_out(tmp_path) -> None:
    not_a_folder = tmp_path / "notdir"
    not_a_folder.write_text("x")
    result = run("figures", "--out", str(not_a_folder), "--only", "tws-fig2")
    assert result.exit_code == 2 and result.stderr.rstrip().endswith("give a folder with --out")
    folder = tmp_path / "figs"
    folder.mkdir()
    locked = folder / "tws-fig2.png"
    locked.write_bytes(b"keep")
    locked.chmod(0o444)
    result = run("figures", "--out", str(folder), "--only", "tws-fig2")
    assert result.exit_code == 2 and "choose another --out DIR" in result.stderr
    assert locked.read_bytes() == b"keep"
