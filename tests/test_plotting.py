"""Tests of the plotting functions: they return the artists they drew (Agg backend)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

import subdiv
from subdiv import plotting

STAR = np.loadtxt(subdiv.data_path("star.csv"), delimiter=",", skiprows=1)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def test_plot_curve_returns_lines_with_the_refined_points() -> None:
    _fig, ax = plt.subplots()
    artists = plotting.plot_curve(subdiv.scheme("chaikin"), STAR, levels=3, ax=ax,
                                  color="red")
    x, _y = artists["curve"].get_data()
    assert len(x) == len(STAR) * 8 + 1  # closed: first point repeated
    assert artists["curve"].get_color() == "red"
    assert artists["control"].get_linestyle() == "--"
    assert artists["curve"].axes is ax


def test_plot_family_one_line_per_value() -> None:
    lines = plotting.plot_family(subdiv.scheme("wang-li-2018"), "t", ["0", "1/2", "1"], STAR,
                                 levels=3)
    assert [ln.get_label() for ln in lines[:3]] == ["t = 0", "t = 1/2", "t = 1"]
    assert len(lines) == 4


def test_basic_limit_function_plot_is_the_exact_one() -> None:
    from scipy.interpolate import BSpline

    lines = plotting.plot_basic_limit_function("b-spline", levels=5, derivatives=1)
    assert [ln.get_label() for ln in lines] == ["$\\varphi$", "$\\varphi'$"]
    x, phi = lines[0].get_data()
    basis = BSpline.basis_element(np.arange(-2.0, 3.0), extrapolate=False)
    assert np.allclose(phi, np.nan_to_num(basis(x)), atol=1e-14)  # exact, not refined
    x1, d1 = lines[1].get_data()
    assert np.allclose(d1, np.nan_to_num(basis.derivative()(x1)), atol=1e-12)
    # the four-point scheme (alpha = 2): phi' exists; it matches the slope of phi
    four = subdiv.scheme("four-point", w="1/16")
    _, ax = plt.subplots()
    lines = plotting.plot_basic_limit_function(four, levels=8, derivatives=1, ax=ax)
    (x, phi), (_, d1) = lines[0].get_data(), lines[1].get_data()
    assert np.allclose(d1, np.gradient(phi, x), atol=2e-2)
    assert "unproven" not in ax.get_title()


def test_derivatives_the_scheme_lacks_are_refused_or_titled_unproven() -> None:
    four = subdiv.scheme("four-point", w="1/16")  # alpha = 2
    with pytest.raises(subdiv.LimitError, match="C\\^2"):
        plotting.plot_basic_limit_function(four, levels=6, derivatives=3)
    for comb in (False, True):
        with pytest.raises(subdiv.LimitError, match="C\\^2"):
            plotting.plot_curvature(four, STAR, levels=3, comb=comb)
    _, ax = plt.subplots()
    lines = plotting.plot_basic_limit_function(four, levels=6, derivatives=3, ax=ax,
                                               force=True)
    assert len(lines) == 4 and "not proven $C^{2}$" in ax.get_title()
    _, ax = plt.subplots()
    plotting.plot_curvature(four, STAR, levels=3, comb=True, ax=ax, force=True)
    assert "unproven: not proven $C^{2}$" in ax.get_title()


def test_curvature_plot_and_comb() -> None:
    plain = plotting.plot_curvature(subdiv.scheme("b-spline"), STAR, levels=5)
    assert len(plain["curvature"].get_xdata()) == len(STAR) * 32
    comb = plotting.plot_curvature(subdiv.scheme("b-spline"), STAR, levels=5, comb=True)
    assert len(comb["comb"].get_segments()) > 50


def test_regularity_and_region_plots() -> None:
    t = np.linspace(-1, 2, 31)
    art = plotting.plot_regularity(t, 2 - t**2, 2.1 - t**2, claimed={0: [(-0.5, 1.5)]},
                                   certified={1: [(0.0, 1.0)]})
    assert art["band"] is not None and len(art["levels"]) == 4
    assert art["claimed"][0].get_xdata().tolist() == [-0.5, 1.5]
    region = plotting.plot_region([0, 1, 2], [0, 1], np.arange(6).reshape(2, 3),
                                  polygons=[[(0, 0), (1, 0), (1, 1)]])
    assert region["mesh"].get_array().size == 6 and len(region["outlines"]) == 1


def test_derivative_labels_are_mathtext() -> None:
    lines = plotting.plot_basic_limit_function("b-spline", levels=4, derivatives=3,
                                               force=True)
    primes = [ln.get_label() for ln in lines]
    assert primes == ["$\\varphi$", "$\\varphi'$", "$\\varphi''$", "$\\varphi" + "'" * 3 + "$"]
    assert "$\\varphi$" in lines[0].axes.get_ylabel()


def test_three_d_points_are_drawn_in_three_d() -> None:
    helix = np.column_stack([np.cos(np.arange(8)), np.sin(np.arange(8)), 0.3 * np.arange(8)])
    drawn = plotting.plot_curve("b-spline", helix, levels=3, closed=False)
    ax = drawn["curve"].axes
    assert ax.name == "3d"
    x, y, z = drawn["curve"].get_data_3d()
    expected = subdiv.refine("b-spline", helix, 3, closed=False)
    assert np.allclose(np.column_stack([x, y, z]), expected)  # z kept, not dropped
    assert np.allclose(drawn["control"].get_data_3d()[2], helix[:, 2])
    _, flat = plt.subplots()
    with pytest.raises(subdiv.InvalidPointsError, match="3-D axes"):
        plotting.plot_curve("b-spline", helix, ax=flat)
    with pytest.raises(subdiv.InvalidPointsError, match="2-D or 3-D"):
        plotting.plot_curve("b-spline", np.hstack([helix, helix]), closed=False)
    lines = plotting.plot_family(subdiv.scheme("wang-li-2018"), "t", ["0", "1"], helix,
                                 levels=2, closed=False)
    assert {ln.axes.name for ln in lines} == {"3d"}
    comb = plotting.plot_curvature("b-spline", helix, levels=3, closed=False, comb=True)
    assert comb["curve"].axes.name == "3d"
    curve = np.column_stack(comb["curve"].get_data_3d())
    teeth = np.column_stack(comb["envelope"].get_data_3d()) - curve
    tangent = np.gradient(curve, axis=0)
    cosine = np.sum(teeth * tangent, axis=1) / np.maximum(
        np.linalg.norm(teeth, axis=1) * np.linalg.norm(tangent, axis=1), 1e-300)
    assert np.abs(cosine[2:-2]).max() < 0.05  # teeth along the normal, in 3-D
    assert np.ptp(teeth[:, 2]) > 0


def test_curvature_of_a_helix_is_the_helix_curvature() -> None:
    r, c = 2.0, 0.5  # r / (r^2 + c^2), unsigned, independent of the parameter speed
    t = np.linspace(0, 6 * np.pi, 4000)
    helix = np.column_stack([r * np.cos(t), r * np.sin(t), c * t])
    kappa = plotting.curvature(helix, closed=False)
    assert np.allclose(kappa[5:-5], r / (r**2 + c**2), rtol=1e-4)
    with pytest.raises(subdiv.InvalidPointsError):
        plotting.curvature(np.hstack([helix, helix]), closed=False)


def test_diverging_curve_gets_its_control_polygon_in_an_inset() -> None:
    wild = subdiv.scheme("wang-li-2018", t="2.35")
    drawn = plotting.plot_curve(wild, STAR, levels=6)
    curve = np.column_stack(drawn["curve"].get_data())
    assert np.ptp(curve, axis=0).max() > plotting.curves.CONTROL_INSET_RATIO * 2
    inset = drawn["inset"]
    (line,) = inset.lines
    assert np.allclose(np.column_stack(line.get_data()), np.vstack([STAR, STAR[:1]]))
    ax = drawn["curve"].axes
    ax.figure.canvas.draw()
    box = inset.get_window_extent()
    assert box.width > 0.1 * ax.get_window_extent().width  # the polygon, not a dot
    shown = ax.transData.transform(curve)
    inside = ((shown[:, 0] > box.x0) & (shown[:, 0] < box.x1)
              & (shown[:, 1] > box.y0) & (shown[:, 1] < box.y1))
    assert not inside.any()  # the inset covers none of the curve
    tame = plotting.plot_curve(subdiv.scheme("wang-li-2018", t="1/2"), STAR, levels=4)
    assert "inset" not in tame
    assert "inset" in plotting.plot_curve(subdiv.scheme("chaikin"), STAR, levels=2,
                                          control_inset=True)
    assert "inset" not in plotting.plot_curve(wild, STAR, levels=6, control_inset=False)


def test_order_map_legend_has_one_patch_per_distinct_order() -> None:
    orders = np.array([[-1, 0, 0, 2], [2, 2, 5, -1]])
    drawn = plotting.plot_order_map([0, 1, 2, 3], [0, 1], orders)
    texts = [t.get_text() for t in drawn["legend"].get_texts()]
    assert texts == ["none certified", "$C^{0}$", "$C^{2}$", "$C^{5}$"]
    colours = drawn["mesh"].to_rgba(drawn["mesh"].get_array().reshape(-1))
    assert len({tuple(c) for c in colours}) == 4  # one colour per order, no in-betweens
    for k, patch in zip((-1, 0, 2, 5), drawn["handles"], strict=True):
        at = np.flatnonzero(orders.reshape(-1) == k)[0]
        assert np.allclose(patch.get_facecolor(), colours[at])
    with pytest.raises(subdiv.InvalidArgumentError, match="integers"):
        plotting.plot_order_map([0, 1], [0], [[0.5, 1]])


def test_regularity_plot_labels_every_kind_once() -> None:
    t = np.linspace(0, 1, 11)
    art = plotting.plot_regularity(t, t, t + 0.1, claimed={0: [(0.0, 1.0)], 1: [(0.2, 0.8)],
                                                           2: [(0.5, 0.5), (0.7, 0.7)]},
                                   claim_source="Theorem 4")
    ax = art["alpha"].axes
    labels = [a.get_label() for a in [*ax.lines, *ax.collections]
              if not a.get_label().startswith("_")]
    assert len(labels) == len(set(labels)) == 4  # alpha, band, bar, dot
    assert any("Theorem 4" in label and "single value" in label for label in labels)
    assert "$\\alpha$" in ax.get_ylabel()


def test_legend_outside_sits_beside_the_axes() -> None:
    fig, ax = plt.subplots(layout="constrained")
    ax.plot([0, 1], [0, 1], label="x")
    for side in ("right", "below"):
        legend = plotting.legend_outside(ax, side=side)
        fig.canvas.draw()
        assert not legend.get_window_extent().overlaps(ax.get_window_extent())


def test_plotting_module_does_not_import_matplotlib_at_import_time() -> None:
    import subprocess
    import sys

    code = ("import sys, subdiv.plotting; "
            "print('matplotlib.pyplot' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"


def test_inset_with_no_free_corner_is_inside_the_axes_and_the_figure() -> None:
    """A starburst leaves no free box inside the curve's bounding box: the view is widened
    and the polygon drawn right of the curve, inside the axes (an inset beside the axes is
    outside the constrained layout and was cut off at the figure's edge)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6, 5), layout="constrained")
    ax = fig.add_subplot()
    wild = subdiv.scheme("four-point", w="5")
    with pytest.warns(subdiv.SubdivWarning):
        drawn = plotting.plot_curve(wild, STAR[:-1], levels=3, ax=ax)  # closed, 10 points
    curve = np.column_stack(drawn["curve"].get_data())
    assert all(plotting.curves._free_box(curve, s) is None for s in (0.3, 0.25, 0.2))
    fig.canvas.draw()
    box = drawn["inset"].get_tightbbox()  # with its tick labels and title
    frame, page = ax.get_window_extent(), fig.bbox
    assert frame.x0 <= box.x0 and box.x1 <= frame.x1 and frame.y0 <= box.y0 \
        and box.y1 <= frame.y1
    assert page.x1 >= box.x1
    shown = ax.transData.transform(curve)
    inset = drawn["inset"].get_window_extent()
    assert not ((shown[:, 0] > inset.x0) & (shown[:, 0] < inset.x1)
                & (shown[:, 1] > inset.y0) & (shown[:, 1] < inset.y1)).any()
