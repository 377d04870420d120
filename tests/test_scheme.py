"""Tests of Scheme: constructors, binding, metadata, rules text round trip."""

from __future__ import annotations

import pytest
import sympy

from subdiv.core.errors import ParameterError, ParseError, SchemeError
from subdiv.core.scheme import Scheme


def test_from_mask_default_offset_centres() -> None:
    s = Scheme.from_mask("[-1, 0, 9, 16, 9, 0, -1]/16")
    assert s.mask.support == (-3, 3)
    assert s.is_interpolatory
    assert Scheme.from_mask("[1, 3, 3, 1]/4", offset=-2).mask.support == (-2, 1)


def test_from_rules_with_offset_shifts_by_whole_coarse_steps() -> None:
    base = Scheme.from_rules("P_{2i} = P_i, P_{2i+1} = 1/2 P_i + 1/2 P_{i+1}")
    moved = Scheme.from_rules("P_{2i} = P_i, P_{2i+1} = 1/2 P_i + 1/2 P_{i+1}", offset=1)
    assert moved.mask == base.mask.shift(-2)


def test_bind_returns_a_new_scheme_and_records_values() -> None:
    s = Scheme.from_mask("[-w, 0, 1/2+w, 1, 1/2+w, 0, -w]", params=["w"], name="dlg")
    bound = s.bind(w="1/16")
    assert s.parameters == ("w",) and bound.parameters == ()
    assert bound.label == "dlg(w=1/16)"
    assert bound.bound == (("w", sympy.Rational(1, 16)),)
    with pytest.raises(ParameterError, match="did you mean 'w'"):
        s.bind(ww=1)


def test_kind_depends_on_parameters() -> None:
    wl = Scheme.from_rules("P_{2i} = (1-t) P_i + t/2 P_{i-1} + t/2 P_{i+1},"
                           "P_{2i+1} = 1/2 P_i + 1/2 P_{i+1}", params=["t"])
    assert wl.is_interpolatory is None
    assert wl.bind(t=0).is_interpolatory is True
    assert wl.bind(t="1/4").kind == "approximating"


def test_rules_text_round_trips_through_the_parser() -> None:
    s = Scheme.from_mask("[-w, 0, 1/2+w, 1, 1/2+w, 0, -w]", params=["w"])
    again = Scheme.from_rules(s.rules_text(), params=["w"])
    assert again.mask == s.mask


def test_errors() -> None:
    with pytest.raises(SchemeError):
        Scheme(mask="[1, 1]")  # type: ignore[arg-type]
    with pytest.raises(ParseError):
        Scheme.from_mask("[1, x]")


def test_rules_text_never_prints_plus_minus() -> None:
    # issue 10 item 5: "+ -w P_{i+2}" became "- w P_{i+2}"
    from subdiv.core.catalog import entries

    for e in entries():
        text = e.make().rules_text()
        assert "+ -" not in text, e.name
    four = Scheme.from_rules(
        "P_{2i} = P_i, P_{2i+1} = -w P_{i-1} + (1/2 + w) P_i + (1/2 + w) P_{i+1} - w P_{i+2}",
        params=["w"])
    assert four.rules_text().splitlines()[1] == (
        "P_{2i+1} = -w P_{i-1} + (w + 1/2) P_{i} + (w + 1/2) P_{i+1} - w P_{i+2}")
    six = Scheme.from_mask("[w, 0, -1/16 - 3*w, 0, 9/16 + 2*w, 1, 9/16 + 2*w, 0, "
                           "-1/16 - 3*w, 0, w]", params=["w"])
    assert "- (3*w + 1/16) P_{i-1}" in six.rules_text()
    # the printed rules parse back to the same scheme
    assert Scheme.from_rules(four.rules_text().replace("\n", ", "), params=["w"]).mask == \
        four.mask


def test_float_parameters_print_as_python_prints_them() -> None:
    from subdiv.core.catalog import scheme

    bound = scheme("wang-li-2018").bind(t=0.5)
    assert bound.label == "wang-li-2018(t=0.5)"
    assert "-0.015625 P_{i-2}" in bound.rules_text()
    assert "0000" not in str(bound)
