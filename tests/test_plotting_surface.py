"""The surface plots draw what was refined: the surface artist holds the refined grid's
quads, the control net is drawn, the aspect is equal, the torus figure is titled with t and
the Hoelder exponent that surface_regularity computes."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

import subdiv
from subdiv.plotting.surface import (
    plot_net,
    plot_surface,
    set_equal_aspect,
    torus_figure,
)
from subdiv.surface import refine, surface_regularity, torus_net
from subdiv.surface.errors import NetError


def test_plot_surface_draws_the_refined_grid_closed_in_both_directions() -> None:
    net = torus_net(6, 4)
    s = subdiv.scheme("wang-li-2018", t="1/2")
    artists = plot_surface(s, net, levels=2)
    grid = refine(s, net, levels=2)
    ax = artists["surface"].axes
    ax.figure.canvas.draw()  # 3-D collections project their paths when drawn
    # one polygon per quad of the wrapped (24 + 1) x (16 + 1) grid: closed both ways
    assert len(artists["surface"].get_paths()) == 24 * 16
    # the net's 6 + 1 wrapped rows of 4 + 1 points and 4 + 1 columns of 6 + 1 points
    lengths = sorted(len(seg) for seg in artists["control"].get_segments())
    assert lengths == [5] * 7 + [7] * 5
    lows = grid.reshape(-1, 3).min(axis=0)
    assert ax.get_xlim()[0] <= lows[0] + 1e-9
    plt.close("all")


def test_open_patch_without_net_and_given_axes() -> None:
    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    i, j = np.meshgrid(np.arange(5.0), np.arange(4.0), indexing="ij")
    net = np.stack([i, j, np.sin(i) * np.cos(j)], axis=-1)
    artists = plot_surface("b-spline", net, levels=2, closed=False, ax=ax, show_net=False,
                           color="tab:orange")
    assert set(artists) == {"surface"} and artists["surface"].axes is ax
    fig.canvas.draw()
    rows, cols = refine("b-spline", net, 2, closed=False).shape[:2]
    assert len(artists["surface"].get_paths()) == (rows - 1) * (cols - 1)
    with pytest.raises(NetError, match="3-D"):
        plot_net(net, ax=plt.figure().add_subplot())
    plt.close("all")


def test_equal_aspect_follows_the_data_extent() -> None:
    ax = plt.figure().add_subplot(projection="3d")
    set_equal_aspect(ax, np.array([[0.0, 0.0, 0.0], [6.0, 3.0, 1.5]]))
    aspect = np.asarray(ax.get_box_aspect())  # matplotlib rescales; the ratios are the data's
    np.testing.assert_allclose(aspect / aspect[2], [4.0, 2.0, 1.0], rtol=1e-6)
    plt.close("all")


def test_torus_figure_titles_name_t_and_the_surface_exponent(tmp_path) -> None:
    path = tmp_path / "torus.png"
    fig = torus_figure(path, t_values=("0", "-1"), levels=1, net_shape=(6, 4))
    assert path.stat().st_size > 10_000
    titles = [ax.get_title() for ax in fig.axes]
    for t, title in zip(("0", "-1"), titles, strict=True):
        alpha = surface_regularity(subdiv.scheme("wang-li-2018", t=t)).alpha
        assert title.startswith(f"Wang-Li t = {t}\n") and f"{alpha:.4g}" in title
    plt.close("all")
