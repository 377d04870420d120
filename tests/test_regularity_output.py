"""What ``subdiv regularity`` (and the outputs built on it) prints, as a user reads it.

* No number is ever printed as ``-0`` (issue 20 item 6): schemes whose alpha is exactly 0
  (the Haar mask ``[1, 1]``, degree-0 B-splines of every arity) through the text and JSON
  outputs of ``regularity`` and ``analyze`` and the Python displays.
* The C^k verdict comes from the rigorous bounds (issue 22 item 3): C^k iff alpha > k
  strictly, so a degree-d B-spline (alpha = d exactly) is C^(d-1) in every arity, although
  the float estimate of alpha can land a hair above d (3.0000000000000004 for arity 5).
* A failure of the sum rules is one short line however long the sums are (issue 20 item 6).
"""

from __future__ import annotations

import json
import re
import subprocess
import sys

import pytest

from subdiv.analysis.regularity import hoelder_regularity
from subdiv.analysis.symbols import analyse_symbol
from subdiv.core.catalog import scheme
from subdiv.core.display import float_text
from subdiv.core.mask import Mask

# "-0", "-0.0", "-0.000" as a token: not "-0.5", not "T_0", not "x-0y"
NEGATIVE_ZERO = re.compile(r"(?<![\w.\-])-0(?:\.0*)?(?![\w.])")


def cli(*args: str) -> subprocess.CompletedProcess[str]:
    proc = subprocess.run([sys.executable, "-m", "subdiv", *args], capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return proc


def test_the_pattern_finds_negative_zero_only() -> None:
    found = [t for t in ("-0", "a = -0 in", "[-0, 0]", "-0.0", '"alpha": -0.0,', "-0.000")
             if NEGATIVE_ZERO.search(t)]
    assert len(found) == 6
    assert not any(NEGATIVE_ZERO.search(t) for t in ("-0.5", "T_0", "0", "-0.25e-3", "10-0x",
                                                     "1e-05", "-0e1x"))


ZERO_ALPHA = [("--mask", "[1, 1]"),
              ("b-spline", "-p", "degree=0", "-p", "arity=2"),
              ("b-spline", "-p", "degree=0", "-p", "arity=3"),
              ("b-spline", "-p", "degree=0", "-p", "arity=5")]


@pytest.mark.parametrize("args", ZERO_ALPHA, ids=lambda a: " ".join(a))
@pytest.mark.parametrize("command", ["regularity", "analyze"])
def test_no_negative_zero_in_text_or_json(command: str, args: tuple[str, ...]) -> None:
    text = cli(command, *args).stdout
    assert "alpha = 0" in text or "alpha=0" in text, text
    data = json.loads(cli(command, *args, "--json").stdout)
    raw = json.dumps(data)
    for out in (text, raw):
        assert not NEGATIVE_ZERO.search(out), NEGATIVE_ZERO.search(out).group(0) + " in " + out
    reg = data if command == "regularity" else data["regularity"]
    assert reg["alpha"] == 0 and str(reg["alpha"]) == "0.0"
    assert reg["alpha_lower"] == 0 and reg["alpha_upper"] == 0
    assert reg["verdict"].startswith("no continuous limit")


def test_no_negative_zero_in_the_python_displays() -> None:
    for name, params in (("b-spline", {"degree": 0}), ("b-spline", {"degree": 0, "arity": 4})):
        r = hoelder_regularity(scheme(name, **params))
        assert r.alpha == 0 and str(r.alpha) == "0.0"
        for out in (str(r), repr(r), r._repr_html_(), json.dumps(r.to_dict())):
            assert not NEGATIVE_ZERO.search(out), out


def test_float_text_never_writes_negative_zero() -> None:
    assert float_text(-0.0) == "0" and float_text(-0.0, 3) == "0"
    assert float_text(-1e-300) == "-1e-300"  # a tiny negative number is not zero
    assert float_text(-2.5) == "-2.5"


@pytest.mark.parametrize("arity", [2, 3, 4, 5])
@pytest.mark.parametrize("degree", [1, 2, 3, 4])
def test_b_spline_verdict_is_c_degree_minus_one(arity: int, degree: int) -> None:
    r = hoelder_regularity(scheme("b-spline", degree=degree, arity=arity))
    assert r.certified and r.alpha_exact == str(degree)
    assert r.alpha == degree  # the estimate is clamped into the certified bounds
    assert r.message == f"C^{degree - 1}" and r.smoothness == degree - 1
    assert r.to_dict()["verdict"] == f"C^{r.to_dict()['smoothness']}"


def test_the_reported_case_through_the_command_line() -> None:
    data = json.loads(cli("regularity", "b-spline", "-p", "arity=5", "--json").stdout)
    assert data["alpha_exact"] == "3" and data["alpha"] == 3
    assert data["smoothness"] == 2 and data["verdict"] == "C^2"


def test_a_float_mask_at_an_integer_alpha_is_not_over_claimed() -> None:
    """Uncertified (float) bounds are widened by a tiny margin before they decide."""
    exact = scheme("b-spline", degree=3, arity=5).mask
    floats = Mask([float(c) for c in exact.coefficients], start=exact.start, arity=5)
    r = hoelder_regularity(floats)
    assert not r.certified and r.lower > 3  # the float estimate is a hair above 3
    assert r.message == "C^2" and r.smoothness == 2


# Dubuc-Deslauriers interpolatory schemes (2n points, arity m): alpha from the literature
# (binary 4-point: 2; binary 6-point: 2.830; ternary 4-point: 2 - log3(11/9) = 1.817)
DUBUC = [(2, 1, 0), (2, 2, 1), (2, 3, 2), (3, 1, 0), (3, 2, 1), (3, 3, 2),
         (4, 1, 0), (4, 2, 1), (4, 3, 2), (5, 1, 0), (5, 2, 1), (5, 3, 1)]


@pytest.mark.parametrize(("arity", "n", "k"), DUBUC)
def test_dubuc_deslauriers_verdicts(arity: int, n: int, k: int) -> None:
    r = hoelder_regularity(scheme("dubuc-deslauriers", n=n, arity=arity))
    assert r.certified
    lo, hi = r.alpha_bounds
    assert lo <= r.alpha <= hi
    assert r.message == f"C^{k}" and r.smoothness == k
    assert lo > k  # C^k is proven by the rigorous lower bound ...
    if r.alpha_exact is not None and r.alpha_exact.isdigit():
        assert int(r.alpha_exact) == k + 1  # ... and an integer alpha k + 1 is not C^(k+1)
    else:
        assert hi < k + 1 or r.alpha_exact is not None


def test_dubuc_four_point_values() -> None:
    r = hoelder_regularity(scheme("dubuc-deslauriers", n=2, arity=2))
    assert r.alpha_exact == "2" and r.message == "C^1"
    r = hoelder_regularity(scheme("dubuc-deslauriers", n=2, arity=3))
    assert r.alpha_exact == "2 - log3(11/9)" and r.message == "C^1"


def _sqrt_mask() -> str:
    return "[" + ", ".join(f"sqrt({k})" for k in range(2, 258)) + "]"


def test_long_sums_give_one_short_line_on_the_command_line() -> None:
    proc = subprocess.run([sys.executable, "-m", "subdiv", "regularity", "--mask",
                           _sqrt_mask()], capture_output=True, text=True, timeout=300)
    lines = proc.stdout.splitlines()
    first = lines[0]
    assert "2 of 2 sub-mask sums are not 1: ~" in first, first
    assert all(len(line) <= 200 for line in lines), [len(line) for line in lines]


def test_many_sums_are_summarised_in_every_message() -> None:
    mask = Mask([1] * 1200, start=0, arity=600)
    reg = hoelder_regularity(mask).message
    reason = analyse_symbol(mask).convergence_reason
    sums_line = str(analyse_symbol(mask)).splitlines()[0]  # the analyze text's first line
    for text in (reg, reason, sums_line):
        assert len(text) <= 200 and "\n" not in text, text
    assert sums_line.startswith("sub-mask sums: 2, 2,") and "(600 in all)" in sums_line
    assert "600 of 600 sub-mask sums are not 1: 2, 2, 2, ..." in reg
    assert "divide the mask by 2" in reg
    assert "600 of 600 sub-mask sums are not 1" in reason
    partial = Mask([1, 1, 1], start=-1).submask_sums()
    assert hoelder_regularity(Mask([1, 1, 1], start=-1)).message == \
        "no continuous limit: 1 of 2 sub-mask sums is not 1: 2"
    assert len(partial) == 2


def test_printed_certified_bounds_are_rounded_outward() -> None:
    r = hoelder_regularity(scheme("wang-li-2018", t="-1"))
    lo, hi = r.alpha_bounds
    assert r.certified and lo < hi
    for text, digits in ((str(r), 10), (repr(r), 6)):
        shown = re.search(r"in \[([\d.]+), ([\d.]+)\]", text).groups()
        assert float(shown[0]) <= lo and float(shown[1]) >= hi, (text, lo, hi)
        assert all(len(s.replace("0.", "")) <= digits for s in shown)
