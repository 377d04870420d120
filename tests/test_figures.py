"""Tests of the figures and the plotting CLI: every figure is produced, files are atomic."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import re

import matplotlib.image
import numpy as np
import pytest
from click.testing import CliRunner
from matplotlib.collections import QuadMesh
from matplotlib.legend import Legend
from matplotlib.lines import Line2D
from matplotlib.text import Text

from subdiv.cli.main import main
from subdiv.core.errors import PointsFileError
from subdiv.data import data_path, load
from subdiv.plotting.figures import FIGURES, make_figures


@pytest.fixture(scope="module")
def made(tmp_path_factory: pytest.TempPathFactory) -> dict:
    """``make_figures`` run once over every figure: the paths, the progress calls (with
    whether the file existed at the call) and each drawn Figure, kept for inspection."""
    folder = tmp_path_factory.mktemp("made")
    figures: dict = {}
    calls: list = []
    originals = dict(FIGURES)
    try:
        for name, draw in originals.items():
            FIGURES[name] = lambda draw=draw, name=name: figures.setdefault(name, draw())
        written = make_figures(folder, progress=lambda path, done, total: calls.append(
            (path.name, done, total, path.is_file())))
    finally:
        FIGURES.update(originals)
    return {"folder": folder, "written": written, "calls": calls, "figures": figures}


def test_every_figure_is_written(made: dict) -> None:
    written = made["written"]
    assert [p.stem for p in written] == list(FIGURES)
    for path in written:
        assert path.stat().st_size > 10_000
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in made["folder"].iterdir()) == sorted(p.name for p in written)


def test_progress_is_called_once_per_file_in_order_after_it_is_written(made: dict) -> None:
    total = len(FIGURES)
    assert made["calls"] == [(f"{name}.png", k, total, True)
                             for k, name in enumerate(FIGURES, start=1)]


def test_default_resolution_is_not_tiny(made: dict) -> None:
    height, width = matplotlib.image.imread(made["folder"] / "wang-li-fig1.png").shape[:2]
    assert width >= 800 and height >= 600  # was 546 x 520 at 130 dpi


def _render(fig):
    """Lay the figure out and draw it once (Agg); the renderer, for window extents."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return canvas.get_renderer()


def _legends(ax) -> list:
    return [a for a in [ax.get_legend(), *ax.artists] if isinstance(a, Legend)]


def _display_points(artist) -> np.ndarray:
    """The artist's data as display points, every segment sampled (a line that only
    crosses a box has no vertex in it)."""
    if isinstance(artist, Line2D):
        xy = np.column_stack(artist.get_data()).astype(float)
        xy = xy[np.all(np.isfinite(xy), axis=1)]
        if artist.get_linestyle() not in ("None", "none", " ", "") and len(xy) > 1:
            s = np.linspace(0, 1, 16, endpoint=False)[:, None, None]
            xy = np.concatenate([(xy[:-1] + s * np.diff(xy, axis=0)).reshape(-1, 2), xy])
        return artist.get_transform().transform(xy)
    paths = artist.get_paths() if hasattr(artist, "get_paths") else [artist.get_path()]
    trans = artist.get_transform()
    return np.concatenate([trans.transform(p.interpolated(16).vertices) for p in paths]
                          or [np.empty((0, 2))])


def _inside(points: np.ndarray, box) -> np.ndarray:
    return ((points[:, 0] > box.x0 + 1) & (points[:, 0] < box.x1 - 1)
            & (points[:, 1] > box.y0 + 1) & (points[:, 1] < box.y1 - 1))


def _all_figures(made: dict) -> dict:
    from subdiv.plotting.fit_example import fit_example_figure

    return {**made["figures"], "fit-example": fit_example_figure()}


def test_no_legend_covers_any_data(made: dict) -> None:
    """In display coordinates, after layout: no line, marker, band, bar or inset of any
    figure reaches into a legend box, and legends do not overlap each other."""
    checked = 0
    for name, fig in _all_figures(made).items():
        renderer = _render(fig)
        for ax in fig.axes:
            for legend in _legends(ax):
                box = legend.get_window_extent(renderer)
                checked += 1
                for artist in [*ax.lines, *ax.collections, *ax.patches]:
                    if not artist.get_visible() or isinstance(artist, QuadMesh):
                        continue
                    points = _display_points(artist)
                    if artist.get_clip_on():  # drawn only inside the axes box
                        points = points[_inside(points, ax.get_window_extent(renderer))]
                    hit = _inside(points, box)
                    assert not hit.any(), f"{name}: legend covers {artist!r}"
                if any(isinstance(c, QuadMesh) for c in ax.collections):  # fills the axes
                    assert not box.overlaps(ax.get_window_extent(renderer)), name
                for child in ax.child_axes:  # insets
                    assert not box.overlaps(child.get_window_extent(renderer)), name
                for other in _legends(ax):
                    if other is not legend:
                        assert not box.overlaps(other.get_window_extent(renderer)), name
    assert checked >= 7  # fig1, fig2, smoothness, uv map (2), shape, fit example (2)


MATH = re.compile(r"\$[^$]*\$")
ASCII_MATH = re.compile(r"C\^|\balpha\b|Hoelder|\bphi\b|<=|\bL = 1\b|\bQ0\b|\bR0\b")


def test_every_text_is_typeset(made: dict) -> None:
    """No title, label or legend text spells alpha, Hoelder, C^k or phi in ASCII."""
    for name, fig in _all_figures(made).items():
        for text in fig.findobj(Text):
            plain = MATH.sub("", text.get_text())
            assert not ASCII_MATH.search(plain), f"{name}: {text.get_text()!r}"


def test_smoothness_legend_explains_every_item(made: dict) -> None:
    fig = made["figures"]["wang-li-smoothness"]
    ax = fig.axes[0]
    legend = ax.get_legend()
    labels = [t.get_text() for t in legend.get_texts()]
    handles = legend.legend_handles
    # the red point claims have their own entry, a red dot
    (dot,) = [h for h, label in zip(handles, labels, strict=True) if "single value" in label]
    assert dot.get_marker() == "o" and dot.get_color() == "tab:red"
    assert any("nothing certified" in label for label in labels)  # the level below 0
    assert any("upper bound" in label for label in labels)  # the band
    # every labelled artist of the axes is in the legend
    named = {a.get_label() for a in [*ax.lines, *ax.collections]
             if not a.get_label().startswith("_")}
    assert named <= set(labels)
    # the band is visible: in the zoom inset it is at least 6 pixels tall somewhere
    _render(fig)
    (inset,) = ax.child_axes
    lower, upper = (ln.get_ydata() for ln in inset.lines[:2])
    gap = np.nanmax(np.asarray(upper) - np.asarray(lower))
    span = np.diff(inset.get_ylim())[0]
    assert gap / span * inset.get_window_extent().height > 6


def test_order_map_has_a_discrete_legend_not_a_colour_bar(made: dict) -> None:
    from subdiv.analysis.ranges import two_parameter_regions
    from subdiv.core.catalog import scheme

    fig = made["figures"]["tws-uv-map"]
    assert not [a for a in fig.axes if a.get_label() == "<colorbar>"]
    family = scheme("tan-wang-shi-2017")
    regions = two_parameter_regions(family.mask, ("u", "v"), lmax=2, grid=(61, 41),
                                    window=((-1, 3), (-1, 2)), label=family.label)
    orders = sorted({k for row in regions.order_map for k in row})
    (ax,) = fig.axes
    order_legend = next(lg for lg in _legends(ax) if "certified" in lg.get_title().get_text())
    expected = ["none certified" if k < 0 else f"$C^{{{k}}}$" for k in orders]
    assert [t.get_text() for t in order_legend.get_texts()] == expected
    # each patch has the colour its order has in the map
    mesh = next(c for c in ax.collections if isinstance(c, QuadMesh))
    values = np.asarray(mesh.get_array()).reshape(-1)
    colours = mesh.to_rgba(values)
    for k, patch in zip(orders, order_legend.get_patches(), strict=True):
        at = np.flatnonzero(values == k)[0]
        assert np.allclose(patch.get_facecolor(), colours[at])


def test_fig3_shows_the_diverging_curves_polygon_in_an_inset(made: dict) -> None:
    fig = made["figures"]["wang-li-fig3"]
    panel_a, panel_b = fig.axes[:2]
    assert not panel_a.child_axes  # t = -1: polygon and curve of one size
    (inset,) = panel_b.child_axes
    assert "inset" in panel_b.get_title() and "own scale" in panel_b.get_title()
    star = load("star.csv")[0]
    (drawn,) = inset.lines
    ring = np.vstack([star, star[:1]])
    assert np.allclose(np.column_stack(drawn.get_data()), ring)
    box = inset.get_window_extent(_render(fig))
    width = box.width
    assert width > 0.12 * panel_b.get_window_extent().width  # a polygon, not a dot
    curve = max(panel_b.lines, key=lambda ln: len(ln.get_xdata()))
    assert not _inside(_display_points(curve), box).any()  # the inset hides no curve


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


def test_fig3_states_the_proven_dimension_bound_beside_the_estimate() -> None:
    """An alpha-Hoelder plane curve has box dimension <= 1/alpha: the t = -1 panel's
    8-level box count (1.40) is above 1/alpha = 1.387, and the title must say so."""
    import re

    import subdiv
    from subdiv.plotting import figures

    fig = figures.wang_li_fig3()
    title = fig.axes[0].get_title()
    est = float(re.search(r"box-counting est\. ([0-9.]+)", title).group(1))
    bound = float(re.search(r"certified: dimension \$\\leq 1/\\alpha \\leq\$ ([0-9.]+)",
                            title).group(1))
    alpha = subdiv.hoelder_regularity(subdiv.scheme("wang-li-2018", t="-1"))
    lower = alpha.alpha_bounds[0]  # the checker's bound: the printed cap is rounded up
    assert alpha.certified and 1 / lower <= bound < 1 / lower + 1e-3
    assert "proven" not in title
    assert est > bound  # why the bound is shown
    assert "1/\\alpha" not in fig.axes[1].get_title()  # at t = 2.35 the bound exceeds 2


def test_fig3_bound_says_estimate_without_a_certificate() -> None:
    import subdiv
    from subdiv.plotting.figures import _dimension_cap

    s = subdiv.scheme("wang-li-2018", t="-1")
    cap, line = _dimension_cap(subdiv.hoelder_regularity(s, certify=False))
    assert line.startswith("\nestimate, not certified:")
    cap_certified, line_certified = _dimension_cap(subdiv.hoelder_regularity(s))
    assert line_certified.startswith("\ncertified:") and cap_certified >= cap - 1e-9


def test_fig3_says_in_the_figure_that_the_box_count_is_an_estimate() -> None:
    from subdiv.plotting import figures

    fig = figures.wang_li_fig3()
    note = fig.get_supxlabel()
    assert "an estimate and not a bound" in note and "8 refinement levels" in note
    assert all("box-counting est." in ax.get_title() for ax in fig.axes[:2])


def test_uv_map_title_names_the_criterion_and_the_zoom() -> None:
    from subdiv.plotting import figures

    ax = figures.tws_uv_map().axes[0]
    assert "by the L-step norm criterion, $L \\leq 2$" in ax.get_title()
    assert "continue beyond" in ax.get_title()  # the fixed window cuts the C^0 region
    titles = [a.get_title().get_text() for a in ax.get_children()
              if type(a).__name__ == "Legend"]
    assert "certified ($L \\leq 2$,\nsufficient only)" in titles
