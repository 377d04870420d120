"""subdiv.fit.interpolate against independent computations (scipy splines, refine, pinv)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest
import scipy.interpolate as si
import sympy

import subdiv
from subdiv.analysis.limit import limit_points, limit_stencil, project_to_limit
from subdiv.fit import (
    FitDataError,
    FitError,
    IllConditionedError,
    TooFewPointsError,
    interpolate,
)
from subdiv.refinement.plan import make_plan

CUBIC = subdiv.scheme("b-spline", degree=3)
SCHEMES = [
    subdiv.scheme("b-spline", degree=3),
    subdiv.scheme("b-spline", degree=5),
    subdiv.scheme("chaikin"),
    subdiv.scheme("wang-li-2018", t="1/2"),
    subdiv.scheme("four-point", w="1/16"),
    subdiv.scheme("ternary-four-point", mu="1/27"),
    subdiv.scheme("dyn-floater-hormann-2005"),
]


def _data(n: int, closed: bool = True) -> np.ndarray:
    t = np.linspace(0, 2 * np.pi, n, endpoint=not closed)
    return np.c_[np.cos(t) + 0.3 * np.cos(3 * t), np.sin(t), 0.2 * np.sin(2 * t)]


def test_cubic_bspline_equals_scipy_periodic_interpolating_spline() -> None:
    n = 17
    q = _data(n)
    fit = interpolate(CUBIC, q)
    knots = np.arange(n + 1, dtype=float)
    ref = si.make_interp_spline(knots, np.vstack([q, q[:1]]), k=3, bc_type="periodic")
    # independent evaluation of our limit curve: refine 6 levels, project to the limit
    levels = 6
    fine = project_to_limit(CUBIC, subdiv.refine(CUBIC, fit.control, levels=levels))
    t = make_plan(CUBIC.mask, n, levels).parameters()
    assert np.max(np.abs(fine - ref(t))) < 1e-12
    assert np.max(np.abs(subdiv.fit.evaluate(CUBIC, fit.control, t) - ref(t))) < 1e-12
    assert fit.method == "fft"
    # eigenvalues 2/3 + cos(2 pi k / n) / 3; the smallest at k = 8 for n = 17
    assert fit.condition == pytest.approx(1 / (2 / 3 + np.cos(2 * np.pi * 8 / 17) / 3), 1e-12)


@pytest.mark.parametrize("scheme", SCHEMES, ids=lambda s: s.label)
@pytest.mark.parametrize("closed,boundary", [(True, "reflect"), (False, "reflect"),
                                             (False, "linear")])
def test_limit_points_of_the_interpolant_are_the_data(scheme, closed, boundary) -> None:
    q = _data(12, closed)
    fit = interpolate(scheme, q, closed=closed, boundary=boundary)
    back = limit_points(scheme, fit.control, closed=closed, boundary=boundary).points
    assert np.max(np.abs(back - q)) < 1e-12
    assert fit.residual_rms < 1e-13


def test_open_reflect_interpolant_is_the_limit_of_refine_for_a_primal_symmetric_scheme() -> None:
    q = _data(9, closed=False)
    fit = interpolate(CUBIC, q, closed=False, boundary="reflect")
    levels = 8
    fine = project_to_limit(CUBIC, subdiv.refine(CUBIC, fit.control, levels=levels,
                                                 closed=False), closed=False)
    params = make_plan(CUBIC.mask, 9, levels, closed=False, boundary="reflect").parameters()
    at_integers = [int(np.flatnonzero(np.isclose(params, j))[0]) for j in range(9)]
    assert np.max(np.abs(fine[at_integers] - q)) < 1e-12


@pytest.mark.parametrize("scheme", [SCHEMES[4], SCHEMES[5]], ids=lambda s: s.label)
def test_interpolatory_scheme_returns_the_data_after_checking_the_stencil(scheme) -> None:
    q = _data(10)
    fit = interpolate(scheme, q)
    assert fit.interpolatory and fit.method == "identity"
    assert np.array_equal(fit.control, q)
    assert np.array_equal(limit_points(scheme, fit.control).points, q)
    assert not interpolate(CUBIC, q).interpolatory


def _exact_limit(scheme, control, closed, boundary):
    st = limit_stencil(scheme, 0)
    n = len(control)
    out = []
    for j in range(n):
        acc = [sympy.Integer(0)] * len(control[0])
        for o, w in zip(st.offsets, st.weights, strict=True):
            k = j + o
            if closed:
                p = control[k % n]
            elif 0 <= k < n:
                p = control[k]
            else:  # ghost point, written out independently of subdiv.fit
                g, e, i = (-k, 0, 1) if k < 0 else (k - n + 1, n - 1, n - 2)
                p = ([2 * a - b for a, b in zip(control[e], control[e + g if k < 0 else e - g],
                                                strict=True)] if boundary == "reflect" else
                     [a - g * (b - a) for a, b in zip(control[e], control[i], strict=True)])
            acc = [a + w * sympy.Rational(v.numerator, v.denominator) for a, v in zip(acc, p,
                                                                                     strict=True)]
        out.append(acc)
    return out


@pytest.mark.parametrize("closed,boundary", [(True, "reflect"), (False, "reflect"),
                                             (False, "linear")])
@pytest.mark.parametrize("scheme", [SCHEMES[0], SCHEMES[2], SCHEMES[3]], ids=lambda s: s.label)
def test_exact_rational_interpolation(scheme, closed, boundary) -> None:
    rng = np.random.default_rng(3)
    data = [[Fraction(int(a), 7) for a in row] for row in rng.integers(-20, 20, size=(11, 2))]
    fit = interpolate(scheme, data, closed=closed, boundary=boundary)
    assert fit.exact and fit.method == "exact" and fit.residual_rms == 0.0
    assert all(isinstance(v, Fraction) for v in fit.control.ravel())
    back = _exact_limit(scheme, fit.control.tolist(), closed, boundary)
    assert back == [[sympy.Rational(v.numerator, v.denominator) for v in row] for row in data]
    floats = interpolate(scheme, np.array(data, dtype=float), closed=closed, boundary=boundary)
    assert np.max(np.abs(floats.control - fit.control.astype(float))) < 1e-12


@pytest.mark.parametrize("scheme", SCHEMES, ids=lambda s: s.label)
def test_polynomial_data_of_reproduced_degree_is_its_own_control_polygon(scheme) -> None:
    # The open ends' ghost rules extend straight lines exactly ("linear" mode), so on an
    # open polygon polynomial data up to degree min(d, 1) is reproduced exactly; for
    # interpolatory schemes, every degree.
    d = subdiv.reproduction_report(scheme).reproduction_degree
    assert d >= 1
    x = [Fraction(k) for k in range(10)]
    line = [[Fraction(3) * v - Fraction(1, 2), Fraction(-2, 3) * v + 5] for v in x]
    fit = interpolate(scheme, line, closed=False, boundary="linear")
    assert fit.exact and fit.control.tolist() == line
    if fit.interpolatory:
        cubic = [[v**3 - 2 * v, v**2] for v in x]
        assert interpolate(scheme, cubic, closed=False).control.tolist() == cubic


def test_limit_stencil_reproduces_polynomials_up_to_the_reproduction_degree() -> None:
    # what makes the bi-infinite interpolant of polynomial data the data itself
    for scheme in SCHEMES:
        d = subdiv.reproduction_report(scheme).reproduction_degree
        st = limit_stencil(scheme, 0)
        j = sympy.Symbol("j")
        for deg in range(d + 1):
            value = sum(w * (j + o) ** deg for o, w in zip(st.offsets, st.weights, strict=True))
            assert sympy.expand(value - j**deg) == 0, (scheme.label, deg)


def test_ill_conditioned_refusal_and_least_squares_fallback() -> None:
    n = 16  # even: the symbol's minimum 1/3 at z = -1 is an eigenvalue
    q = np.random.default_rng(5).standard_normal((n, 2))
    with pytest.raises(IllConditionedError) as err:
        interpolate(CUBIC, q, max_condition=2.5)
    assert err.value.condition == pytest.approx(3.0)
    assert "condition number 3" in str(err.value) and "lstsq" in str(err.value)
    fit = interpolate(CUBIC, q, method="lstsq", max_condition=2.5)
    # eigenvalues 2/3 + cos(2 pi k / 16) / 3 below 1/2.5: k = 8, and k = 7, 9
    assert fit.method == "lstsq" and fit.dropped_modes == 3
    circ = np.zeros((n, n))
    for o, w in [(-1, 1 / 6), (0, 2 / 3), (1, 1 / 6)]:
        circ[np.arange(n), (np.arange(n) + o) % n] += w
    ref = np.linalg.pinv(circ, rcond=1 / 2.5) @ q
    assert np.max(np.abs(fit.control - ref)) < 1e-12
    resid = circ @ ref - q
    assert fit.residual_rms == pytest.approx(np.sqrt(np.mean(np.sum(resid**2, axis=1))))
    assert fit.residual_rms > 0.1


def test_large_closed_system_matches_a_sparse_solve() -> None:
    q = np.random.default_rng(0).standard_normal((20001, 2))
    fit = interpolate(CUBIC, q)
    back = limit_points(CUBIC, fit.control).points
    assert np.max(np.abs(back - q)) < 1e-11


def test_bad_input() -> None:
    with pytest.raises(TooFewPointsError, match="at least 3"):
        interpolate(CUBIC, [[0.0, 0.0], [1.0, 0.0]])
    with pytest.raises(TooFewPointsError):
        interpolate(subdiv.scheme("b-spline", degree=7), _data(3, False), closed=False)
    bad = _data(8)
    bad[3, 1] = np.nan
    with pytest.raises(FitDataError, match="row 3"):
        interpolate(CUBIC, bad)
    with pytest.raises(FitDataError, match=r"data\[:, None\]"):
        interpolate(CUBIC, [1.0, 2.0, 3.0, 4.0])
    with pytest.raises(FitError, match="method"):
        interpolate(CUBIC, _data(8), method="magic")
    with pytest.raises(FitError, match="boundary"):
        interpolate(CUBIC, _data(8), closed=False, boundary="interior")
    with pytest.raises(FitDataError, match="exact"):
        interpolate(CUBIC, [["a", 1], [2, 3], [4, 5]], exact=True)
    assert issubclass(FitError, subdiv.SubdivError)


def test_result_objects() -> None:
    fit = interpolate(CUBIC, _data(8))
    text = repr(fit)
    assert "\n" not in text and "residual_rms=" in text and "condition=3" in text
    assert "limit stencil" in str(fit) and "min |symbol|" in str(fit)
    d = fit.to_dict()
    assert d["method"] == "fft" and len(d["control"]) == 8 and d["stencil"]["weights"] == [
        "1/6", "2/3", "1/6"]
    with pytest.raises(AttributeError):
        fit.method = "x"  # type: ignore[misc]


RECURSIVE_SCHEMES = [
    subdiv.scheme("b-spline", degree=3),
    subdiv.scheme("b-spline", degree=7),
    subdiv.scheme("chaikin"),
    subdiv.scheme("wang-li-2018", t="1/4"),   # asymmetric stencil, roots far from 1
    subdiv.scheme("wang-li-2018", t="3/2"),   # complex roots, every offset negative
    subdiv.scheme("cao-tan-2013", v="2"),     # complex roots
]


@pytest.mark.parametrize("scheme", RECURSIVE_SCHEMES, ids=lambda s: s.label)
def test_recursive_filter_solve_equals_a_dense_fft_solve(scheme) -> None:
    n = 5003  # above RECURSIVE_MIN_POINTS, odd, prime
    q = np.random.default_rng(11).standard_normal((n, 2))
    fit = interpolate(scheme, q)
    assert fit.method == "recursive"
    st = limit_stencil(scheme, 0)
    column = np.zeros(n)
    for o, w in zip(st.offsets, st.weights, strict=True):
        column[(-o) % n] += float(w)  # first column of the circulant matrix
    eig = np.fft.fft(column)
    ref = np.real(np.fft.ifft(np.fft.fft(q, axis=0) / eig[:, None], axis=0))
    assert np.max(np.abs(fit.control - ref)) < 1e-11
    assert fit.condition == pytest.approx(np.abs(eig).max() / np.abs(eig).min(), rel=1e-12)


@pytest.mark.parametrize("scheme", RECURSIVE_SCHEMES, ids=lambda s: s.label)
def test_condition_number_above_the_full_spectrum_limit(scheme) -> None:
    from subdiv.fit.interpolate import (
        FULL_SPECTRUM_MAX,
        _circulant_eigenvalues,
        _extreme_eigenvalues,
    )

    st = limit_stencil(scheme, 0)
    for n in (FULL_SPECTRUM_MAX + 1, 200_003):
        mag = np.abs(_circulant_eigenvalues(st.offsets, st.weights, n))
        low, high = _extreme_eigenvalues(st.offsets, st.weights, n)
        assert low == pytest.approx(mag.min(), rel=1e-12)
        assert high == pytest.approx(mag.max(), rel=1e-12)


def test_large_ill_conditioned_closed_system_is_refused_too() -> None:
    with pytest.raises(IllConditionedError):
        interpolate(CUBIC, np.random.default_rng(0).standard_normal((5000, 2)),
                    max_condition=2.5)


def test_open_refusal_and_least_squares_fallback() -> None:
    q = np.random.default_rng(8).standard_normal((30, 2))
    with pytest.raises(IllConditionedError) as err:
        interpolate(CUBIC, q, closed=False, max_condition=2.0)
    assert err.value.condition == pytest.approx(3.5, rel=0.05)
    fit = interpolate(CUBIC, q, closed=False, method="lstsq", max_condition=2.0)
    assert fit.method == "lstsq"
    exact = interpolate(CUBIC, q, closed=False)  # full rank: least squares = the solution
    assert np.max(np.abs(fit.control - exact.control)) < 1e-8


def test_float_scheme_interpolates_in_floats_and_refuses_exact() -> None:
    scheme = subdiv.scheme("wang-li-2018").bind(t=0.5)
    q = _data(20)
    fit = interpolate(scheme, q)
    assert not fit.exact and fit.residual_rms < 1e-14
    ref = interpolate(subdiv.scheme("wang-li-2018", t="1/2"), q)
    assert np.max(np.abs(fit.control - ref.control)) < 1e-12
    with pytest.raises(FitError, match="rational coefficients"):
        interpolate(scheme, q, exact=True)


def test_sympy_rationals_select_exact_arithmetic() -> None:
    half, third = sympy.Rational(1, 2), sympy.Rational(1, 3)
    data = [[half, 0], [1, third], [0, 1], [third, half]]
    fit = interpolate(CUBIC, data)
    assert fit.exact and all(isinstance(v, Fraction) for v in fit.control.ravel())
    back = _exact_limit(CUBIC, fit.control.tolist(), True, "reflect")
    assert back == [[sympy.Rational(v) for v in row] for row in data]
