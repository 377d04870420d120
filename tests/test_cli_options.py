"""The command line speaks in flags (issue 10 item 4): error wording, default members,
sweep windows, the closing rule, shipped polygon names, levels and help text."""

from __future__ import annotations

import json
from pathlib import Path

import click
import numpy as np
import pytest
import sympy
from click.testing import CliRunner

import subdiv
from subdiv.analysis.ranges import one_parameter_ranges, two_parameter_regions
from subdiv.analysis.windows import sweep_window
from subdiv.cli.main import main
from subdiv.cli.options import (
    CLOSING_RULE,
    DEFAULT_LEVELS,
    cli_wording,
    polygon_ends,
    resolve_member,
)
from subdiv.core.catalog import entries, entry
from subdiv.core.errors import InvalidArgumentError, MemoryBudgetError, ParameterError
from subdiv.core.mask import exact_value
from subdiv.data import data_path, load, names

PYTHON_WORDING = ("bind(", "memory_limit", "params=", "scheme.", "force=True", "levels=",
                  "closed=")
MINE = "[1/32 + w, 6/32 + 2*w, 15/32 - w, 20/32 - 4*w, 15/32 - w, 6/32 + 2*w, 1/32 + w]"


def run(*args: str, input: str | None = None) -> click.testing.Result:
    return CliRunner().invoke(main, list(args), input=input)


def error_line(result: click.testing.Result) -> str:
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.output
    return lines[0]


# error wording ---------------------------------------------------------------------------

@pytest.mark.parametrize(("args", "flag"), [
    (["refine", "--mask", MINE, "--mask-params", "w", "-i", "star"], "-p w="),
    (["limit", "--mask", MINE, "--mask-params", "w", "-i", "zigzag"], "-p w="),
    (["regularity", "--mask", MINE, "--mask-params", "w"], "--over w"),
    (["show", "--mask", MINE], "--mask-params w"),
    (["analyze", "--mask", MINE, "--mask-params", "v"], "--mask-params v,w"),
    (["refine", "b-spline", "-i", "star", "-k", "28"], "--memory-limit"),
    (["refine", "b-spline", "-i", "star", "-k", "10", "--memory-limit", "0.001"],
     "--memory-limit"),
    (["refine", "b-spline", "-i", "star", "--memory-limit", "0"], "--memory-limit"),
    (["refine", "chaikin", "-i", "no-such-polygon"], "subdiv data"),
])
def test_errors_name_the_flag_that_fixes_them(args: list[str], flag: str,
                                              tmp_path: Path) -> None:
    out = tmp_path / "out.npy"
    line = error_line(run(*args, "-o", str(out)) if args[0] in ("refine", "limit")
                      else run(*args))
    assert flag in line, line
    assert not any(w in line for w in PYTHON_WORDING), line
    assert not out.exists()


def test_cli_wording_rewrites_python_keywords_only() -> None:
    budget = MemoryBudgetError("1 level(s) would produce 9 points, over the memory budget "
                               "of 1 MiB; use fewer levels or raise memory_limit")
    assert cli_wording(budget).endswith("use fewer levels (-k) or raise --memory-limit MIB")
    limit = InvalidArgumentError("memory_limit must be a positive number of bytes, got 0")
    assert cli_wording(limit) == "--memory-limit must be a positive number of MiB"
    sweep = ParameterError("give the parameter; the scheme has ['u', 'v']")
    assert "--over NAME" in cli_wording(sweep)
    unbound = ParameterError("parameter(s) ['u', 'v'] are not bound; give values, e.g. "
                             "scheme.bind(u='1/2', v='1/2')")
    assert cli_wording(unbound, "refine") == ("parameter(s) u, v not bound; give values "
                                              "with -p u=... -p v=...")
    other = ParameterError("t=7 is out of range")
    assert cli_wording(other) == "t=7 is out of range"  # untouched


# default members -------------------------------------------------------------------------

def test_every_family_has_a_default_member_for_every_parameter() -> None:
    for e in entries():
        free = set(e.make().parameters)
        assert set(e.default_values()) == free, e.name
        if free:
            member = e.make().bind(e.default_values())
            assert member.parameters == ()
            assert member.mask.satisfies_sum_rules(), e.name
            assert e.name in (Path(__file__).parents[1] / "docs" / "catalogue.md"
                              ).read_text(), e.name


def test_default_members_are_the_documented_special_cases() -> None:
    dd = subdiv.scheme
    assert dd("four-point", w="1/16").mask == dd("dubuc-deslauriers", n=2).mask
    assert dd("six-point", w="3/256").mask == dd("dubuc-deslauriers", n=3).mask
    tws = entry("tan-wang-shi-2017")
    assert tws.make().bind(tws.default_values()).mask == dd("tws-four-point").mask
    ct = entry("cao-tan-2013")
    assert ct.make().bind(ct.default_values()).mask.coefficients == dd(
        "b-spline", degree=8).mask.coefficients
    # mu = 1/11 lies inside the C^2 range 1/15 < mu < 1/9 stated by HIDS 2002
    mu = exact_value(entry("ternary-four-point").default_values()["mu"])
    assert sympy.Rational(1, 15) < mu < sympy.Rational(1, 9)
    alpha = subdiv.hoelder_regularity(dd("ternary-four-point", mu="1/11"))
    assert alpha.lower > 2


def test_refine_without_p_uses_the_default_and_says_so(tmp_path: Path) -> None:
    default, explicit = tmp_path / "a.csv", tmp_path / "b.csv"
    result = run("refine", "four-point", "-i", "star", "-k", "2", "-o", str(default))
    assert result.exit_code == 0, result.output
    assert "using the default w=1/16; -p w=... to change" in result.output
    run("refine", "four-point", "-p", "w=1/16", "-i", "star", "-k", "2", "-o", str(explicit))
    assert default.read_text() == explicit.read_text()
    quiet = run("refine", "four-point", "-p", "w=1/16", "-i", "star", "-k", "1", "-o",
                str(explicit))
    assert "default" not in quiet.output


def test_limit_without_p_uses_the_default(tmp_path: Path) -> None:
    result = run("limit", "wang-li-2018", "-i", "zigzag", "-o", str(tmp_path / "l.csv"))
    assert result.exit_code == 0, result.output
    assert "using the default t=1/2" in result.output
    assert "wang-li-2018(t=1/2)" in result.output


def test_analysis_commands_keep_parameters_symbolic() -> None:
    shown = run("show", "four-point")
    assert "free parameters: w" in shown.output and "four-point(w=" not in shown.output
    analysed = run("analyze", "four-point")
    assert "free parameter(s) w" in analysed.output


def test_resolve_member_keeps_swept_parameters_free() -> None:
    scheme, note = resolve_member("tan-wang-shi-2017", None, [], None, 2, None, ["u"])
    assert scheme.parameters == ("u",) and note == "using the default v=0; -p v=... to change"
    scheme, note = resolve_member("four-point", None, ["w=0.05"], None, 2, None)
    assert note == "" and scheme.label == "four-point(w=1/20)"
    scheme, note = resolve_member(None, MINE, [], None, 2, "w")
    assert scheme.parameters == ("w",) and note == ""  # custom masks have no default


# sweep windows ---------------------------------------------------------------------------

def test_catalogue_windows_contain_the_exact_c0_set() -> None:
    for e in entries():
        family = e.make()
        if len(family.parameters) == 1:
            (p,) = family.parameters
            sets = one_parameter_ranges(family.mask, p, lmax=1, nmax=0).orders[0].exact
            lo, hi = (exact_value(x) for x in e.window(p))
            assert all(lo <= s.lo and s.hi <= hi for s in sets), e.name
        elif len(family.parameters) == 2:
            regions = two_parameter_regions(family.mask, family.parameters, lmax=1, grid=(2, 2))
            polygon = dict(regions.polygons)[0]
            for i, p in enumerate(family.parameters):
                lo, hi = (exact_value(x) for x in e.window(p))
                assert all(lo <= v[i] <= hi for v in polygon.vertices), (e.name, p)


def test_sweep_windows_come_from_the_scheme_not_wang_li() -> None:
    assert sweep_window("four-point", "w") == (sympy.Rational(-1, 4), sympy.Rational(1, 4))
    custom = subdiv.Scheme.from_mask(MINE, params=["w"])
    assert sweep_window(custom, "w") == (sympy.Rational(-7, 32), sympy.Rational(9, 32))
    # a custom copy of Wang-Li: its own C^0 range, irrational ends rounded out to 1/64
    copy = subdiv.Scheme(subdiv.scheme("wang-li-2018").mask)
    lo, hi = sweep_window(copy, "t")
    assert lo == sympy.Rational(-34, 64) and hi == sympy.Rational(84, 64)
    assert lo < (3 - 2 * sympy.sqrt(11)) / 7 < lo + sympy.Rational(1, 64)


def test_regularity_ranges_default_window_is_the_schemes() -> None:
    from subdiv.analysis.regularity import regularity_ranges

    res = regularity_ranges("four-point", "w", points=3, orders=(0,), workers=1,
                            compare=False)
    assert res.window == (-0.25, 0.25)


def test_help_states_where_windows_come_from() -> None:
    assert "window" in run("regularity", "--help").output
    assert "-1:2.5" not in run("regularity", "--help").output
    assert "-1,2.5" not in run("plot", "--help").output


# polygons: closing rule and shipped names ------------------------------------------------

def test_closing_rule() -> None:
    square = np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]])
    closed_square = np.vstack([square, square[:1]])
    assert polygon_ends(square, None)[1] is False
    points, closed = polygon_ends(closed_square, None)
    assert closed and np.array_equal(points, square)
    assert polygon_ends(square, False) == (square, True) or polygon_ends(square, False)[1]
    assert polygon_ends(closed_square, True)[1] is False
    assert len(polygon_ends(closed_square, True)[0]) == 5
    batch = np.stack([closed_square, closed_square + 1])
    assert polygon_ends(batch, None)[0].shape == (2, 4, 2)


def test_every_polygon_command_states_the_closing_rule() -> None:
    for command in ("refine", "limit", "plot"):
        text = " ".join(run(command, "--help").output.split())
        assert "last point repeats its first" in text, command
    assert CLOSING_RULE.split(";")[0] in " ".join(run("data", "--help").output.split())


def test_open_unless_the_file_repeats_its_first_point(tmp_path: Path) -> None:
    out = tmp_path / "z.csv"
    result = run("refine", "chaikin", "-i", "zigzag", "-k", "1", "-o", str(out))
    assert "open" in result.output
    forced = run("refine", "chaikin", "-i", "zigzag", "-k", "1", "--closed", "-o", str(out))
    assert "closed" in forced.output and "14 points" in forced.output
    star = run("refine", "chaikin", "-i", "star", "-k", "1", "-o", str(out))
    assert "20 points" in star.output and "closed" in star.output


def test_shipped_polygons() -> None:
    listed = run("data")
    assert listed.exit_code == 0
    rows = json.loads(run("data", "--json").output)
    assert {r["name"] for r in rows} == {n.rsplit(".", 1)[0] for n in names()}
    assert {r["name"]: r["closed"] for r in rows}["star"] is True
    assert run("data", "star", "--path").output.strip() == str(data_path("star.csv"))
    assert run("data", "star").output == data_path("star.csv").read_text()
    points, closed = load("star")
    assert closed and points.shape == (10, 2)
    assert error_line(run("data", "nope")).startswith("error: no shipped polygon 'nope'")


def test_a_local_file_wins_over_a_shipped_name(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    Path("star.csv").write_text("x,y\n0,0\n1,0\n2,1\n")
    result = run("refine", "chaikin", "-i", "star.csv", "-k", "1")
    assert len(result.output.strip().splitlines()) == 1 + 4  # open, 3 points -> 4


# levels, help, version -------------------------------------------------------------------

def test_levels_defaults_are_documented() -> None:
    text = " ".join(run("refine", "--help").output.split())
    assert f"default: {DEFAULT_LEVELS}" in text and "defaults to 1 step" in text


def _commands(group: click.Group, prefix: str = "") -> list[tuple[str, click.Command]]:
    found = []
    for name, command in sorted(group.commands.items()):
        found.append((prefix + name, command))
        if isinstance(command, click.Group):
            found += _commands(command, prefix + name + " ")
    return found


def test_every_command_and_option_has_help() -> None:
    missing = []
    for name, command in _commands(main):
        if not (command.help or "").strip():
            missing.append(name)
        for param in command.params:
            if isinstance(param, click.Option) and not (param.help or "").strip():
                missing.append(f"{name} {param.opts[0]}")
    assert missing == []


def test_version() -> None:
    assert run("--version").output == f"subdiv {subdiv.__version__}\n"
    assert subdiv.__version__ == "0.1.0"


def test_plot_without_p_uses_the_default_and_says_so(tmp_path: Path) -> None:
    pytest.importorskip("matplotlib")
    result = run("plot", "four-point", "-i", "star", "-k", "3", "-o", str(tmp_path / "s.png"))
    assert result.exit_code == 0, result.output
    assert "using the default w=1/16; -p w=... to change" in result.output


@pytest.mark.parametrize(("args", "start"), [
    (["refine", "four-point", "-i", "star", "-k", "99", "-o", "{tmp}/a.csv"], "-k/--levels: "),
    (["ranges", "four-point", "--over", "w", "--lmax", "0"], "--lmax: "),
    (["ranges", "tan-wang-shi-2017", "--over", "u,v", "--grid", "0x0"], "--grid: "),
    (["ranges", "four-point", "--over", "w", "--interval", "2,1"], "--interval: "),
    (["refine", "four-point", "-i", "star", "-o", "{tmp}/no/such/x.csv"], "-o: "),
    (["refine", "four-point", "-p", "w=abc", "-i", "star", "-o", "{tmp}/a.csv"],
     "-p w=abc: unknown name 'abc'"),
    (["refine", "four-point", "-p", "q=1", "-i", "star", "-o", "{tmp}/a.csv"], "-p: "),
])
def test_errors_without_a_flag_get_the_flag_that_fixes_them(tmp_path, args, start) -> None:
    result = CliRunner().invoke(main, [a.replace("{tmp}", str(tmp_path)) for a in args])
    assert result.exit_code == 2, result.output
    assert result.output.startswith(f"error: {start}"), result.output
    assert "no parameters are declared" not in result.output
    assert not any(tmp_path.iterdir())  # nothing written
