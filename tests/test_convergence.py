"""The cheap convergence check (subdiv.core.convergence) and the warnings of subdiv.refine
and the fit functions, across the catalogue.

The mathematics is checked against independent computations: the sub-matrices' products
against the L-fold scheme applied to unit sequences, the exact characteristic polynomial
and the Schur-Cohn test against numpy's roots, and every verdict against the analysis (the
norm criterion of ``certify`` and the joint spectral radius of ``hoelder_regularity``).
"""

from __future__ import annotations

import itertools
import random
import warnings
from fractions import Fraction

import numpy as np
import pytest

import subdiv
from subdiv.core import convergence as cv
from subdiv.core.convergence import check_mask, convergence_note, convergence_verdict
from subdiv.core.errors import SubdivWarning

STAR, _ = subdiv.data.load("star")


def refine_warnings(scheme, levels: int = 2) -> list[str]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        subdiv.refine(scheme, STAR, levels=levels)
    return [str(w.message) for w in caught if issubclass(w.category, SubdivWarning)]


# --- the mathematics -------------------------------------------------------------------

def _apply(diff: list[int], arity: int, values: dict[int, int]) -> dict[int, int]:
    """One step of the scheme with mask diff (exponents 0..K) on a finitely supported
    sequence: f'_k = sum_j d_{k - m j} f_j."""
    out: dict[int, int] = {}
    for j, fj in values.items():
        for e, de in enumerate(diff):
            out[arity * j + e] = out.get(arity * j + e, 0) + de * fj
    return out


@pytest.mark.parametrize("arity", [2, 3, 4])
def test_a_product_of_submatrices_is_a_block_of_the_l_fold_scheme(arity: int) -> None:
    # the window argument of the module docstring: the product's rows hold every non-zero
    # entry of those rows of S^L, so ||Q||_inf <= ||S^L||_inf and powers stay blocks
    rng = random.Random(arity)
    for _ in range(5):
        diff = [rng.randint(-5, 5) for _ in range(rng.randint(2, 7))]
        diff[0] = diff[0] or 1
        diff[-1] = diff[-1] or 2
        mats = cv._submatrices(diff, arity)
        reach = len(mats[0]) - 1
        window = range(-reach, 1)
        for length in (1, 2, 3):
            for word in itertools.product(range(arity), repeat=length):
                prod = np.eye(len(window), dtype=object)
                x = 0  # coarse base index; the fine base after the word
                for e in word:
                    prod = np.array(mats[e], dtype=object).dot(prod)
                    x = arity * x + e
                for col, t in enumerate(window):  # S^L applied to the unit sequence at t
                    seq = {t: 1}
                    for _ in word:
                        seq = _apply(diff, arity, seq)
                    column = [seq.get(x + i, 0) for i in window]
                    assert column == list(prod[:, col]), (diff, word, t)
                # and nothing outside the window reaches those fine points
                for t in (-reach - 1, -reach - 2, 1, 2):
                    seq = {t: 1}
                    for _ in word:
                        seq = _apply(diff, arity, seq)
                    assert all(seq.get(x + i, 0) == 0 for i in window), (diff, word, t)


def test_charpoly_and_schur_cohn_agree_with_numpy() -> None:
    rng = random.Random(7)
    for _ in range(200):
        n = rng.randint(1, 5)
        matrix = [[rng.randint(-4, 4) for _ in range(n)] for _ in range(n)]
        coeffs = cv._charpoly(matrix)
        np.testing.assert_allclose(coeffs[::-1], np.poly(np.array(matrix, dtype=float)),
                                   atol=1e-6)
        scale = rng.choice([1, 2, 3, 5, 8])
        scaled = [c * scale**k for k, c in enumerate(coeffs)]  # roots: eigenvalues / scale
        rho = max(abs(np.linalg.eigvals(np.array(matrix, dtype=float)))) / scale
        if abs(rho - 1) > 1e-6:
            assert cv._schur_stable(scaled) == (rho < 1), (matrix, scale, rho)


def test_schur_cohn_is_exact_on_the_unit_circle() -> None:
    assert not cv._schur_stable([-1, 0, 1])  # z^2 - 1: roots +-1
    assert not cv._schur_stable([1, 0, 1])   # z^2 + 1: roots +-i
    assert cv._schur_stable([-1, 0, 4])      # roots +-1/2
    assert not cv._schur_stable([0, -1, 1])  # roots 0 and 1


def test_lstep_norms_are_the_analysis_norms() -> None:
    # one computation: the analysis's public function gives the same numbers
    from subdiv.analysis.norms import lstep_norm

    mask = subdiv.scheme("four-point", w="1/16").mask
    diff = cv._divide_by_sigma(mask.to_fractions(), 2)
    ours = list(cv.lstep_norms(diff, 0, 2, 4))
    assert ours == [lstep_norm(mask, 0, L) for L in (1, 2, 3, 4)]


# --- verdicts across the catalogue ------------------------------------------------------

DIVERGENT = [("four-point", {"w": "5"}), ("four-point", {"w": "1/2"}),
             ("four-point", {"w": "-3/5"}), ("wang-li-2018", {"t": "3"}),
             ("wang-li-2018", {"t": "-2"}), ("tan-wang-shi-2017", {"u": "10", "v": "0"}),
             ("tan-wang-shi-2017", {"u": "0", "v": "-5"}),
             ("ternary-four-point", {"mu": "7"}), ("six-point", {"w": "1"})]
CONVERGENT = [("four-point", {"w": "1/16"}), ("four-point", {"w": "-2/5"}),
              ("wang-li-2018", {"t": "1/2"}), ("wang-li-2018", {"t": "2"}),
              ("tan-wang-shi-2017", {"u": "1", "v": "0"}),
              ("tan-wang-shi-2017", {"u": "3", "v": "3"}),
              *[("dubuc-deslauriers", {"n": n}) for n in (1, 2, 3, 4)],
              *[("b-spline", {"degree": d, "arity": a}) for d in (1, 2, 3, 5) for a in (2, 3, 4)],
              ("chaikin", {})]


@pytest.mark.parametrize(("name", "values"), DIVERGENT, ids=str)
def test_refine_warns_for_a_divergent_member(name: str, values: dict) -> None:
    scheme = subdiv.scheme(name, **values)
    with pytest.warns(SubdivWarning, match=r"does not converge: its difference scheme is not "
                      r"contractive .* spectral radius [\d.]+ >= 1 \(exact Schur-Cohn test\)"):
        out = subdiv.refine(scheme, STAR, levels=2)
    assert out.shape == (scheme.arity**2 * len(STAR), 2)  # refined as asked
    note = convergence_note(check_mask(scheme.mask), scheme.label)
    assert note.startswith(f"{scheme.label} does not converge: ") and len(note) <= 200


@pytest.mark.parametrize(("name", "values"), CONVERGENT, ids=str)
def test_a_convergent_member_is_refined_silently(name: str, values: dict) -> None:
    scheme = subdiv.scheme(name, **values)
    assert refine_warnings(scheme) == []
    verdict = check_mask(scheme.mask)
    assert verdict.status == "convergent" and verdict.exact
    assert verdict.reason.startswith("||((1/m) S_1)^")


def test_every_default_member_is_certified_convergent() -> None:
    from subdiv.cli.options import resolve_member

    for name in subdiv.scheme_names():
        scheme, _ = resolve_member(name, None, (), None, 2, None)
        assert check_mask(scheme.mask).status == "convergent", scheme.label
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            subdiv.refine(scheme, STAR, levels=1)


def test_a_budget_that_runs_out_says_convergence_not_certified() -> None:
    # w = 0.49: the scheme converges (its JSR is below 1), but no L <= 12 shows it, and no
    # product is a witness of divergence either: the warning says so, in those words
    scheme = subdiv.scheme("four-point", w="49/100")
    (note,) = refine_warnings(scheme)
    assert note == ("four-point(w=49/100): convergence not certified: ||((1/m) S_1)^L||_inf "
                    ">= 1 for L <= 12, and no product of at most 6 sub-matrices has spectral "
                    "radius >= 1")
    assert check_mask(scheme.mask).convergent is None
    wang_li = subdiv.scheme("wang-li-2018", t="9/4")
    assert refine_warnings(wang_li)[0].startswith(
        "wang-li-2018(t=9/4): convergence not certified: ")


@pytest.mark.parametrize(("text", "says"), [
    ("[1, 1, 1]", "it fails the sum rules: 1 of 2 sub-mask sums is not 1 (2)"),
    ("[1, 4, 6, 4, 1]", "it is not normalised: its 2 sub-mask sums are all 8, not 1 "
                        "(divide the mask by 8)"),
    ("[1, 2, 1, 1]/2", "it fails the sum rules: "),
])
def test_a_mask_failing_the_sum_rules_is_certified_divergent(text: str, says: str) -> None:
    (note,) = refine_warnings(text)
    assert note.startswith(f"{text} does not converge: ") and says in note
    assert check_mask(subdiv.Mask.from_text(text)).status == "divergent"


def test_sum_rules_of_a_long_mask_are_summarised() -> None:
    # arity 50, every sub-mask sum 1 except three: one short line, not fifty numbers
    coeffs = [Fraction(1)] * 50
    coeffs[3] = coeffs[17] = coeffs[40] = Fraction(1, 3)
    verdict = convergence_verdict(coeffs, 0, 50)
    assert verdict.reason == ("it fails the sum rules: 3 of 50 sub-mask sums are not 1 "
                              "(1/3, 1/3, 1/3)")
    coeffs[44] = Fraction(2)
    assert convergence_verdict(coeffs, 0, 50).reason.endswith("(1/3, 1/3, 1/3, ...)")


def test_a_float_mask_is_checked_in_floating_point_and_says_so() -> None:
    diverging = subdiv.scheme("four-point", w=5.0)
    (note,) = refine_warnings(diverging)
    assert note.startswith("four-point(w=5.0) does not converge (by a floating-point check):")
    assert "Schur-Cohn" not in note  # the exact test did not run: not claimed
    assert not check_mask(diverging.mask).exact
    assert refine_warnings(subdiv.scheme("four-point", w=0.1)) == []  # certified numerically
    assert refine_warnings(subdiv.scheme("four-point", w="sqrt(2)/20")) == []


def test_a_long_label_keeps_the_line_within_200_characters() -> None:
    verdict = check_mask(subdiv.scheme("four-point", w="5").mask)
    note = convergence_note(verdict, "x" * 500)
    assert len(note) == 200 and note.endswith(verdict.reason)


def test_verdicts_are_cached_per_mask() -> None:
    first = check_mask(subdiv.scheme("wang-li-2018", t="3").mask)
    again = check_mask(subdiv.scheme("wang-li-2018", t="3").mask)
    assert again is first
    from subdiv.core.rational_mask import catalogue_member

    fast = catalogue_member("wang-li-2018", [("t", "3")]).mask  # the command line's mask
    assert check_mask(fast) is first


@pytest.mark.parametrize(("name", "values"), [
    ("four-point", {"w": x}) for x in ("-11/20", "-9/20", "9/20", "1/2")] + [
    ("wang-li-2018", {"t": x}) for x in ("-3/2", "-5/4", "5/2", "11/4")], ids=str)
def test_verdicts_never_contradict_the_joint_spectral_radius(name: str, values: dict) -> None:
    from subdiv.analysis.regularity import hoelder_regularity

    scheme = subdiv.scheme(name, **values)
    verdict = check_mask(scheme.mask)
    result = hoelder_regularity(scheme)
    if verdict.status == "divergent":
        assert not result.convergent and result.lower <= 0, (verdict, result)
    elif verdict.status == "convergent":
        assert result.upper > 0, (verdict, result)


# --- the fit functions ------------------------------------------------------------------

@pytest.mark.parametrize("fit", ["interpolate", "least_squares"])
def test_the_fit_functions_warn_for_a_divergent_scheme_before_they_refuse(fit: str) -> None:
    import subdiv.fit

    scheme = subdiv.scheme("wang-li-2018", t="3")
    args = (scheme, STAR) if fit == "interpolate" else (scheme, STAR, 6)
    with pytest.warns(SubdivWarning, match=r"^wang-li-2018\(t=3\) does not converge: "), \
            pytest.raises(subdiv.SubdivError, match="C\\^0"):
        getattr(subdiv.fit, fit)(*args)


def test_the_fit_functions_are_silent_for_a_convergent_scheme() -> None:
    import subdiv.fit

    with warnings.catch_warnings():
        warnings.simplefilter("error", SubdivWarning)
        subdiv.fit.interpolate(subdiv.scheme("four-point", w="1/16"), STAR)
        # w = 0.49: the cheap check is not sure, the fit's limit stencil certifies C^0
        subdiv.fit.interpolate(subdiv.scheme("four-point", w="49/100"), STAR)
