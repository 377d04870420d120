"""The committed figures in docs/figures are what ``subdiv figures`` draws today, and the
numbers their titles show are the numbers docs/papers.md quotes (issue 10 item 6).

PNG bytes may vary between matplotlib builds, so the images are compared decoded: same
size, and at most ``STALE_PIXELS`` of the pixels differ by more than 0.1 in any channel.
On one matplotlib build the render is byte-identical; a stale figure differs in far more
pixels (a missing pair of markers in wang-li-smoothness.png: 6.7e-4 of them; a title's
box dimension changed from 1.64 to 1.59: 3.1e-4).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("matplotlib")

import matplotlib

matplotlib.use("Agg")
import matplotlib.image

from subdiv.plotting.figures import FIGURES, save_figure

DOCS = Path(__file__).resolve().parents[1] / "docs"
STALE_PIXELS = 5e-5


def _surface_torus(path: Path) -> object:
    from subdiv.plotting.surface import torus_figure

    return torus_figure(path)  # saves at the dpi docs/make_surface_figures.py uses


OTHER_FIGURES = {"surface-torus": _surface_torus}
"""Committed figures made by ``python docs/make_surface_figures.py`` (the same function)."""
ALL_FIGURES = {**FIGURES, **OTHER_FIGURES}


@pytest.fixture(scope="module")
def rendered(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[Path, list[str]]]:
    """Every figure drawn afresh (the code of ``subdiv figures``), with its axes' titles."""
    folder = tmp_path_factory.mktemp("figures")
    out = {}
    for name, draw in FIGURES.items():
        fig = draw()
        titles = [ax.get_title() for ax in fig.axes]
        out[name] = (save_figure(fig, folder / f"{name}.png"), titles)
    for name, draw_into in OTHER_FIGURES.items():
        fig = draw_into(folder / f"{name}.png")
        out[name] = (folder / f"{name}.png", [ax.get_title() for ax in fig.axes])
    return out


def test_every_figure_is_committed() -> None:
    committed = {p.stem for p in (DOCS / "figures").glob("*.png")}
    assert set(ALL_FIGURES) <= committed


@pytest.mark.parametrize("name", list(ALL_FIGURES))
def test_committed_figure_is_not_stale(rendered: dict, name: str) -> None:
    fresh = matplotlib.image.imread(rendered[name][0])
    committed = matplotlib.image.imread(DOCS / "figures" / f"{name}.png")
    how = ("python docs/make_surface_figures.py" if name in OTHER_FIGURES
           else "subdiv figures --out docs/figures")
    assert fresh.shape == committed.shape, f"{name}: run `{how}`"
    differing = float((np.abs(fresh - committed).max(axis=-1) > 0.1).mean())
    assert differing <= STALE_PIXELS, (
        f"docs/figures/{name}.png is stale ({differing:.2e} of its pixels differ): "
        f"run `{how}`")


def test_fig3_titles_show_the_numbers_docs_quote(rendered: dict) -> None:
    papers = (DOCS / "papers.md").read_text(encoding="utf-8")
    titles = rendered["wang-li-fig3"][1]
    for t in ("-1", "2.35"):
        (title,) = [x for x in titles if f"t = {t}:" in x]
        dim = re.search(r"box-counting est\. ([\d.]+)", title).group(1)
        row = next(line for line in papers.splitlines() if line.startswith(f"| {t} |"))
        assert row.split("|")[5].strip().startswith(dim), (title, row)
