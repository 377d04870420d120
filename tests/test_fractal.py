"""Tests of fractal behaviour: box counting on curves of known dimension, and the Wang-Li
fractal examples t = -1 and t = 2.35 classified by theory and measurement."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import subdiv
from subdiv.analysis.fractal import box_counting_dimension, fractal_report
from subdiv.core.errors import InvalidPointsError

STAR = subdiv.data.load("star")[0]


def koch(level: int) -> np.ndarray:
    pts = np.array([[0.0, 0.0], [1.0, 0.0]])
    rot = np.array([[0.5, -np.sqrt(3) / 2], [np.sqrt(3) / 2, 0.5]])
    for _ in range(level):
        out = [pts[0]]
        for a, b in itertools.pairwise(pts):
            d = (b - a) / 3
            out += [a + d, a + d + rot @ d, a + 2 * d, b]
        pts = np.array(out)
    return pts


def test_box_counting_on_known_dimensions() -> None:
    line = box_counting_dimension(np.column_stack([np.linspace(0, 1, 5000),
                                                   np.linspace(0, 2, 5000)]), closed=False)
    assert line.dimension == pytest.approx(1.0, abs=0.03) and line.r_squared > 0.999
    snow = box_counting_dimension(koch(7), closed=False)
    assert snow.dimension == pytest.approx(np.log(4) / np.log(3), abs=0.06)
    assert snow.r_squared > 0.99


def test_box_counting_refuses_coarse_curves() -> None:
    with pytest.raises(InvalidPointsError, match="too coarse"):
        box_counting_dimension(np.vstack([STAR, STAR]), closed=True)


def test_wang_li_fractal_examples() -> None:
    rough = fractal_report(subdiv.scheme("wang-li-2018", t=-1), STAR, levels=8)
    assert rough.verdict == "continuous but not C^1"  # alpha about 0.72
    assert "norm criterion proves C^0" in rough.theory
    assert 0 < rough.empirical_hoelder < 1
    assert rough.box.dimension > 1.2
    wild = fractal_report(subdiv.scheme("wang-li-2018", t="2.35"), STAR, levels=8)
    assert wild.verdict == "continuous but not C^1"  # alpha about 0.40
    assert "norm criterion proves nothing" in wild.theory
    assert wild.box.dimension > rough.box.dimension
    smooth = fractal_report(subdiv.scheme("wang-li-2018", t="1/2"), STAR, levels=8)
    assert smooth.verdict == "C^3"  # alpha = 4 exactly: C^3, not C^4
    assert smooth.box.dimension == pytest.approx(1.0, abs=0.05)
    assert smooth.decay_rate == pytest.approx(0.5, abs=0.01)


def test_non_convergent_mask_is_reported_not_raised() -> None:
    bad = subdiv.Scheme.from_mask("[1, 1, 1]/2")
    report = fractal_report(bad, STAR, levels=5)
    assert report.verdict == "no continuous limit"


@pytest.fixture(scope="module")
def wang_li_reports() -> dict:
    return {t: fractal_report(subdiv.scheme("wang-li-2018", t=t), STAR, levels=8)
            for t in ("-1", "2.35", "1/2")}


# docs/papers.md, section 5 table: (alpha bounds, decay rate, box dimension), 8 levels,
# quoted to two decimals; the tests allow 0.005 on alpha and decay, 0.01 on dimensions
DOC_FRACTAL = {"-1": ((0.72, 0.72), 0.63, 1.40), "2.35": ((0.37, 0.41), 0.79, 1.59),
               "1/2": ((4.0, 4.0), 0.50, 1.02)}


@pytest.mark.parametrize("t", list(DOC_FRACTAL))
def test_fractal_numbers_in_the_papers_doc(wang_li_reports: dict, t: str) -> None:
    import re

    from subdiv.refinement.refine import refine

    rep = wang_li_reports[t]
    (alo, ahi), decay, dim = DOC_FRACTAL[t]
    assert rep.levels == 8
    lo, hi = (float(x) for x in re.search(r"alpha in \[([-\d.e]+), ([-\d.e]+)\]",
                                          rep.theory).groups())
    assert alo - 0.005 <= lo <= hi <= ahi + 0.005
    # independent decay rate: largest closed-polygon step of levels 5..8, geometric mean
    scheme = subdiv.scheme("wang-li-2018", t=t)
    steps = []
    for k in range(5, 9):
        pts = refine(scheme, STAR, k, closed=True)
        steps.append(np.max(np.linalg.norm(np.diff(np.vstack([pts, pts[:1]]), axis=0), axis=1)))
    assert rep.decay_rate == pytest.approx((steps[-1] / steps[0]) ** (1 / 3), rel=1e-9)
    assert rep.decay_rate == pytest.approx(decay, abs=0.005)
    assert rep.box.dimension == pytest.approx(dim, abs=0.01) and rep.box.r_squared > 0.998


def test_fractal_alpha_from_an_explicit_product() -> None:
    """Independent of the JSR search: rho of the reported spectrum-maximising product,
    built here from the 4th difference mask a^(4)/16, gives the alpha quoted (0.72, 0.40)."""
    from subdiv.analysis.regularity import DEFAULT_SWEEP_BUDGET, hoelder_regularity

    for t, alpha in [("-1", 0.72), ("2.35", 0.40)]:
        mask = subdiv.scheme("wang-li-2018", t=t).mask
        reg = hoelder_regularity(mask, DEFAULT_SWEEP_BUDGET)
        c = [float(x) for x in mask.coefficients]
        for _ in range(4):  # divide by (1 + z) and multiply by 2, four times
            q = [c[0]]
            for x in c[1:-1]:
                q.append(x - q[-1])
            c = [2 * x for x in q]
        b = np.array(c) / 16
        K = len(b) - 1
        T = [np.array([[b[e + 2 * r - j] if 0 <= e + 2 * r - j < len(b) else 0.0
                        for j in range(K)] for r in range(K)]) for e in (0, 1)]
        prod = np.eye(K)
        for d in reg.product:
            prod = T[d] @ prod
        rho = max(abs(np.linalg.eigvals(prod))) ** (1 / len(reg.product))
        assert -np.log2(rho) == pytest.approx(reg.alpha, abs=1e-9)
        assert reg.alpha == pytest.approx(alpha, abs=0.005)
        assert reg.lower > 0 and reg.upper < 1  # certified: continuous, not C^1
