"""Limit stencils and the basic limit function against scipy's B-splines."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import BSpline

from subdiv.analysis.limit import (
    LimitError,
    basic_limit_function,
    limit_points,
    limit_stencil,
    project_to_limit,
)
from subdiv.core.catalog import scheme
from subdiv.refinement.refine import refine


def _bspline_curve(points: np.ndarray, degree: int) -> BSpline:
    """Closed uniform B-spline F(s) = sum_j P_j N(s - j), N the centred cardinal B-spline."""
    n = len(points)
    idx = np.arange(-degree - 1, n + degree + 1)
    knots = np.arange(idx[0], idx[-1] + degree + 2) - (degree + 1) / 2
    return BSpline(knots, points[idx % n], degree)


@pytest.mark.parametrize("degree", [2, 3, 4, 5])
def test_limit_points_match_scipy_bspline(degree: int) -> None:
    rng = np.random.default_rng(degree)
    pts = rng.normal(size=(9, 2))
    s = scheme("b-spline", degree=degree)
    res = limit_points(s, pts, closed=True)
    curve = _bspline_curve(pts, degree)
    js = np.arange(len(pts), dtype=float)
    assert np.allclose(res.points, curve(js), atol=1e-12)
    assert np.allclose(res.tangents, curve.derivative()(js), atol=1e-12)
    if degree >= 3:
        assert np.allclose(res.second, curve.derivative(2)(js), atol=1e-11)


def test_chaikin_and_stencils() -> None:
    st = limit_stencil(scheme("chaikin"), 0)
    assert [str(w) for w in st.weights] == ["1/8", "3/4", "1/8"]
    with pytest.raises(LimitError):
        limit_stencil(scheme("chaikin"), 2)  # alpha = 2: not C^2


def test_four_point_tangent_stencil_and_no_curvature() -> None:
    s = scheme("four-point", w="1/16")
    assert [str(w) for w in limit_stencil(s, 0).weights] == ["1"]
    res = limit_points(s, np.random.default_rng(1).normal(size=(8, 2)))
    assert res.tangents is not None and res.curvature is None


def test_projection_of_refined_points_matches_deeper_refinement() -> None:
    s = scheme("b-spline", degree=3)
    pts = np.random.default_rng(2).normal(size=(7, 3))
    r3 = refine(s, pts, levels=3)
    proj = project_to_limit(s, r3, levels=3, closed=True)
    deep = refine(s, pts, levels=9)
    assert np.allclose(proj, deep[:: 2**6], atol=1e-4)
    # limit points are fixed by projection at every level
    assert np.allclose(project_to_limit(s, pts), limit_points(s, pts).points)


def test_projection_open_polygon_shapes() -> None:
    s = scheme("four-point", w="1/16")
    pts = np.random.default_rng(3).normal(size=(6, 2))
    for boundary in ("reflect", "linear", "interior"):
        out = project_to_limit(s, refine(s, pts, 2, closed=False, boundary=boundary),
                               levels=2, closed=False, boundary=boundary)
        assert out.shape[1] == 2
    with pytest.raises(LimitError):
        project_to_limit(s, pts, boundary="mirror")


def test_basic_limit_function_matches_bspline_basis() -> None:
    x, y = basic_limit_function(scheme("b-spline", degree=3), level=3)
    basis = BSpline.basis_element(np.arange(-2.0, 3.0), extrapolate=False)
    want = np.nan_to_num(basis(x))
    assert np.allclose(y, want, atol=1e-14)
    x1, y1 = basic_limit_function(scheme("b-spline", degree=3), level=3, derivative=1)
    assert np.allclose(y1, np.nan_to_num(basis.derivative()(x1)), atol=1e-12)


def test_dubuc_basic_function_interpolates() -> None:
    x, y = basic_limit_function(scheme("four-point", w="1/16"), level=2)
    ints = np.isclose(x, np.round(x))
    assert np.allclose(y[ints], (np.round(x[ints]) == 0).astype(float))


def test_no_continuous_limit_raises_limit_error() -> None:
    with pytest.raises(LimitError):
        limit_points(scheme("four-point", w="1/2"), np.eye(5, 2))


def test_ternary_stencil_partition_of_unity() -> None:
    st = limit_stencil(scheme("b-spline", degree=3, arity=3), 0)
    assert sum(st.weights) == 1


def test_cli_limit_command(tmp_path) -> None:
    from click.testing import CliRunner

    from subdiv.cli.main import main

    src = tmp_path / "square.csv"
    src.write_text("0,0\n1,0\n1,1\n0,1\n0,0\n")  # closed: the last point repeats the first
    res = CliRunner().invoke(main, ["limit", "b-spline", "-i", str(src), "--json"])
    assert res.exit_code == 0, res.output
    import json

    data = json.loads(res.output)
    assert np.allclose(data["points"][0], [1 / 6, 1 / 6])
    out = tmp_path / "lim.csv"
    res = CliRunner().invoke(main, ["limit", "chaikin", "-i", str(src), "-o", str(out)])
    assert res.exit_code == 0 and out.exists()
    bad = CliRunner().invoke(main, ["limit", "four-point", "-p", "w=1/2", "-i", str(src)])
    assert bad.exit_code == 2 and "error:" in bad.output


# tangents the stencil cannot reach are NaN, listed, never copied control points ---------

def test_interior_ends_are_nan_and_listed_not_copied() -> None:
    four = scheme("four-point", w="1/16")
    zig = np.loadtxt(__import__("subdiv").data_path("zigzag.csv"), delimiter=",",
                     skiprows=1)
    res = limit_points(four, zig, closed=False, boundary="interior")
    # the tangent stencil has offsets -2..2: the two points at each end are out of reach
    assert res.undetermined == {"tangents": (0, 1, len(zig) - 2, len(zig) - 1)}
    ends = list(res.undetermined["tangents"])
    assert np.all(np.isnan(res.tangents[ends]))
    assert not np.any(np.isclose(res.tangents[ends], zig[ends]))
    # where the stencil reaches, the value does not depend on the end treatment
    inner = [i for i in range(len(zig)) if i not in ends]
    reflect = limit_points(four, zig, closed=False, boundary="reflect")
    assert np.allclose(res.tangents[inner], reflect.tangents[inner])
    assert not reflect.undetermined and reflect.note() is None
    # the four-point scheme interpolates: every position is determined
    assert np.allclose(res.points, zig)
    assert "tangents undetermined (NaN) at control points 0, 1" in res.note()
    assert res.to_dict()["tangents"][0] == [None, None]


def test_interior_positions_out_of_reach_are_nan() -> None:
    pts = np.random.default_rng(5).normal(size=(6, 2))
    res = limit_points("chaikin", pts, closed=False, boundary="interior")
    assert set(res.undetermined) == {"points", "tangents"}
    for i in res.undetermined["points"]:
        assert np.all(np.isnan(res.points[i]))


def test_derivatives_beyond_the_hoelder_bound_are_refused_unless_forced() -> None:
    from subdiv.analysis.limit import check_smoothness

    four = scheme("four-point", w="1/16")  # alpha = 2: C^1, not C^2
    assert check_smoothness(four, 1) is None
    with pytest.raises(LimitError, match="alpha = 2"):
        check_smoothness(four, 2)
    assert check_smoothness(four, 2, force=True) == "not proven C^2 (alpha = 2)"
    with pytest.raises(LimitError, match="C\\^2"):
        basic_limit_function(four, level=3, derivative=2)
    with pytest.raises(LimitError, match="does not exist"):  # forced, but there is none
        basic_limit_function(four, level=3, derivative=2, force=True)
    # the quadratic B-spline (alpha = 2): phi'' is the step function 1, -2, 1 (right-sided)
    quad = scheme("b-spline", degree=2)
    with pytest.raises(LimitError):
        basic_limit_function(quad, level=2, derivative=2)
    x, y = basic_limit_function(quad, level=2, derivative=2, force=True)
    assert np.array_equal(y, np.select([x < -0.5, x < 0.5], [1.0, -2.0], 1.0))


def test_one_basic_limit_function() -> None:
    import subdiv
    import subdiv.plotting

    assert subdiv.basic_limit_function is basic_limit_function
    assert not hasattr(subdiv.plotting, "basic_limit_function")
