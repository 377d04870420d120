"""Limit surface at the control points: exact rationals against hand-computed tensor
stencils, floats against deep refinement and against the curve limit_points applied along
each axis; the surface Hoelder exponent is the smaller of the directions'."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

import subdiv
from subdiv.analysis.limit import LimitError
from subdiv.core.errors import InvalidArgumentError
from subdiv.surface import NetError, limit_surface, refine, surface_regularity


def test_cubic_bspline_tensor_stencil_exact() -> None:
    rng = np.random.default_rng(0)
    net = rng.integers(-9, 10, size=(5, 6, 3))
    lim = limit_surface("b-spline", net)  # closed both ways
    assert lim.exact
    w = {-1: Fraction(1, 6), 0: Fraction(2, 3), 1: Fraction(1, 6)}
    dw = {-1: Fraction(-1, 2), 1: Fraction(1, 2)}
    for i, j in [(0, 0), (2, 3), (4, 5)]:
        pos = sum(w[a] * w[b] * net[(i + a) % 5, (j + b) % 6] for a in w for b in w)
        tu = sum(dw[a] * w[b] * net[(i + a) % 5, (j + b) % 6] for a in dw for b in w)
        tv = sum(w[a] * dw[b] * net[(i + a) % 5, (j + b) % 6] for a in w for b in dw)
        assert list(lim.points[i, j]) == list(pos)
        assert list(lim.tangent_u[i, j]) == list(tu)
        assert list(lim.tangent_v[i, j]) == list(tv)
        assert list(lim.normals[i, j]) == [tu[1] * tv[2] - tu[2] * tv[1],
                                           tu[2] * tv[0] - tu[0] * tv[2],
                                           tu[0] * tv[1] - tu[1] * tv[0]]
    assert all(isinstance(x, Fraction) for x in lim.points.ravel())
    as_json = lim.to_dict()
    assert as_json["exact"] is True and isinstance(as_json["points"][0][0][0], str)
    assert "\n" not in repr(lim) and "exact rationals" in str(lim)


def test_fraction_net_and_float_net() -> None:
    net = np.empty((4, 4, 3), dtype=object)
    for idx in np.ndindex(net.shape):
        net[idx] = Fraction(sum(idx) + 1, 3)
    exact = limit_surface("b-spline", net)
    floats = limit_surface("b-spline", net.astype(float))
    assert exact.exact and not floats.exact
    np.testing.assert_allclose(floats.points, exact.points.astype(float), atol=1e-14)
    with pytest.raises(InvalidArgumentError, match="float"):
        limit_surface("b-spline", net.astype(float), exact=True)


@pytest.mark.parametrize("name", ["b-spline", "four-point-1/16", "wang-li-1/2"])
def test_limit_points_match_deep_refinement(name: str) -> None:
    schemes = {"b-spline": subdiv.scheme("b-spline"),
               "four-point-1/16": subdiv.scheme("four-point", w="1/16"),
               "wang-li-1/2": subdiv.scheme("wang-li-2018", t="1/2")}
    s = schemes[name]
    net = np.random.default_rng(1).normal(size=(5, 6, 3))
    lim = limit_surface(s, net)
    k = 7
    fine = refine(s, net, levels=k)  # primal schemes: control point (i, j) -> (i 2^k, j 2^k)
    np.testing.assert_allclose(fine[:: 2**k, :: 2**k], lim.points, atol=1e-3)
    h = 2.0**-k  # central differences of the fine net approximate the tangents
    du = (np.roll(fine, -1, axis=0) - np.roll(fine, 1, axis=0)) / (2 * h)
    dv = (np.roll(fine, -1, axis=1) - np.roll(fine, 1, axis=1)) / (2 * h)
    np.testing.assert_allclose(du[:: 2**k, :: 2**k], lim.tangent_u, atol=2e-2)
    np.testing.assert_allclose(dv[:: 2**k, :: 2**k], lim.tangent_v, atol=2e-2)


@pytest.mark.parametrize("closed", [(True, False), (False, False), (False, True)])
@pytest.mark.parametrize("boundary", ["reflect", "linear"])
def test_open_directions_equal_curve_limit_points_along_each_axis(closed, boundary) -> None:
    su = subdiv.scheme("four-point", w="1/16")
    sv = subdiv.scheme("wang-li-2018", t="1")
    net = np.random.default_rng(2).normal(size=(6, 7, 3))
    m, n, d = net.shape
    # the curve code (subdiv.limit_points) along u on columns-as-coordinates, then along v
    cols = subdiv.limit_points(su, net.reshape(m, n * d), closed[0], boundary)
    pos = np.stack([subdiv.limit_points(sv, row.reshape(n, d), closed[1], boundary).points
                    for row in cols.points])
    tu = np.stack([subdiv.limit_points(sv, row.reshape(n, d), closed[1], boundary).points
                   for row in cols.tangents])
    lim = limit_surface((su, sv), net, closed, boundary)
    np.testing.assert_allclose(lim.points, pos, atol=1e-12)
    np.testing.assert_allclose(lim.tangent_u, tu, atol=1e-12)
    np.testing.assert_allclose(lim.unit_normals(),
                               np.cross(lim.tangent_u, lim.tangent_v)
                               / np.linalg.norm(np.cross(lim.tangent_u, lim.tangent_v),
                                                axis=-1, keepdims=True), atol=1e-12)


def test_interior_boundary_covers_only_points_whose_stencils_fit() -> None:
    net = np.arange(6 * 7 * 3).reshape(6, 7, 3)
    lim = limit_surface("b-spline", net, closed=False, boundary="interior")
    assert lim.offset == (1, 1) and lim.points.shape == (4, 5, 3)
    # a linear net is reproduced by the cubic B-spline's position stencil
    assert (lim.points == net[1:5, 1:6]).all()
    with pytest.raises(NetError, match="interior"):
        limit_surface("b-spline", net[:2], closed=False, boundary="interior")


def test_tangents_missing_when_a_direction_is_not_c1() -> None:
    fractal = subdiv.scheme("wang-li-2018", t="-1")  # alpha 0.72: continuous, not C^1
    net = np.random.default_rng(3).normal(size=(5, 5, 3))
    lim = limit_surface((fractal, "b-spline"), net)
    assert lim.tangent_u is None and lim.tangent_v is not None and lim.normals is None
    with pytest.raises(LimitError, match="continuous"):
        limit_surface(subdiv.Mask([1, 1, 1]), net)


def test_surface_regularity_is_the_minimum_of_the_directions() -> None:
    wl = {t: subdiv.scheme("wang-li-2018", t=t) for t in ("-1", "0", "1/2")}
    alphas = {t: subdiv.hoelder_regularity(s).alpha for t, s in wl.items()}
    r = surface_regularity((wl["1/2"], wl["-1"]))
    assert r.alpha == min(alphas["1/2"], alphas["-1"]) == alphas["-1"]
    # alpha(-1) is certified to 1e-8 but has no closed form: not exact (issue 22)
    assert r.limiting == "v" and r.smoothness == 0 and not r.exact
    same = surface_regularity(wl["0"])
    assert same.alpha == alphas["0"] == 2.0 and same.smoothness == 1 and same.limiting == "both"
    assert surface_regularity(("chaikin", wl["1/2"])).to_dict()["limiting"] == "u"
    assert "\n" not in repr(r) and "alpha" in str(r)
    none = surface_regularity((subdiv.Mask([1, 1, 1]), "chaikin"))
    assert none.alpha is None and none.smoothness is None


def test_the_wang_li_table_of_docs_surface_md() -> None:
    table = {"0": (2.0, 1), "1/2": (4.0, 3), "1": (4.0, 3), "-1": (0.7208, 0)}
    for t, (alpha, smooth) in table.items():
        r = surface_regularity(subdiv.scheme("wang-li-2018", t=t))
        assert r.exact == (t != "-1") and round(r.alpha, 4) == alpha, t  # -1: no closed form
        assert r.smoothness == smooth, t
    mixed = surface_regularity((subdiv.scheme("wang-li-2018", t="1/2"), "chaikin"))
    assert (mixed.alpha, mixed.exact, mixed.smoothness, mixed.limiting) == (2.0, True, 1, "v")
