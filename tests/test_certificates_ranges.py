"""Certificates of parameter ranges, region polygons and reproduction degrees: the catalogue's
families get ones the checker verifies and that say what `subdiv ranges` says, and every
mutation of them is refused (docs/certificates.md)."""

from __future__ import annotations

import copy
from fractions import Fraction
from typing import Any

import pytest

from subdiv.analysis.certificates import reproduction_certificate
from subdiv.analysis.certificates_ranges import (
    range_certificate,
    region_certificate,
    same_intervals,
)
from subdiv.analysis.ranges import one_parameter_ranges, two_parameter_regions
from subdiv.analysis.reproduction import reproduction_report
from subdiv.checker import verify
from subdiv.core.catalog import entry, names, scheme

ONE = [n for n in names() if len(scheme(n).mask.parameters) == 1]


@pytest.mark.parametrize("name", ONE)
def test_every_one_parameter_family_has_range_certificates_equal_to_the_report(name: str
                                                                               ) -> None:
    mask = scheme(name).mask
    report = one_parameter_ranges(mask, lmax=1)
    orders = [o for o in report.orders if o.generic]
    assert orders
    for o in orders:
        found = range_certificate(mask, o.n, name)
        assert found.ok, f"{name} C^{o.n}: {found.reason}"
        assert same_intervals(found.certificate, o.exact), (name, o.n)
        assert verify(found.certificate).ok


def test_same_intervals_notices_a_different_set() -> None:
    mask = scheme("wang-li-2018").mask
    report = one_parameter_ranges(mask, lmax=1)
    c0 = range_certificate(mask, 0).certificate
    assert same_intervals(c0, report.orders[0].exact)
    assert not same_intervals(c0, report.orders[1].exact)


def four_point_range() -> dict[str, Any]:
    found = range_certificate(scheme("four-point").mask, 0, "four-point")
    assert found.ok
    return found.certificate


def wang_li_range() -> dict[str, Any]:  # irrational ends: (3 - 2 sqrt 11)/7, (1 + sqrt 89)/8
    found = range_certificate(scheme("wang-li-2018").mask, 0, "wang-li-2018")
    assert found.ok
    return found.certificate


def shifted(poly: list[str], by: Fraction) -> list[str]:
    return [str(Fraction(poly[0]) + by), *poly[1:]]


def mutate(cert: dict[str, Any], how: str) -> dict[str, Any]:
    c = copy.deepcopy(cert)
    if how == "coefficient":  # +1/64 here, -1/64 at the same residue: the sums stay 1
        coeffs = c["family"]["coefficients"]
        coeffs[0] = shifted(coeffs[0], Fraction(1, 64))
        coeffs[2] = shifted(coeffs[2], Fraction(-1, 64))
    elif how == "dropped breakpoint":
        i = len(c["breakpoints"]) // 2
        del c["breakpoints"][i]
        del c["cells"][i + 1]
        c["intervals"] = [[a if a is None or a < i else a - 1, b if b is None or b < i
                           else b - 1] for a, b in c["intervals"]]
    elif how == "flipped cell":
        cell = next(x for x in c["cells"] if x["inside"])
        cell["inside"] = False
    elif how == "flipped point":
        c["breakpoints"][0]["inside"] = not c["breakpoints"][0]["inside"]
    elif how == "wrong interval":
        c["intervals"][0][1] = None
    elif how == "swapped interval ends":
        bp = next(x for x in c["breakpoints"] if x["interval"][0] != x["interval"][1])
        bp["interval"].reverse()
    elif how == "empty isolating interval":
        c["breakpoints"][0]["interval"] = ["-1000", "-999"]
    elif how == "sample outside its cell":
        c["cells"][1]["sample"] = c["cells"][0]["sample"]
    elif how == "smoothness":
        c["smoothness"] = 1
    return c


HOWS = ["coefficient", "dropped breakpoint", "flipped cell", "flipped point",
        "wrong interval", "swapped interval ends", "empty isolating interval",
        "sample outside its cell", "smoothness"]


@pytest.mark.parametrize("how", HOWS)
def test_a_mutated_range_certificate_is_refused(how: str) -> None:
    cert = wang_li_range()
    assert verify(cert).ok
    verdict = verify(mutate(cert, how))
    assert not verdict.ok, how
    assert verdict.step


def test_range_certificate_states_the_four_point_set_exactly() -> None:
    cert = four_point_range()
    (lo, hi), = cert["intervals"]
    ends = [cert["breakpoints"][i] for i in (lo, hi)]
    assert [e["interval"] for e in ends] == [["-1/4", "-1/4"], ["1/4", "1/4"]]
    assert all(not e["inside"] for e in ends)


def regions() -> list[tuple[int, Any]]:
    s = scheme("tan-wang-shi-2017")
    return [(n, p) for n, p in two_parameter_regions(s.mask, lmax=1, grid=(3, 3)).polygons
            if p is not None and not p.empty and p.bounded]


def test_tan_wang_shi_region_polygons_are_certified() -> None:
    found = regions()
    assert len(found) == 4
    for n, poly in found:
        attempt = region_certificate(scheme("tan-wang-shi-2017").mask, n, poly)
        assert attempt.ok, (n, attempt.reason)


@pytest.mark.parametrize("how", ["vertex", "dropped vertex", "edge signs", "coefficient",
                                 "smoothness"])
def test_a_mutated_region_certificate_is_refused(how: str) -> None:
    n, poly = regions()[0]
    cert = region_certificate(scheme("tan-wang-shi-2017").mask, n, poly).certificate
    c = copy.deepcopy(cert)
    if how == "vertex":  # a polygon a little too large
        c["vertices"][0] = [f"{x}" for x in ("-101/100", "0")]
    elif how == "dropped vertex":
        del c["vertices"][1]
        del c["edges"][1]
    elif how == "edge signs":
        c["edges"][0][1][0] *= -1
    elif how == "coefficient":
        coeffs = c["family"]["coefficients"]
        coeffs[0] = shifted(coeffs[0], Fraction(1, 64))
        coeffs[2] = shifted(coeffs[2], Fraction(-1, 64))
    elif how == "smoothness":
        c["smoothness"] += 1
    assert not verify(c).ok, how


@pytest.mark.parametrize("name", names())
def test_reproduction_certificates_agree_with_the_report(name: str) -> None:
    s = scheme(name, **dict(entry(name).defaults))
    found = reproduction_certificate(s.mask, name)
    assert found.ok, found.reason
    rep = reproduction_report(s)
    c = found.certificate
    assert (c["generation_degree"], c["reproduction_degree"]) == (rep.generation_degree,
                                                                  rep.reproduction_degree)
    wrong = copy.deepcopy(c)
    wrong["reproduction_degree"] = (c["reproduction_degree"] + 1) % (c["generation_degree"] + 1)
    if wrong["reproduction_degree"] != c["reproduction_degree"]:
        assert not verify(wrong).ok
    wrong = copy.deepcopy(c)
    wrong["shift"] = "7/3"
    assert not verify(wrong).ok


# --- the command line: --certificate on analyze, ranges and the sweeps --------------------

def _run(args: list[str]) -> Any:
    from click.testing import CliRunner

    from subdiv.cli import main

    return CliRunner().invoke(main, args)


def test_ranges_writes_a_bundle_that_verify_accepts(tmp_path: Any) -> None:
    import json

    path = tmp_path / "r.json"
    done = _run(["ranges", "wang-li-2018", "--over", "t", "--lmax", "1", "--certificate",
                 str(path), "-q"])
    assert done.exit_code == 0, done.output
    cert = json.loads(path.read_text())
    assert cert["claim"] == "bundle" and len(cert["certificates"]) == 4
    assert {c["claim"] for c in cert["certificates"]} == {"norm-range"}
    checked = _run(["verify", str(path)])
    assert checked.exit_code == 0 and "4 certificate(s) verified" in checked.output
    cert["certificates"][2]["cells"][0]["inside"] ^= True
    path.write_text(json.dumps(cert))
    refuted = _run(["verify", str(path)])
    assert refuted.exit_code == 1 and refuted.output.startswith("refuted at certificate 2")


def test_ranges_two_parameters_writes_polygon_certificates(tmp_path: Any) -> None:
    import json

    path = tmp_path / "p.json"
    done = _run(["ranges", "tan-wang-shi-2017", "--over", "u,v", "--lmax", "1", "--grid",
                 "3x3", "--certificate", str(path), "-q"])
    assert done.exit_code == 0, done.output
    cert = json.loads(path.read_text())
    assert [c["claim"] for c in cert["certificates"]] == ["norm-region"] * 4
    assert _run(["verify", str(path)]).exit_code == 0


def test_analyze_writes_every_claim_it_makes(tmp_path: Any) -> None:
    import json

    path = tmp_path / "a.json"
    done = _run(["analyze", "four-point", "-p", "w=1/16", "--certificate", str(path)])
    assert done.exit_code == 0, done.output
    cert = json.loads(path.read_text())
    assert [c["claim"] for c in cert["certificates"]] == [
        "sum-rules", "reproduction", "norm-criterion", "hoelder-exponent"]
    assert cert["missing"] == []
    assert _run(["verify", str(path)]).exit_code == 0
    free = _run(["analyze", "four-point", "--certificate", str(tmp_path / "b.json")])
    assert free.exit_code == 2 and "--certificate" in free.output


def test_a_sweep_writes_one_certificate_per_value_with_the_sweep_budget(tmp_path: Any
                                                                        ) -> None:
    import json

    path = tmp_path / "s.json"
    done = _run(["regularity", "four-point", "--over", "w", "--grid", "1/32:1/8:4",
                 "--workers", "1", "--json", "-q", "--certificate", str(path)])
    assert done.exit_code == 0, done.output
    out = json.loads(done.output[done.output.index("{"):])
    assert "sweep budget" in out["budget_note"] and out["budget"]["max_time"] == 3.0
    cert = json.loads(path.read_text())
    labels = [c["scheme"] for c in cert["certificates"]] + [m["label"]
                                                            for m in cert["missing"]]
    assert len(labels) == 4 and any("w=1/16" in x for x in labels)
    assert _run(["verify", str(path)]).exit_code == 0


def test_the_web_download_is_a_certificate_verify_accepts() -> None:
    import json

    from subdiv.analysis.certificates_reports import certificate_download

    for s, what in ((scheme("four-point", w="1/16"), "alpha"),
                    (scheme("four-point", w="1/16"), "analysis"),
                    (scheme("wang-li-2018"), "ranges")):
        name, data = certificate_download(s, what)
        assert name.endswith(f"-{what}.json")
        assert verify(json.loads(data)).ok
    assert "bind" in certificate_download(scheme("four-point"), "alpha")
    assert certificate_download(scheme("four-point", w=0.05)).startswith("no certificate")
