"""Notebook display: every scheme and result has an escaped ``_repr_html_`` holding its key
numbers, a one-line ``repr``, and ``Scheme`` a ``_repr_latex_`` of the factorised symbol."""

from __future__ import annotations

import html
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest
import sympy

import subdiv
from subdiv.analysis import analyse_symbol, certify, one_parameter_ranges, two_parameter_regions
from subdiv.analysis.fractal import fractal_report
from subdiv.analysis.norms import number_text
from subdiv.analysis.report import SchemeReport, analyze
from subdiv.analysis.shape import check, induction_bound, preservation_bound, verify
from subdiv.core.display import REPR_LIMIT, Display, Table, cell_text, html_table, text_table
from subdiv.core.parse import to_text
from subdiv.core.scheme import DEFAULT_POLYGON, Scheme
from subdiv.surface import limit_surface, surface_regularity, torus_net

LINE = np.array([[0.0, 0.0], [1.0, 2.0], [2.0, 4.0], [3.0, 6.5]])


def esc(value: Any) -> str:
    """A value as the HTML shows it: the cell text, escaped."""
    return html.escape(cell_text(value))


@pytest.fixture(scope="module")
def four() -> Scheme:
    return subdiv.scheme("four-point", w="1/16")


@pytest.fixture(scope="module")
def results(four: Scheme) -> dict[str, Any]:
    star = np.loadtxt(subdiv.data_path("star.csv"), delimiter=",", skiprows=1)
    reg = subdiv.hoelder_regularity(four)
    return {
        "Scheme": four,
        "Certificate": certify(four.mask),
        "OneParameterRanges": one_parameter_ranges(subdiv.scheme("four-point").mask, "w",
                                                   lmax=2, nmax=1, label="four-point"),
        "TwoParameterRegions": two_parameter_regions(
            subdiv.scheme("tan-wang-shi-2017").mask, lmax=1, grid=(5, 5)),
        "Regularity": reg,
        "JSRResult": reg.jsr,
        "RegularitySweep": subdiv.regularity_sweep("four-point", "w", ["0", "1/16"],
                                                   workers=1),
        "RegularityGrid": subdiv.regularity_grid("tan-wang-shi-2017", ("u", "v"), ["0"],
                                                 ["0", "1"], workers=1),
        "RegularityRanges": subdiv.regularity_ranges("four-point", "w", ("0", "1/8"),
                                                     points=5, orders=(1,), workers=1),
        "SymbolAnalysis": analyse_symbol(four.mask),
        "ReproductionReport": subdiv.reproduction_report(four),
        "LimitEvaluation": subdiv.limit_points("b-spline", LINE, closed=False),
        "FractalReport": fractal_report(subdiv.scheme("wang-li-2018", t=-1), star, levels=7),
        "ShapeCheck": check("tan-wang-shi-2017-four-point", [0, 1, 2, 3, 4], [0, 1, 4, 9, 16]),
        "Verification": verify("tan-wang-shi-2017-four-point", [0, 1, 2, 3, 4, 5],
                               [0, 1, 4, 9, 16, 25], levels=3),
        "InductionBound": induction_bound("tan-wang-shi-2017-four-point", order=2),
        "PreservationBound": preservation_bound("tan-wang-shi-2017-four-point", order=1,
                                                levels=4, max_period=3),
        "SurfaceRegularity": surface_regularity((subdiv.scheme("wang-li-2018", t="1/2"),
                                                 "chaikin")),
        "LimitSurface": limit_surface("b-spline", torus_net(4, 3)),
        "SchemeReport": four.analyze(),
    }


# the numbers each result's HTML must show, read from its attributes
def key_numbers(name: str, r: Any) -> list[str]:
    if name == "Scheme":
        return [esc(c) for c in r.mask.coefficients] + [html.escape(r.label)]
    if name == "Certificate":
        return [esc(number_text(w.norm)) for w in r.witnesses] + [f"C^{r.smoothness}"]
    if name == "OneParameterRanges":
        return [html.escape(str(i)) for o in r.orders for i in o.exact]
    if name == "TwoParameterRegions":
        return [html.escape(str(p)) for _, p in r.polygons if p is not None]
    if name == "Regularity":
        return [f"{x:.10g}" for x in (r.alpha, r.lower, r.upper)] + [r.message]
    if name == "JSRResult":
        return [esc(r.lower), esc(r.upper), r.method]
    if name == "RegularitySweep":
        return [esc(v) for v in r.values] + [esc(float(a)) for a in r.alpha]
    if name == "RegularityGrid":
        return [f"{a:.6g}" for a in r.alpha.ravel()] + [esc(v) for v in r.vs]
    if name == "RegularityRanges":
        return [html.escape(str(i)) for ivs in r.intervals.values() for i in ivs]
    if name == "SymbolAnalysis":
        return [html.escape(sympy.latex(r.factorisation)), f"{r.multiplicity} time(s)"] + [
            esc(c) for c in r.difference_masks[-1].coefficients]
    if name == "ReproductionReport":
        return [esc(r.generation_degree), esc(r.reproduction_degree), esc(r.tau),
                esc(r.approximation_order)]
    if name == "LimitEvaluation":
        return [esc(float(x)) for x in r.points.ravel()] + [
            esc(float(x)) for x in r.tangents.ravel()]
    if name == "FractalReport":
        return [f"{r.decay_rate:.4f}", f"{r.box.dimension:.3f}", html.escape(r.verdict)]
    if name == "ShapeCheck":
        return [esc(r.R0), esc(r.X0), r.convex.property]
    if name == "Verification":
        return [r.property, ", ".join(map(str, r.points_per_level))]
    if name == "InductionBound":
        return [esc(r.bound), esc(float(r.bound))]
    if name == "PreservationBound":
        return [esc(r.estimate), esc(r.induction.bound)]
    if name == "SurfaceRegularity":
        return [esc(r.alpha), esc(r.u.alpha), esc(r.v.alpha), f"C^{r.smoothness}"]
    if name == "LimitSurface":
        return ["(" + ", ".join(str(x) for x in r.points[0, 0].tolist()) + ")"]
    if name == "SchemeReport":
        return [f"{r.regularity.alpha:.10g}", f"C^{r.certificate.smoothness}",
                esc(r.reproduction.reproduction_degree)]
    raise AssertionError(f"no key numbers for {name}")


NAMES = ["Scheme", "Certificate", "OneParameterRanges", "TwoParameterRegions", "Regularity",
         "JSRResult", "RegularitySweep", "RegularityGrid", "RegularityRanges",
         "SymbolAnalysis", "ReproductionReport", "LimitEvaluation", "FractalReport",
         "ShapeCheck", "Verification", "InductionBound", "PreservationBound",
         "SurfaceRegularity", "LimitSurface", "SchemeReport"]


@pytest.mark.parametrize("name", NAMES)
def test_html_shows_the_key_numbers(results: dict[str, Any], name: str) -> None:
    r = results[name]
    assert type(r).__name__ == name
    page = r._repr_html_()
    assert page.startswith("<div") and page.endswith("</div>")
    assert "cannot display" not in page
    for number in key_numbers(name, r):
        assert number in page, (name, number)


@pytest.mark.parametrize("name", NAMES)
def test_repr_is_one_short_line(results: dict[str, Any], name: str) -> None:
    text = repr(results[name])
    assert "\n" not in text and len(text) <= REPR_LIMIT
    assert text.startswith(f"<{name} ") and text.endswith(">")


def test_repr_names_the_numbers(results: dict[str, Any]) -> None:
    assert repr(results["Regularity"]) == "<Regularity four-point(w=1/16): alpha=2 exact, C^1>"
    assert "alpha=2" in repr(results["SchemeReport"])
    assert repr(results["Certificate"]) == "<Certificate certified C^1 with L=2>"


def test_tabular_results_are_html_tables(results: dict[str, Any]) -> None:
    for name in ("Scheme", "Regularity", "RegularitySweep", "RegularityGrid", "Certificate",
                 "ReproductionReport", "LimitEvaluation"):
        assert "<table" in results[name]._repr_html_(), name
    # the ASCII order map is not a table: it stays preformatted, as the command prints it
    page = results["TwoParameterRegions"]._repr_html_()
    assert "<pre" in page and html.escape(str(results["TwoParameterRegions"])) in page


def test_scheme_latex_is_the_factorised_symbol(four: Scheme) -> None:
    expected = sympy.latex(sympy.factor(four.mask.symbol()))
    assert four._repr_latex_() == f"$a(z) = {expected}$"
    assert html.escape(f"${expected}$") in four._repr_html_()
    # the factorisation is really one: (1+z)^4 is pulled out of the four-point symbol
    assert sympy.factor(four.mask.symbol()).has((sympy.Symbol("z") + 1) ** 4)


def test_symbol_analysis_latex(results: dict[str, Any]) -> None:
    info = results["SymbolAnalysis"]
    assert info._repr_latex_() == f"$a(z) = {sympy.latex(info.factorisation)}$"


def test_names_are_escaped() -> None:
    bad = Scheme.from_mask("[1, 3, 3, 1]/4", name="<b>x</b>", description="a & b")
    results = [bad, subdiv.hoelder_regularity(bad), subdiv.reproduction_report(bad),
               bad.analyze(), subdiv.regularity_sweep(
                   Scheme.from_mask("[w, 1-w, 1-w, w]/2", params=["w"], name="<b>x</b>"),
                   "w", ["1/4"], workers=1)]
    for r in results:
        page = r._repr_html_()
        assert "<b>" not in page and "&lt;b&gt;x&lt;/b&gt;" in page, type(r).__name__
        assert "\n" not in repr(r)
    assert "a &amp; b" in bad._repr_html_()


def test_html_table_escapes_cells_and_header() -> None:
    page = html_table(Table(rows=[("<script>", "x & y")], header=("<h>",), note="<n>"))
    assert "<script>" not in page and "&lt;script&gt;" in page and "x &amp; y" in page
    assert "&lt;h&gt;" in page and "&lt;n&gt;" in page


@dataclass(frozen=True, repr=False)
class _Broken(Display):
    value: Any

    def _display_summary(self) -> str:
        return f"{self.value:.3f}"

    def _display_table(self) -> Table:
        raise ValueError("no table <here>")


def test_display_never_raises() -> None:
    broken = _Broken("text")  # a format spec a string cannot take
    assert repr(broken) == "<_Broken>"
    page = broken._repr_html_()
    assert "cannot display" in page and "&lt;here&gt;" in page
    assert str(broken) == "<_Broken>"
    # a Regularity built with nonsense still has a repr
    reg = subdiv.hoelder_regularity("chaikin")
    from dataclasses import replace
    odd = replace(reg, alpha="not a number")
    assert repr(odd).startswith("<Regularity")


def test_str_of_a_tabular_result_is_its_text_table(results: dict[str, Any]) -> None:
    sweep = results["RegularitySweep"]
    lines = str(sweep).splitlines()
    assert lines[0].split() == ["w", "alpha", "lower", "upper", "exact"]
    assert [line.split()[0] for line in lines[1:]] == [to_text(v) for v in sweep.values]
    assert [float(line.split()[1]) for line in lines[1:]] == pytest.approx(list(sweep.alpha))
    assert text_table(Table(rows=[("a", 1.5)])) == "a  1.5"


def test_cli_text_is_unchanged(results: dict[str, Any]) -> None:
    # str() is what the command prints: the mixin must not replace a class's own __str__
    reg = results["Regularity"]
    assert str(reg).startswith("four-point(w=1/16): alpha = 2 in [2, 2]")
    assert str(results["Certificate"]).startswith("certified C^1")
    assert str(results["Scheme"]).splitlines()[0] == "four-point(w=1/16): arity 2, interpolatory"


def test_analyze_matches_the_separate_analyses(four: Scheme) -> None:
    r = four.analyze()
    assert isinstance(r, SchemeReport)
    assert r.certificate.smoothness == certify(four.mask).smoothness == 1
    assert r.regularity.alpha == subdiv.hoelder_regularity(four).alpha == 2.0
    assert r.reproduction.reproduction_degree == subdiv.reproduction_report(four)\
        .reproduction_degree == 3
    assert r.symbol.multiplicity == analyse_symbol(four.mask).multiplicity == 4
    assert "true smoothness: four-point(w=1/16): alpha = 2" in str(r)


def test_analyze_of_a_family_leaves_out_what_needs_values() -> None:
    r = analyze("four-point")
    assert r.certificate is None and r.regularity is None and "free parameter" in r.note
    assert r.reproduction is not None
    assert "free parameter" in r._repr_html_()


def test_analyze_of_a_divergent_mask_reports_the_sum_rules() -> None:
    r = Scheme.from_mask("[1, 1, 1]/2").analyze()
    assert not r.symbol.sum_rules_hold and r.certificate is None and r.reproduction is None
    assert "sum rules fail" in repr(r) and "sum rules fail" in r._repr_html_()


def test_plot_draws_the_refined_curve() -> None:
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    chaikin = subdiv.scheme("chaikin")
    fig, ax = plt.subplots()
    try:
        drawn = chaikin.plot(levels=3, ax=ax)
        expected = subdiv.refine(chaikin, np.array(DEFAULT_POLYGON), levels=3)
        xy = np.column_stack([drawn["curve"].get_xdata(), drawn["curve"].get_ydata()])
        np.testing.assert_allclose(xy[:-1], expected)  # closed: the first point repeats
        np.testing.assert_allclose(xy[-1], expected[0])
        assert drawn["curve"].axes is ax
        mine = chaikin.plot(LINE, levels=2, closed=False, ax=ax, control=False)
        assert "control" not in mine
        assert len(mine["curve"].get_xdata()) == len(
            subdiv.refine(chaikin, LINE, levels=2, closed=False))
    finally:
        plt.close(fig)
