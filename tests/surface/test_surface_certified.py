"""A surface's Hoelder exponent carries the same honest labels as a curve's (issue 22 item 3):
``certified`` only when the checker verified both directions, rigorous ``alpha_bounds``,
and a smoothness decided on the certified lower bound."""

from __future__ import annotations

import json
import re

import pytest

from subdiv import hoelder_regularity, scheme
from subdiv.surface import surface_regularity

NEGATIVE_ZERO = re.compile(r"(?<![\w.\-])-0(?:\.0*)?(?![\w.])")


def test_certified_surface_has_the_min_of_the_certified_bounds() -> None:
    s = scheme("wang-li-2018", t="-1")
    r = surface_regularity((s, "chaikin"))
    assert r.certified and r.limiting == "u"
    curve = hoelder_regularity(s)
    assert r.alpha_bounds == (min(curve.alpha_bounds[0], 2.0), min(curve.alpha_bounds[1], 2.0))
    data = r.to_dict()
    assert data["certified"] is True and data["alpha_bounds"] == list(r.alpha_bounds)
    assert data["u"]["certified"] and data["u"]["alpha_exact"] is None
    assert data["v"]["alpha_exact"] == "2"
    assert "(certified bounds)" in str(r).splitlines()[0]
    lo, hi = re.search(r"in \[([\d.]+), ([\d.]+)\]", str(r)).groups()
    assert float(lo) <= r.alpha_bounds[0] and float(hi) >= r.alpha_bounds[1]  # outward


def test_uncertified_direction_makes_the_surface_uncertified() -> None:
    """t = 2.35: no invariant polytope within the budget, so no certificate."""
    r = surface_regularity((scheme("wang-li-2018", t="2.35"), "chaikin"))
    assert not r.u.certified and not r.certified and r.alpha_bounds is None
    assert r.to_dict()["certified"] is False and r.to_dict()["alpha_bounds"] is None
    assert "not certified" in str(r).splitlines()[0]
    assert "certified" not in repr(r) and "estimated" in repr(r)


@pytest.mark.parametrize("arity", [2, 3, 5])
def test_smoothness_at_an_integer_alpha_is_one_less(arity: int) -> None:
    r = surface_regularity(scheme("b-spline", degree=3, arity=arity))
    assert r.exact and r.certified and r.alpha_bounds == (3.0, 3.0)
    assert r.smoothness == 2 and r.alpha == 3


def test_no_negative_zero_in_a_surface_report() -> None:
    r = surface_regularity(scheme("b-spline", degree=0))
    assert r.alpha == 0 and r.smoothness is None
    for out in (str(r), repr(r), r._repr_html_(), json.dumps(r.to_dict())):
        assert not NEGATIVE_ZERO.search(out), out
