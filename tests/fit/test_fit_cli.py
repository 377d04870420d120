"""``subdiv fit`` through click's runner: formats, modes, one-line errors, nothing written."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import subdiv
from subdiv.analysis.limit import limit_points
from subdiv.cli.main import main
from subdiv.fit import least_squares
from subdiv.io.points import read_points, read_polygon


def run(*args: str):
    # these tests were written for closed data; the data files do not repeat their first
    # point, so the closing rule would read them as open: say --closed unless --open
    ends = [] if "--open" in args or "--closed" in args else ["--closed"]
    return CliRunner().invoke(main, [*args, *ends])


@pytest.fixture
def data_file(tmp_path: Path) -> Path:
    t = np.linspace(0, 2 * np.pi, 60, endpoint=False)
    rng = np.random.default_rng(0)
    pts = np.c_[np.cos(t), np.sin(2 * t)] + 0.01 * rng.standard_normal((60, 2))
    path = tmp_path / "data.csv"
    np.savetxt(path, pts, delimiter=",", header="x,y", comments="")
    return path


def test_interpolate_writes_control_points_whose_limit_is_the_data(data_file, tmp_path) -> None:
    out = tmp_path / "control.csv"
    r = run("fit", "b-spline", "-i", str(data_file), "-o", str(out))
    assert r.exit_code == 0, r.output
    control, closed = read_polygon(out)  # written closed: the first point repeated
    assert closed
    data = read_points(data_file)
    assert np.max(np.abs(limit_points("b-spline", control).points - data)) < 1e-12
    for fmt in ("json", "npy", "tsv"):
        target = tmp_path / f"control.{fmt}"
        assert run("fit", "b-spline", "-i", str(data_file), "-o", str(target)).exit_code == 0
        assert np.allclose(read_polygon(target)[0], control)


def test_open_interpolation_and_json_report(data_file, tmp_path) -> None:
    out = tmp_path / "c.csv"
    r = run("fit", "wang-li-2018", "-p", "t=1/2", "-i", str(data_file), "-o", str(out),
            "--open", "--boundary", "linear", "--json")
    assert r.exit_code == 0, r.output
    report = json.loads(r.stdout)
    assert report["method"] == "banded" and report["boundary"] == "linear"
    control = read_points(out)
    back = limit_points(subdiv.scheme("wang-li-2018", t="1/2"), control, closed=False,
                        boundary="linear").points
    assert np.max(np.abs(back - read_points(data_file))) < 1e-12


def test_least_squares_and_gcv(data_file, tmp_path) -> None:
    out = tmp_path / "c.csv"
    r = run("fit", "b-spline", "-i", str(data_file), "-o", str(out), "--control", "15",
            "--smoothing", "0.01", "--order", "3", "--parameterization", "chord", "--json")
    assert r.exit_code == 0, r.output
    report = json.loads(r.stdout)
    assert report["n_control"] == 15 and report["order"] == 3
    assert report["parameterization"] == "chord" and report["smoothing"] == 0.01
    lib = least_squares("b-spline", read_points(data_file), 15, smoothing=0.01,
                        order=3, parameterization="chord")
    assert np.allclose(read_polygon(out)[0], lib.control)
    r = run("fit", "b-spline", "-i", str(data_file), "-o", str(out), "--control", "20",
            "--smoothing", "gcv")
    assert r.exit_code == 0 and "GCV smoothing" in r.output


def test_exact_interpolation_report(tmp_path) -> None:
    path = tmp_path / "sq.csv"
    path.write_text("x,y\n0,0\n1,0\n1,1\n0,1\n")
    r = run("fit", "b-spline", "-i", str(path), "-o", str(tmp_path / "c.csv"), "--exact",
            "--json")
    assert r.exit_code == 0, r.output
    report = json.loads(r.stdout)
    assert report["exact"] and report["control"][0] == ["-1/4", "-1/4"]


@pytest.mark.parametrize("args,needle", [
    (["--control", "61"], "exceeds the 60 data points"),
    (["--smoothing", "1"], "add --control N"),
    (["--control", "10", "--smoothing", "-1"], "--smoothing"),
    (["--interpolate", "--control", "5"], "exclude each other"),
    (["--open", "--boundary", "interior"], "--boundary"),
    (["--control", "10", "--lstsq"], "--lstsq"),
    (["--control", "10", "--order", "12"], "order"),
])
def test_errors_are_one_line_exit_2_and_write_nothing(data_file, tmp_path, args,
                                                      needle) -> None:
    out = tmp_path / "never.csv"
    r = run("fit", "b-spline", "-i", str(data_file), "-o", str(out), *args)
    assert r.exit_code == 2, r.output
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:") and needle in lines[0]
    assert not out.exists()


def test_bad_data_errors(tmp_path) -> None:
    nan = tmp_path / "nan.csv"
    nan.write_text("x,y\n0,0\n1,nan\n2,1\n3,0\n")
    dup = tmp_path / "dup.csv"
    dup.write_text("x,y\n0,0\n1,1\n1,1\n2,0\n3,1\n")
    short = tmp_path / "short.csv"
    short.write_text("x,y\n0,0\n1,1\n")
    out = tmp_path / "c.csv"
    for path, args in [(nan, []), (dup, ["--control", "4", "--parameterization", "chord"]),
                       (short, [])]:
        r = run("fit", "b-spline", "-i", str(path), "-o", str(out), *args)
        assert r.exit_code == 2 and r.output.startswith("error:"), r.output
        assert len(r.output.strip().splitlines()) == 1
        assert not out.exists()


def test_smoothing_beyond_the_exponent_cap_names_the_cap(tmp_path: Path) -> None:
    # review: "--smoothing must be a number >= 0 ..., got '1e100'" hid the parser's real limit
    import os
    import subprocess
    import sys

    out = tmp_path / "f.csv"
    done = subprocess.run([sys.executable, "-m", "subdiv", "fit", "b-spline", "-i", "star",
                           "-o", str(out), "--control", "5", "--smoothing", "1e100"],
                          capture_output=True, text=True, timeout=300,
                          env={**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)})
    line = done.stderr.strip().splitlines()[-1]
    assert done.returncode == 2 and line.startswith("error: --smoothing"), done.stderr
    assert "at most 64" in line and "1e64" in line and not out.exists()
