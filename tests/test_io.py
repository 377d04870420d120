"""Tests of reading and writing control polygons, including atomic writes."""

from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np
import pytest

from subdiv.core.errors import InvalidPointsError, PointsFileError
from subdiv.io.points import read_points, render_svg, write_points

P = np.array([[0.0, 0.0], [1.5, -2.0], [3.25, 1e-7], [4.0, 2.0]])


@pytest.mark.parametrize("suffix", ["csv", "tsv", "json", "npy"])
def test_round_trip(tmp_path: Path, suffix: str) -> None:
    path = tmp_path / f"p.{suffix}"
    write_points(path, P)
    np.testing.assert_array_equal(read_points(path), P)


def test_batches_round_trip_through_json_and_npy(tmp_path: Path) -> None:
    batch = np.stack([P, P + 1])
    for suffix in ("json", "npy"):
        path = tmp_path / f"b.{suffix}"
        write_points(path, batch)
        np.testing.assert_array_equal(read_points(path), batch)
    with pytest.raises(PointsFileError, match="batch"):
        write_points(tmp_path / "b.csv", batch)


def test_header_whitespace_comments(tmp_path: Path) -> None:
    path = tmp_path / "p.txt"
    path.write_text("# a comment\nx y\n0 0\n1 2\n\n3 4\n")
    np.testing.assert_array_equal(read_points(path), [[0, 0], [1, 2], [3, 4]])


def test_json_object_form_and_stdin() -> None:
    text = json.dumps({"points": P.tolist()})
    np.testing.assert_array_equal(read_points("-", stdin=io.StringIO(text)), P)
    np.testing.assert_array_equal(read_points("-", stdin=io.StringIO("1,2\n3,4\n")),
                                  [[1, 2], [3, 4]])


@pytest.mark.parametrize(
    ("name", "content", "error", "message"),
    [
        ("ragged.csv", "0,0\n1,2,3\n", PointsFileError, "line 2 has 3 values"),
        ("words.csv", "x,y\n1,2\nthree,4\n", PointsFileError, "line 3"),
        ("empty.csv", "x,y\n", PointsFileError, "no points"),
        ("nan.csv", "0,0\nnan,1\n", InvalidPointsError, "NaN"),
        ("bad.json", "[[0, 0], [1", PointsFileError, "invalid JSON"),
        ("ragged.json", "[[0, 0], [1]]", PointsFileError, "ragged"),
        ("inf.json", "[[0, Infinity], [1, 2]]", PointsFileError, "invalid JSON"),
        ("obj.json", '{"pts": []}', PointsFileError, "'points' key"),
        ("p.xyz", "0,0\n", PointsFileError, "unknown format"),
    ],
)
def test_malformed_files(tmp_path: Path, name: str, content: str, error: type,
                         message: str) -> None:
    path = tmp_path / name
    path.write_text(content)
    with pytest.raises(error, match=message):
        read_points(path)


def test_bad_npy_and_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "p.npy"
    path.write_bytes(b"not numpy")
    with pytest.raises(PointsFileError, match="npy"):
        read_points(path)
    with pytest.raises(PointsFileError, match="cannot read"):
        read_points(tmp_path / "missing.csv")


def test_write_is_atomic(tmp_path: Path) -> None:
    target = tmp_path / "out.json"
    target.write_text("precious")
    with pytest.raises(InvalidPointsError):
        write_points(target, np.array([[0.0, np.nan]]))
    assert target.read_text() == "precious"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]  # no temp file left
    with pytest.raises(PointsFileError, match="does not exist"):
        write_points(tmp_path / "no" / "such.csv", P)


def test_csv_parameters_column(tmp_path: Path) -> None:
    path = tmp_path / "p.csv"
    write_points(path, P, parameters=np.arange(4.0))
    lines = path.read_text().splitlines()
    assert lines[0] == "t,x,y"
    assert lines[2].startswith("1.0,1.5,-2.0")


def test_svg_draws_curve_and_control_polygon() -> None:
    svg = render_svg(P, control=P[::2], closed=False)
    assert svg.count("<polyline") == 2
    assert svg.count("<circle") == 2
    assert svg.strip().endswith("</svg>")
    assert "<polygon" in render_svg(P, closed=True)


def test_column_names(tmp_path: Path) -> None:
    path = tmp_path / "p.csv"
    write_points(path, P, columns=["u", "v"])
    assert path.read_text().splitlines()[0] == "u,v"
    with pytest.raises(PointsFileError, match="column names"):
        write_points(path, P, columns=["u"])


def test_npy_checked_while_written_matches_np_save_and_refuses_nan_late(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from subdiv.io import points as points_module

    monkeypatch.setattr(points_module, "CHUNK_BYTES", 64)  # many chunks on a small array
    pts = np.random.default_rng(3).normal(size=(100, 3))
    for arr in (pts, pts.reshape(4, 25, 3), pts[:1]):
        write_points(tmp_path / "ours.npy", arr)
        np.save(tmp_path / "numpy.npy", arr)
        assert (tmp_path / "ours.npy").read_bytes() == (tmp_path / "numpy.npy").read_bytes()
    target = tmp_path / "old.npy"
    target.write_bytes(b"the old output")
    late = pts.copy()
    late[-1, 2] = np.nan  # in the last chunk: several chunks are out before it is seen
    with pytest.raises(InvalidPointsError, match="NaN or infinite"):
        write_points(target, late)
    assert target.read_bytes() == b"the old output"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["numpy.npy", "old.npy", "ours.npy"]
    write_points(target, late, allow_nan=True)  # NaN allowed on request, inf never
    assert np.isnan(np.load(target)[-1, 2])
    late[-1, 2] = np.inf
    with pytest.raises(InvalidPointsError):
        write_points(target, late, allow_nan=True)


def test_npy_to_a_stream_is_checked_before_anything_is_written(tmp_path: Path) -> None:
    class Binary(io.BytesIO):
        def isatty(self) -> bool:
            return False

    sink = Binary()
    bad = np.zeros((10, 2))
    bad[9, 1] = np.inf
    with pytest.raises(InvalidPointsError):
        write_points("-", bad, fmt="npy", stdout=sink)
    assert sink.getvalue() == b""


def test_svg_of_3d_points_says_what_it_leaves_out() -> None:
    from subdiv.io.points import svg_projection_note

    helix = np.column_stack([np.cos(np.arange(6)), np.sin(np.arange(6)), np.arange(6.0)])
    svg = render_svg(helix, control=helix, closed=False)
    note = svg_projection_note(3)
    assert f"<desc>{note}</desc>" in svg and f">{note}</text>" in svg
    four = render_svg(np.hstack([helix, helix[:, :1]]), closed=False)
    assert "x2..x3 are not drawn" in four
    plain = render_svg(helix[:, :2], closed=False)
    assert "<desc>" not in plain and "<text" not in plain
    assert svg_projection_note(2) is None and svg_projection_note(1) is None


def test_column_names_come_from_a_header_row_only(tmp_path: Path) -> None:
    from subdiv.io import column_names

    (tmp_path / "h.csv").write_text("# measured\ntime,\"height\"\n0,1\n1,3\n")
    (tmp_path / "n.csv").write_text("0,1\n1,3\n")
    (tmp_path / "h.tsv").write_text("a\tb\tc\n1\t2\t3\n")
    assert column_names(tmp_path / "h.csv") == ["time", "height"]
    assert column_names(tmp_path / "n.csv") is None
    assert column_names(tmp_path / "h.tsv") == ["a", "b", "c"]
    np.save(tmp_path / "p.npy", P)
    assert column_names(tmp_path / "p.npy") is None and column_names("-") is None
    with pytest.raises(PointsFileError, match="cannot read"):
        column_names(tmp_path / "missing.csv")


def test_refine_keeps_the_input_header(tmp_path: Path) -> None:
    from click.testing import CliRunner

    from subdiv.cli.main import main

    source = tmp_path / "four.csv"
    source.write_text("a,b,c,d\n0,0,0,0\n1,0,1,2\n1,1,0,3\n0,1,1,1\n")
    runner = CliRunner()
    result = runner.invoke(main, ["refine", "four-point", "-i", str(source), "-k", "1",
                                  "--parameters", "-o", str(tmp_path / "out.csv")])
    assert result.exit_code == 0, result.output
    lines = (tmp_path / "out.csv").read_text().splitlines()
    assert lines[0] == "t,a,b,c,d" and len(lines) == 8
    plain = tmp_path / "plain.csv"
    plain.write_text("0,0,0,0\n1,0,1,2\n1,1,0,3\n0,1,1,1\n")
    result = runner.invoke(main, ["refine", "four-point", "-i", str(plain), "-k", "1",
                                  "-o", str(tmp_path / "out2.csv")])
    assert (tmp_path / "out2.csv").read_text().splitlines()[0] == "x0,x1,x2,x3"


def test_the_parameter_column_does_not_repeat_a_coordinate_name() -> None:
    out = io.StringIO()
    write_points("-", P[:2], stdout=out, columns=["t", "x"], parameters=[0.0, 0.5])
    assert out.getvalue().splitlines()[0] == "parameter,t,x"
    out = io.StringIO()
    write_points("-", P[:2], stdout=out, parameters=[0.0, 0.5])
    assert out.getvalue().splitlines()[0] == "t,x,y"
