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
    assert [ln.get_label() for ln in lines] == ["phi", "phi'"]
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
    assert len(lines) == 4 and "not proven C^2" in ax.get_title()
    _, ax = plt.subplots()
    plotting.plot_curvature(four, STAR, levels=3, comb=True, ax=ax, force=True)
    assert "unproven: not proven C^2" in ax.get_title()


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


def test_plotting_module_does_not_import_matplotlib_at_import_time() -> None:
    import subprocess
    import sys

    code = ("import sys, subdiv.plotting; "
            "print('matplotlib.pyplot' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "False"
