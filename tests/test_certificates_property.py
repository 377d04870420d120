"""Property tests (hypothesis) of the certificates: for random rational masks near the
B-splines (so mostly convergent), every certificate subdiv makes is verified by the
independent checker, and random changes of the mask or of a claimed number are refused."""

from __future__ import annotations

import copy
from fractions import Fraction
from typing import Any

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from subdiv.analysis.certificates import (
    hoelder_certificate,
    norm_certificate,
    reproduction_certificate,
    sum_rules_certificate,
)
from subdiv.checker import verify
from subdiv.core.mask import Mask

SETTINGS = settings(max_examples=20, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])


def _times(p: list[Fraction], q: list[Fraction]) -> list[Fraction]:
    out = [Fraction(0)] * (len(p) + len(q) - 1)
    for i, a in enumerate(p):
        for j, b in enumerate(q):
            out[i + j] += a * b
    return out


@st.composite
def masks(draw: Any) -> Mask:
    """``a(z) = 2 ((1+z)/2)^N q(z)`` with ``q(1) = 1``: N sum rules, q a small random
    perturbation of 1 (denominators up to 64)."""
    n = draw(st.integers(2, 4))
    length = draw(st.integers(1, 3))
    bumps = [Fraction(draw(st.integers(-6, 6)), 64) for _ in range(length)]
    q = [Fraction(1) + bumps[0], *bumps[1:]]
    total = sum(q)
    q = [c / total for c in q]
    a = [Fraction(2)]
    for _ in range(n):
        a = _times(a, [Fraction(1, 2), Fraction(1, 2)])
    a = _times(a, q)
    return Mask([str(c) for c in a], start=-(len(a) // 2), arity=2)


def _mutated_mask(cert: dict[str, Any], i: int, d: Fraction) -> dict[str, Any]:
    """A coefficient moved by d and another of the same residue by -d: the sub-mask sums
    stay 1, so only a check of the claim itself can notice."""
    c = copy.deepcopy(cert)
    coeffs = c["mask"]["coefficients"]
    i %= len(coeffs)
    j = i + 2 if i + 2 < len(coeffs) else i - 2
    if j < 0:
        coeffs.append("0")
        coeffs.append("0")
        j = i + 2
    coeffs[i] = str(Fraction(coeffs[i]) + d)
    coeffs[j] = str(Fraction(coeffs[j]) - d)
    return c


@SETTINGS
@given(masks(), st.integers(0, 20), st.integers(1, 8))
def test_symbol_certificates_of_random_masks_verify_and_mutations_are_refused(
        mask: Mask, where: int, size: int) -> None:
    for found in (sum_rules_certificate(mask), reproduction_certificate(mask)):
        assert found.ok, found.reason
        assert not verify(_mutated_mask(found.certificate, where, Fraction(size, 7))).ok


@SETTINGS
@given(masks(), st.integers(0, 20), st.integers(1, 8))
def test_norm_certificates_of_random_masks_verify_and_mutations_are_refused(
        mask: Mask, where: int, size: int) -> None:
    found = norm_certificate(mask, 0, 3)
    if found.certificate is None:  # the norm is not < 1 at L = 3: refuted, never claimed
        assert found.verdict is not None and not found.verdict.ok
        return
    assert verify(found.certificate).ok
    assert not verify(_mutated_mask(found.certificate, where, Fraction(size, 7))).ok
    wrong = copy.deepcopy(found.certificate)
    wrong["norm"] = str(Fraction(wrong["norm"]) / 2)
    assert verify(wrong).ok  # the norm field is not read: the class sums are the claim
    wrong["class_sums"][0] = str(Fraction(wrong["class_sums"][0]) + Fraction(1, 3))
    assert not verify(wrong).ok


@SETTINGS
@given(masks(), st.integers(0, 20), st.integers(1, 8),
       st.sampled_from(["mask", "vertex", "bound", "product", "scale"]))
def test_hoelder_certificates_of_random_masks_verify_and_mutations_are_refused(
        mask: Mask, where: int, size: int, how: str) -> None:
    found = hoelder_certificate(mask)
    if not found.ok:
        assert found.certificate is None and found.reason  # says why, claims nothing
        return
    cert = found.certificate
    assert verify(cert).ok
    if how == "mask":
        wrong = _mutated_mask(cert, where, Fraction(size, 7))
    else:
        wrong = copy.deepcopy(cert)
        poly = wrong["polytope"]
        if how == "vertex":  # a vertex pushed outward: its image no longer fits
            if len(poly["vertices"][0]) == 1:  # in one dimension any vertex is a proof
                return
            v = poly["vertices"][where % len(poly["vertices"])]
            v[0] = str(Fraction(v[0]) * 3 + 1)
        elif how == "bound":
            lo, hi = wrong["alpha_bounds"]
            wrong["alpha_bounds"] = [lo + size * 1e-3, hi + size * 1e-3]
            wrong["alpha_exact"] = None
        elif how == "product":
            wrong["product"] = wrong["product"] + [1 - wrong["product"][-1]]
        else:
            poly["scale"] = str(Fraction(poly["scale"]) * Fraction(9, 10))
    verdict = verify(wrong)
    if how == "product" and verdict.ok:  # a longer product can still bound rho from below
        return
    assert not verdict.ok, how
