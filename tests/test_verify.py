"""The independent certificate checker (subdiv.checker): textbook matrix sets written by
hand, certificates the analysis makes, and mutations of them that must be refused."""

from __future__ import annotations

import copy
import json
from fractions import Fraction
from pathlib import Path
from typing import Any

import pytest

from subdiv.checker import CertificateError, verify

HEAD = {"format": "subdiv-certificate", "version": 1}


def jsr_cert(matrices: list[Any], product: list[int], rho: list[str], scale: str,
             vertices: list[list[str]], images: list[list[list[list[Any]]]],
             bounds: list[str], basis: list[int] | None = None) -> dict[str, Any]:
    return {**HEAD, "claim": "joint-spectral-radius", "matrices": matrices,
            "product": product, "product_spectral_radius": rho,
            "polytope": {"scale": scale, "vertices": vertices,
                         "basis": basis if basis is not None else list(range(len(vertices))),
                         "images": images},
            "jsr_bounds": bounds}


# --- hand-made certificates of textbook matrix sets -------------------------------------

def commuting() -> dict[str, Any]:
    # diag(1/2, 1/3) and diag(1/3, 1/2) commute: rho = 1/2, the unit square is invariant
    return jsr_cert([[["1/2", "0"], ["0", "1/3"]], [["1/3", "0"], ["0", "1/2"]]], [0],
                    ["1/2", "1/2"], "1/2", [["1", "0"], ["0", "1"]],
                    [[[[0, "1/2"]], [[1, "1/3"]]], [[[0, "1/3"]], [[1, "1/2"]]]],
                    ["1/2", "1/2"])


def nilpotent_pair() -> dict[str, Any]:
    # E12 and E21 are nilpotent, their product E12 E21 = diag(1, 0) is not: rho = 1
    return jsr_cert([[["0", "1"], ["0", "0"]], [["0", "0"], ["1", "0"]]], [0, 1],
                    ["1", "1"], "1", [["1", "0"], ["0", "1"]],
                    [[[], [[0, "1"]]], [[[1, "1"]], []]], ["1", "1"])


def nilpotent() -> dict[str, Any]:
    # one nilpotent matrix: rho = 0, shown <= 1/1000 by a thin box (e1, e2/1000)
    return jsr_cert([[["0", "1"], ["0", "0"]]], [0], ["0", "0"], "1/1000",
                    [["1", "0"], ["0", "1/1000"]], [[[], [[0, "1/1000"]]]], ["0", "1/1000"])


def rotation() -> dict[str, Any]:
    # the quarter turn: eigenvalues +-i (|z|^2 = 1 exactly), the square is invariant
    return jsr_cert([[["0", "-1"], ["1", "0"]]], [0], ["1", "1"], "1",
                    [["1", "0"], ["0", "1"]], [[[[1, "1"]], [[0, "-1"]]]], ["1", "1"])


def pythagorean_rotation() -> dict[str, Any]:
    # rotation by the angle with cos = 3/5 (not a rational multiple of pi): no polytope
    # is invariant with scale 1; the square gives rho <= 7/5, and |z| = 1 gives rho >= 1
    return jsr_cert([[["3/5", "-4/5"], ["4/5", "3/5"]]], [0], ["1", "1"], "7/5",
                    [["1", "0"], ["0", "1"]], [[[[0, "3/5"], [1, "4/5"]],
                                                [[0, "-4/5"], [1, "3/5"]]]], ["1", "7/5"])


TEXTBOOK = [commuting, nilpotent_pair, nilpotent, rotation, pythagorean_rotation]


@pytest.mark.parametrize("make", TEXTBOOK, ids=lambda f: f.__name__)
def test_hand_made_textbook_certificates_verify(make: Any) -> None:
    verdict = verify(make())
    assert verdict.ok, verdict


def test_the_golden_ratio_pair_is_certified_to_its_irrational_radius() -> None:
    from subdiv.analysis.certificates import jsr_certificate

    found = jsr_certificate([[[1, 1], [0, 1]], [[1, 0], [1, 1]]])
    assert found.ok
    cert = found.certificate
    lo, hi = (Fraction(x) for x in cert["jsr_bounds"])
    golden = (1 + 5 ** 0.5) / 2
    assert lo < golden < hi and hi - lo < 1e-9
    assert sorted(cert["product"]) == [0, 1]
    bad = copy.deepcopy(cert)
    bad["jsr_bounds"][1] = str(Fraction(cert["polytope"]["scale"]) * Fraction(999, 1000))
    assert verify(bad).step == "jsr bounds"
    wrong = copy.deepcopy(cert)
    wrong["product"] = [0]  # rho(A) = 1 is not in the interval around phi^2
    assert verify(wrong).step == "product"


@pytest.mark.parametrize("make,change,step", [
    (commuting, lambda c: c["jsr_bounds"].__setitem__(1, "49/100"), "jsr bounds"),
    (commuting, lambda c: c["jsr_bounds"].__setitem__(0, "51/100"), "jsr bounds"),
    (commuting, lambda c: c["polytope"].__setitem__("scale", "49/100"), "polytope"),
    (commuting, lambda c: c["product_spectral_radius"].reverse() or
     c["product_spectral_radius"].__setitem__(0, "1"), "product"),
    (nilpotent_pair, lambda c: c.__setitem__("product", [0]), "product"),
    (nilpotent_pair, lambda c: c["polytope"]["images"][0].__setitem__(1, [[0, "2"]]),
     "polytope"),
    (rotation, lambda c: c["polytope"]["vertices"].pop(), "polytope"),
    (rotation, lambda c: c["matrices"][0][0].__setitem__(0, "1/100"), "polytope"),
    (pythagorean_rotation, lambda c: c["polytope"].__setitem__("scale", "139/100"),
     "polytope"),
    (nilpotent, lambda c: c["polytope"].__setitem__("basis", [0, 0]), "polytope"),
])
def test_textbook_mutations_are_refused(make: Any, change: Any, step: str) -> None:
    cert = make()
    change(cert)
    verdict = verify(cert)
    assert not verdict.ok and verdict.step == step, verdict


def test_swapped_interval_ends_are_refused() -> None:
    cert = commuting()
    cert["product_spectral_radius"] = ["1/2", "1/3"]
    assert verify(cert).step == "product"
    cert = commuting()
    cert["jsr_bounds"] = ["1/2", "1/3"]
    assert verify(cert).step == "jsr bounds"


# --- certificates of schemes -------------------------------------------------------------

@pytest.fixture(scope="module")
def four_point() -> dict[str, Any]:
    from subdiv.analysis.certificates import hoelder_certificate
    from subdiv.core.catalog import scheme

    found = hoelder_certificate(scheme("four-point", w="1/16").mask)
    assert found.ok
    return found.certificate


@pytest.fixture(scope="module")
def rounded() -> dict[str, Any]:
    """A certificate whose leading eigenvalue is irrational (rounded mode, intervals)."""
    from subdiv.analysis.certificates import hoelder_certificate
    from subdiv.core.catalog import scheme

    found = hoelder_certificate(scheme("four-point", w="1/10").mask)
    assert found.ok and found.certificate["alpha_exact"] is None
    lo, hi = found.certificate["product_spectral_radius"]
    assert Fraction(lo) < Fraction(hi)
    return found.certificate


def test_the_four_point_scheme_has_alpha_two_exactly(four_point: dict[str, Any]) -> None:
    assert four_point["alpha_bounds"] == [2.0, 2.0] and four_point["alpha_exact"] == "2"
    assert verify(four_point).ok


def _mutations() -> list[tuple[str, Any, str | dict[str, str]]]:
    def coefficient(c: dict[str, Any]) -> None:
        c["mask"]["coefficients"][0] = "-1/17"

    def coefficient_keeping_sums(c: dict[str, Any]) -> None:
        # w = 1/16 -> 1/15 keeps every sub-mask sum 1 but changes the difference mask
        c["mask"]["coefficients"] = ["-1/15", "0", "17/30", "1", "17/30", "0", "-1/15"]

    def dropped_vertex(c: dict[str, Any]) -> None:
        c["polytope"]["vertices"].pop()
        for row in c["polytope"]["images"]:
            row.pop()

    def wrong_product(c: dict[str, Any]) -> None:
        c["product"] = [1, 1, 0] if c["product"] != [1, 1, 0] else [0, 1]

    def perturbed_upper(c: dict[str, Any]) -> None:
        c["alpha_bounds"][1] = c["alpha_bounds"][1] - 1e-6

    def perturbed_lower(c: dict[str, Any]) -> None:
        c["alpha_bounds"][0] = c["alpha_bounds"][0] + 1e-6

    def perturbed_coefficient(c: dict[str, Any]) -> None:
        images = c["polytope"]["images"]
        e, i = next((e, i) for e, row in enumerate(images) for i, x in enumerate(row) if x)
        j, value = images[e][i][0]
        images[e][i][0] = [j, str(Fraction(value) * Fraction(101, 100))]

    def swapped_interval(c: dict[str, Any]) -> None:
        c["product_spectral_radius"].reverse()

    def swapped_bounds(c: dict[str, Any]) -> None:
        c["alpha_bounds"].reverse()

    def smaller_scale(c: dict[str, Any]) -> None:
        c["polytope"]["scale"] = str(Fraction(c["polytope"]["scale"]) * Fraction(99, 100))

    def order(c: dict[str, Any]) -> None:
        c["difference_order"] -= 1

    return [("changed mask coefficient", coefficient, "mask"),
            # w = 1/16 has 4 sum rules, w = 1/15 two; w = 1/10 two as well
            ("changed mask, sums kept", coefficient_keeping_sums,
             {"four_point": "difference order", "rounded": "difference mask"}),
            ("dropped vertex", dropped_vertex, "polytope"),
            ("wrong product", wrong_product, "product"),
            ("perturbed upper bound", perturbed_upper, "alpha bounds"),
            ("perturbed lower bound", perturbed_lower, "alpha bounds"),
            ("perturbed coefficient", perturbed_coefficient, "polytope"),
            # an exact certificate's intervals are points: only the rounded one can swap
            ("swapped interval ends", swapped_interval, {"rounded": "product"}),
            ("swapped alpha bounds", swapped_bounds, {"rounded": "alpha bounds"}),
            ("smaller scale", smaller_scale, "polytope"),
            ("smaller difference order", order, "difference order")]


@pytest.mark.parametrize("which", ["four_point", "rounded"])
@pytest.mark.parametrize("name,change,step", _mutations(), ids=[m[0] for m in _mutations()])
def test_mutated_scheme_certificates_are_refused(request: Any, which: str, name: str,
                                                 change: Any, step: Any) -> None:
    if isinstance(step, dict):
        if which not in step:
            return  # the mutation changes nothing in this certificate (see _mutations)
        step = step[which]
    cert = copy.deepcopy(request.getfixturevalue(which))
    assert verify(cert).ok
    change(cert)
    verdict = verify(cert)
    assert not verdict.ok, f"{name}: {verdict}"
    assert verdict.step == step, f"{name}: {verdict}"


def test_a_wrong_exact_text_is_refused(four_point: dict[str, Any]) -> None:
    cert = copy.deepcopy(four_point)
    cert["alpha_exact"] = "2 - log2(1)"
    assert verify(cert).step == "alpha exact"


def test_an_exact_text_needs_an_exact_radius(rounded: dict[str, Any]) -> None:
    cert = copy.deepcopy(rounded)
    cert["alpha_exact"] = "1"
    assert verify(cert).step == "alpha exact"


def test_norm_criterion_and_sum_rules_certificates() -> None:
    from subdiv.analysis.certificates import norm_certificate, sum_rules_certificate
    from subdiv.core.catalog import scheme

    mask = scheme("four-point", w="1/16").mask
    found = norm_certificate(mask, 1, 2)
    assert found.ok and found.certificate["norm"] == "3/4"
    assert not norm_certificate(mask, 1, 1).ok  # ||(1/2 S_2)|| = 1 at L = 1: not < 1
    bad = copy.deepcopy(found.certificate)
    bad["class_sums"][0] = "1/8"
    assert verify(bad).step == "class sums"
    bad = copy.deepcopy(found.certificate)
    bad["lstep_mask"][0] = "0"
    assert verify(bad).step == "L-step mask"
    rules = sum_rules_certificate(mask)
    assert rules.ok and rules.certificate["sum_rules"] == 4
    bad = copy.deepcopy(rules.certificate)
    bad["sum_rules"] = 3
    assert not verify(bad).ok


# --- malformed ---------------------------------------------------------------------------

@pytest.mark.parametrize("cert", [
    [], {"format": "other"}, {**HEAD, "version": 2}, {**HEAD, "claim": "nonsense"},
    {**HEAD, "claim": "sum-rules"},
    {**HEAD, "claim": "sum-rules", "mask": {"arity": 2, "start": 0, "coefficients": [1, 1]},
     "sum_rules": 1, "quotient": ["1"]},  # numbers, not rationals as text
    {**HEAD, "claim": "sum-rules", "mask": {"arity": 2, "start": 0,
                                            "coefficients": ["1", "x"]},
     "sum_rules": 1, "quotient": ["1"]},
])
def test_malformed_certificates_raise(cert: Any) -> None:
    with pytest.raises(CertificateError):
        verify(cert)


def test_files_are_read_and_bad_files_are_malformed(tmp_path: Path,
                                                    four_point: dict[str, Any]) -> None:
    path = tmp_path / "c.json"
    path.write_text(json.dumps(four_point))
    assert verify(path).ok and verify(str(path)).ok
    path.write_text("{not json")
    with pytest.raises(CertificateError, match="not JSON"):
        verify(path)
    with pytest.raises(CertificateError, match="cannot read"):
        verify(tmp_path / "missing.json")
