"""Certificates of the catalogue: every scheme at its default parameters gets one that the
independent checker verifies, the labels of the outputs follow the checker, and the
command line writes and checks them (docs/certificates.md)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from click.testing import CliRunner

from subdiv.analysis.regularity import hoelder_regularity
from subdiv.checker import verify
from subdiv.cli import main
from subdiv.core.catalog import entry, names, scheme

# docs/certificates.md, "The catalogue": the closed forms the checker confirms
EXACT = {"wang-li-2018": "4", "tan-wang-shi-2017": "4 - log2(34/19)",
         "tan-wang-shi-2017-four-point": "4 - log2(34/19)", "four-point": "2",
         "dubuc-deslauriers": "2", "b-spline": "3", "chaikin": "2",
         "dyn-floater-hormann-2005": "3 - log2(9/8)", "cao-tan-2013": "8",
         "ternary-four-point": "3 - log3(27/11)"}


@pytest.mark.parametrize("name", names())
def test_every_catalogue_scheme_at_its_defaults_is_certified(name: str) -> None:
    s = scheme(name, **dict(entry(name).defaults))
    r = hoelder_regularity(s)
    assert r.certified, f"{name}: {r.certificate_note}"
    lo, hi = r.alpha_bounds
    assert lo <= r.alpha <= hi and hi - lo < 1e-5  # rounded mode: delta up to 1e-6
    assert verify(r.certificate).ok  # a second, separate check of what was reported
    assert r.alpha_exact == EXACT.get(name), name
    if r.alpha_exact is not None:
        assert lo == pytest.approx(hi, abs=1e-14)


def test_closed_forms_have_the_values_they_say() -> None:
    assert 4 - math.log2(34 / 19) == pytest.approx(
        hoelder_regularity(scheme("tan-wang-shi-2017-four-point")).alpha, abs=1e-12)
    assert 3 - math.log(27 / 11, 3) == pytest.approx(
        hoelder_regularity(scheme("ternary-four-point", mu="1/11")).alpha, abs=1e-12)


def test_the_issue_example_is_certified_but_not_exact() -> None:
    # issue 22: this used to say "exact": true and "alpha_exact": true from a float polytope
    result = CliRunner().invoke(main, ["regularity", "wang-li-2018", "-p", "t=3/10", "--json"])
    assert result.exit_code == 0, result.output
    out = json.loads(result.output)
    assert out["certified"] is True and out["exact"] is False and out["alpha_exact"] is None
    lo, hi = out["alpha_bounds"]
    assert lo < 2.7622226636 < hi and hi - lo < 1e-7


def test_an_uncertified_result_says_why_and_calls_its_bounds_estimates() -> None:
    # a float mask cannot be certified: the bounds are estimates and the note says why
    r = hoelder_regularity(scheme("four-point", w=0.05))
    assert not r.certified and not r.exact and r.alpha_bounds is None
    assert "not exact" in r.certificate_note
    d = r.to_dict()
    assert d["certified"] is False and d["certificate_note"] and d["alpha_exact"] is None
    assert "floating-point estimates, not certified" in str(r)


def test_regularity_writes_a_certificate_that_verify_accepts(tmp_path: Path) -> None:
    path = tmp_path / "four.json"
    runner = CliRunner()
    done = runner.invoke(main, ["regularity", "four-point", "-p", "w=1/16",
                                "--certificate", str(path)])
    assert done.exit_code == 0, done.output
    checked = runner.invoke(main, ["verify", str(path)])
    assert checked.exit_code == 0 and checked.output.startswith("verified: hoelder-exponent")
    assert "alpha = 2" in checked.output
    cert = json.loads(path.read_text())
    cert["alpha_bounds"] = [2.0, 2.5]
    cert["alpha_exact"] = None
    cert["mask"]["coefficients"][0] = "-1/15"  # no longer the four-point scheme at 1/16
    path.write_text(json.dumps(cert))
    refuted = runner.invoke(main, ["verify", str(path)])
    assert refuted.exit_code == 1 and refuted.output.startswith("refuted at mask:")
    assert len(refuted.output.strip().splitlines()) == 1
    path.write_text("[]")
    malformed = runner.invoke(main, ["verify", str(path)])
    assert malformed.exit_code == 2 and "error:" in malformed.output


def test_no_certificate_is_an_error_naming_the_flag(tmp_path: Path) -> None:
    path = tmp_path / "none.json"
    result = CliRunner().invoke(main, ["regularity", "--mask", "[0.25, 0.75, 0.75, 0.2500001]",
                                       "--certificate", str(path)])
    assert result.exit_code == 2 and "--certificate" in result.output
    assert not path.exists()
