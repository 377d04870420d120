"""subdiv.fit.least_squares and gcv_smoothing against interpolation, regression and dense
linear algebra."""

from __future__ import annotations

import numpy as np
import pytest

import subdiv
from subdiv.analysis.limit import project_to_limit
from subdiv.fit import (
    FitDataError,
    FitError,
    TooFewPointsError,
    evaluate,
    gcv_smoothing,
    interpolate,
    least_squares,
)
from subdiv.fit.basis import design_matrix, limit_basis
from subdiv.fit.least_squares import difference_matrix, parameters_for
from subdiv.refinement.plan import make_plan

CUBIC = subdiv.scheme("b-spline", degree=3)


def _helix(n: int) -> tuple[np.ndarray, np.ndarray]:
    t = np.linspace(0, 6 * np.pi, n)
    return t, np.c_[np.cos(t), np.sin(t), t / (6 * np.pi)]


@pytest.mark.parametrize("scheme", [CUBIC, subdiv.scheme("chaikin"),
                                    subdiv.scheme("wang-li-2018", t="1/2")],
                         ids=lambda s: s.label)
@pytest.mark.parametrize("closed", [True, False])
def test_zero_smoothing_with_m_equal_n_is_interpolation(scheme, closed) -> None:
    q = np.random.default_rng(2).standard_normal((15, 2))
    lsq = least_squares(scheme, q, 15, smoothing=0.0, closed=closed)
    interp = interpolate(scheme, q, closed=closed)
    assert np.max(np.abs(lsq.control - interp.control)) < 1e-10
    assert lsq.residual_rms < 1e-10


def test_evaluation_matches_refine_and_limit_projection() -> None:
    scheme = subdiv.scheme("wang-li-2018", t="1/2")
    control = np.random.default_rng(4).standard_normal((12, 2))
    levels = 5
    for closed in (True, False):
        fine = project_to_limit(scheme, subdiv.refine(scheme, control, levels=levels,
                                                      closed=closed), closed=closed)
        t = make_plan(scheme.mask, 12, levels, closed=closed).parameters()
        inner = slice(None) if closed else slice(40, -40)  # refine's ends re-reflect
        got = evaluate(scheme, control, t[inner], closed=closed)
        assert np.max(np.abs(got - fine[inner])) < 1e-12


def test_noisy_helix_fit_is_closer_to_the_true_helix(capsys) -> None:
    n = 50_000
    _, true = _helix(n)
    noisy = true + 0.01 * np.random.default_rng(7).standard_normal(true.shape)
    fit = least_squares(CUBIC, noisy, 500, smoothing=1e-2, closed=False)
    curve = evaluate(CUBIC, fit.control, fit.parameters, closed=False)
    before = np.sqrt(np.mean(np.sum((noisy - true) ** 2, axis=1)))
    after = np.sqrt(np.mean(np.sum((curve - true) ** 2, axis=1)))
    with capsys.disabled():
        print(f"\nnoisy helix: RMS error {before:.4g} -> {after:.4g} ({before / after:.1f}x)")
    assert after < before / 5


def test_infinite_smoothing_of_order_2_gives_the_regression_line() -> None:
    rng = np.random.default_rng(1)
    x = np.linspace(0, 1, 400)
    q = np.c_[x, np.sin(6 * x) + 0.1 * rng.standard_normal(400)]
    fit = least_squares(CUBIC, q, 20, smoothing=1e9, order=2, closed=False, boundary="linear")
    curve = evaluate(CUBIC, fit.control, fit.parameters, closed=False, boundary="linear")
    # the penalty forces collinear control points; the limit of a straight polygon with
    # linear ghosts is that line, so the fit is the least-squares line in the parameter
    t = fit.parameters
    line = np.column_stack([np.polyval(np.polyfit(t, q[:, k], 1), t) for k in range(2)])
    assert np.max(np.abs(curve - line)) < 1e-5


def test_chord_and_centripetal_parameters() -> None:
    q = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 4.0], [0.0, 4.0]])
    t, rule = parameters_for(q, 4, "chord", closed=True)
    assert rule == "chord" and np.allclose(t, [0.0, 0.4, 2.0, 2.4])  # lengths 1, 4, 1, 4
    t, _ = parameters_for(q, 4, "centripetal", closed=True)
    assert np.allclose(t, [0.0, 2 / 3, 2.0, 8 / 3])
    t, rule = parameters_for(q, 4, np.array([0.0, 1.0, 2.0, 3.0]), closed=False)
    assert rule == "given"
    fit = least_squares(CUBIC, q, 4, parameterization="chord")
    assert fit.parameterization == "chord"


def test_difference_matrix() -> None:
    D = difference_matrix(5, 3, closed=True).toarray()
    assert D[0].tolist() == [-1.0, 3.0, -3.0, 1.0, 0.0]
    assert D[4].tolist() == [3.0, -3.0, 1.0, 0.0, -1.0]


def test_gcv_trace_is_the_hat_matrix_trace_and_the_choice_is_sensible() -> None:
    t = np.linspace(0, 2 * np.pi, 300, endpoint=False)
    true = np.c_[np.cos(t), np.sin(2 * t)]
    noisy = true + 0.05 * np.random.default_rng(3).standard_normal(true.shape)
    g = gcv_smoothing(CUBIC, noisy, 60)
    # independent dense hat matrix at the chosen weight
    A = design_matrix(limit_basis(CUBIC), g.fit.parameters, 60, True, None).toarray()
    D = difference_matrix(60, 2, True).toarray()
    H = A @ np.linalg.solve(A.T @ A + g.smoothing * D.T @ D, A.T)
    assert g.dof == pytest.approx(np.trace(H), rel=1e-9)
    assert g.trace == "exact"
    n = 300
    score = n * np.sum((H @ noisy - noisy) ** 2) / (n - np.trace(H)) ** 2
    assert g.score == pytest.approx(score, rel=1e-9)
    assert g.score <= np.nanmin(g.scores) * (1 + 1e-12)

    def err(s: float) -> float:
        c = evaluate(CUBIC, least_squares(CUBIC, noisy, 60, smoothing=s).control, g.fit.parameters)
        return float(np.sqrt(np.mean(np.sum((c - true) ** 2, axis=1))))

    assert err(g.smoothing) < err(0.0)
    assert err(g.smoothing) < err(g.smoothing * 1e4)


def test_hutchinson_trace_above_the_exact_limit() -> None:
    t = np.linspace(0, 2 * np.pi, 3000, endpoint=False)
    noisy = np.c_[np.cos(t), np.sin(t)] + 0.01 * np.random.default_rng(0).standard_normal(
        (3000, 2))
    g = gcv_smoothing(CUBIC, noisy, 600, candidates=[1e-3])
    assert g.trace == "hutchinson"
    A = design_matrix(limit_basis(CUBIC), g.fit.parameters, 600, True, None).toarray()
    D = difference_matrix(600, 2, True).toarray()
    gram = A.T @ A
    exact = np.trace(np.linalg.solve(gram + 1e-3 * D.T @ D, gram))
    assert g.dof == pytest.approx(exact, rel=0.05)  # 64 probes: a few per cent


def test_bad_input() -> None:
    q = np.random.default_rng(0).standard_normal((10, 2))
    with pytest.raises(TooFewPointsError, match="exceeds the 10 data points"):
        least_squares(CUBIC, q, 11)
    dup = q.copy()
    dup[4] = dup[3]
    with pytest.raises(FitDataError, match="data points 3 and 4 coincide"):
        least_squares(CUBIC, dup, 5, parameterization="chord")
    least_squares(CUBIC, dup, 5, parameterization="uniform")  # fine with uniform
    nan = q.copy()
    nan[2, 0] = np.nan
    with pytest.raises(FitDataError, match="finite"):
        least_squares(CUBIC, nan, 5)
    with pytest.raises(FitError, match="order"):
        least_squares(CUBIC, q, 5, order=9)
    with pytest.raises(FitError, match="smoothing"):
        least_squares(CUBIC, q, 5, smoothing=-1)
    with pytest.raises(FitError, match="parameterization"):
        least_squares(CUBIC, q, 5, parameterization="arc")
    with pytest.raises(TooFewPointsError, match="at least 3"):
        least_squares(CUBIC, q, 2)
    with pytest.raises(FitDataError, match=r"\[0, 4\]"):
        least_squares(CUBIC, q, 5, closed=False, parameterization=np.linspace(0, 5, 10))


def test_result_objects() -> None:
    q = np.random.default_rng(0).standard_normal((30, 2))
    fit = least_squares(CUBIC, q, 10, smoothing=0.5, parameterization="centripetal")
    text = repr(fit)
    assert "\n" not in text and "smoothing=0.5" in text and "param=centripetal" in text
    assert "condition=" in text and "residual_rms=" in text
    assert "basis error" in str(fit)
    d = fit.to_dict()
    assert d["n_data"] == 30 and d["n_control"] == 10 and "parameters" not in d
    assert len(fit.to_dict(include_parameters=True)["parameters"]) == 30
