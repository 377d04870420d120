"""The sympy-free catalogue masks of ``subdiv refine`` (:mod:`subdiv.core.rational_mask`)
against the sympy path they stand in for: the stored table, every member's mask, label and
default note, the refined points, and the command's output file.
"""

from __future__ import annotations

import itertools
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import sympy
from click.testing import CliRunner

from conftest import TEST_VALUES
from subdiv.cli.main import main
from subdiv.cli.options import resolve_member, resolve_member_fast
from subdiv.core._catalogue_masks import TABLE
from subdiv.core.catalog import entries, entry
from subdiv.core.errors import InvalidArgumentError, MaskError
from subdiv.core.parse import parse_number
from subdiv.core.rational_mask import RationalMask, build_table, catalogue_member, exact_literal
from subdiv.refinement.plan import make_plan
from subdiv.refinement.refine import refine

EDGE_VALUES = ("0", "-1/16", "0.05", "7", "-0.375", "2/4")
"""Values tried for every parameter besides the defaults and TEST_VALUES: 0 removes the
outer coefficients of several families (the support shrinks), decimals bind exactly."""


def _cases() -> list[tuple[str, tuple[str, ...]]]:
    out = []
    for family in entries():
        names = family.parameter_names()
        out.append((family.name, ()))  # the default member
        if family.name in TEST_VALUES:
            out.append((family.name, tuple(f"{k}={v}" for k, v in
                                           TEST_VALUES[family.name].items())))
        for name, value in itertools.product(names, EDGE_VALUES):
            out.append((family.name, (f"{name}={value}",)))  # the rest from the defaults
        if len(names) == 2:
            out.append((family.name, (f"{names[1]}=1/3", f"{names[0]}=-2")))  # order kept
    return out


CASES = _cases()


def _fractions(values: object) -> list[Fraction]:
    return [Fraction(int(v.p), int(v.q)) for v in values]  # type: ignore[attr-defined]


def test_the_stored_table_is_what_the_sympy_masks_give() -> None:
    # regenerate with `python -m subdiv.core.rational_mask` when the catalogue changes
    assert build_table() == TABLE
    assert set(TABLE) == {e.name for e in entries()}


@pytest.mark.parametrize(("name", "params"), CASES, ids=lambda c: str(c))
def test_member_equals_the_sympy_scheme(name: str, params: tuple[str, ...]) -> None:
    scheme, note = resolve_member(name, None, params, None, 2, None)
    fast = resolve_member_fast(name, None, params)
    assert fast is not None
    mask, label, fast_note = fast
    assert (label, fast_note) == (scheme.label, note)
    full = scheme.mask
    assert list(mask.coefficients) == _fractions(full.coefficients)
    assert (mask.support, mask.arity, len(mask)) == (full.support, full.arity, len(full))
    assert mask.grid_shift() == Fraction(str(full.grid_shift()))
    assert list(mask.submask_sums()) == _fractions(full.submask_sums())
    assert mask.satisfies_sum_rules() == full.satisfies_sum_rules()
    assert {r: dict(rule) for r, rule in mask.rules().items()} == {
        r: dict(zip(rule, _fractions(rule.values()), strict=True))
        for r, rule in full.rules().items()}
    assert np.array_equal(mask.to_numpy(), full.to_numpy())
    assert mask.to_numpy(np.float32).dtype == np.float32


@pytest.mark.parametrize(("name", "params"), CASES[::3], ids=lambda c: str(c))
def test_refined_points_equal_the_sympy_path(name: str, params: tuple[str, ...]) -> None:
    scheme, _ = resolve_member(name, None, params, None, 2, None)
    mask, _, _ = resolve_member_fast(name, None, params)
    rng = np.random.default_rng(5)
    points = rng.normal(size=(12, 2))
    for closed, boundary in [(True, "reflect"), (False, "reflect"), (False, "linear"),
                             (False, "interior")]:
        for backend in ("numpy", "rust"):
            ours, ours_t = refine(mask, points, 3, closed, boundary, backend=backend,
                                  return_parameters=True)
            full, full_t = refine(scheme, points, 3, closed, boundary, backend=backend,
                                  return_parameters=True)
            assert np.array_equal(ours, full) and np.array_equal(ours_t, full_t)


@pytest.mark.parametrize(("name", "params"), [
    ("four-point", ("w=sqrt(2)/20",)),   # an expression: the parser's job
    ("four-point", ("w=1/0",)),          # an error the parser words
    ("four-point", ("w=1e-2",)),         # valid, but not a literal taken here
    ("four-point", ("w=+1",)),
    ("four-point", ("w=1_000",)),
    ("four-point", ("x=1",)),            # not a parameter: the full path explains
    ("four-point", ("w=1", "w=2")),      # given twice
    ("four-point", ("w",)),              # no '='
    ("b-spline", ("degree=4",)),         # an integer option
    ("no-such-scheme", ()),
    (None, ()),
])
def test_everything_else_is_left_to_the_sympy_path(name: str | None,
                                                   params: tuple[str, ...]) -> None:
    assert resolve_member_fast(name, None, params) is None


def test_a_mask_text_is_left_to_the_sympy_path() -> None:
    assert resolve_member_fast(None, "[1, 2, 1]/2", ()) is None
    assert resolve_member_fast("chaikin", "[1, 2, 1]/2", ()) is None


def test_free_parameters_are_left_to_the_sympy_path() -> None:
    assert catalogue_member("four-point", [], use_defaults=False) is None
    assert catalogue_member("chaikin", [], use_defaults=False).label == "chaikin"


@pytest.mark.parametrize("text", ["0", "-0", "007", "1/016", "2/4", "-3/9", "0.05", "-0.050",
                                  "123456789012345", "1/123456789012345", "3.141592653589793"])
def test_literals_read_as_the_parser_reads_them(text: str) -> None:
    exact = parse_number(text)
    assert exact.is_Rational
    assert exact_literal(text) == Fraction(int(exact.p), int(exact.q))


@pytest.mark.parametrize("text", ["", "-", "1/", "/2", ".5", "5.", "1e3", "w", "1/0", "0x10",
                                  "1" * 16, "1/" + "1" * 16, "1.5/2", "--1", "(1)"])
def test_other_text_is_not_a_literal(text: str) -> None:
    assert exact_literal(text) is None


def test_rational_mask_trims_zeros_and_refuses_nonsense() -> None:
    mask = RationalMask([Fraction(0), Fraction(1, 2), Fraction(1), Fraction(1, 2), 0],
                        start=-2, arity=2)
    assert mask.support == (-1, 1) and mask.grid_shift() == 0
    assert mask == RationalMask([Fraction(1, 2), 1, Fraction(1, 2)], start=-1, arity=2)
    assert hash(mask) == hash(RationalMask([Fraction(1, 2), 1, Fraction(1, 2)], -1, 2))
    with pytest.raises(MaskError, match="non-zero"):
        RationalMask([0, 0], start=0, arity=2)
    with pytest.raises(MaskError, match="arity"):
        RationalMask([1], start=0, arity=1)
    with pytest.raises(MaskError, match="float range"):
        RationalMask([Fraction(10) ** 400], start=0, arity=2).to_numpy()
    with pytest.raises(MaskError, match="dtype"):
        mask.to_numpy(np.int64)
    with pytest.raises(InvalidArgumentError, match="make_plan takes a Mask"):
        make_plan([1, 2, 1], 5, 1)  # type: ignore[arg-type]


def test_refine_command_writes_the_same_file_either_way(tmp_path: Path) -> None:
    # `w=2/32` is a literal (no sympy); `w=(2/32)` is an expression (the sympy path)
    runner = CliRunner()
    lines = []
    for value, out in (("2/32", "fast.csv"), ("(2/32)", "full.csv")):
        result = runner.invoke(main, ["refine", "four-point", "-p", f"w={value}", "-i", "star",
                                      "--open", "-k", "3", "-o", str(tmp_path / out)])
        assert result.exit_code == 0, result.output
        lines.append(result.output.replace(out, "OUT"))
    assert (tmp_path / "fast.csv").read_bytes() == (tmp_path / "full.csv").read_bytes()
    assert lines[0] == lines[1]
    assert "four-point(w=1/16)" in lines[0]


def test_the_catalogue_entry_and_the_table_agree_on_names() -> None:
    for name, (arity, _, names, polynomials) in TABLE.items():
        family = entry(name)
        assert (arity, names) == (family.arity, family.parameter_names())
        for terms in polynomials:  # every stored coefficient is an exact rational polynomial
            for exponents, value in terms:
                assert len(exponents) == len(names)
                assert sympy.Rational(value) == Fraction(value)


def test_only_ascii_digits_take_the_fast_path() -> None:
    """The parser refuses full-width or other Unicode digits; the fast path must too, or
    `-p w=１/16` would refine where `-p "w=(１/16)"` is an error."""
    from subdiv.core.rational_mask import exact_literal

    for text in ("１/16", "٠.5", "1/１6"):
        assert exact_literal(text) is None
    assert exact_literal("1/16") == Fraction(1, 16)
