"""Closed stays closed: a curve subdiv writes is read back with the same closedness.

Every readable format x {open, closed} x {2-D, 3-D}: refine one level, write, read, refine
one more level; that equals two levels at once, and the command line's summary line says
the same closedness. Also: ``--open``/``--closed`` override what a file records, and files
of other tools (no record, loops of segments, Blender's one ``l`` per edge) read as their
format says.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

import subdiv
from subdiv.cli.main import main
from subdiv.core.errors import PointsFileError
from subdiv.data import split_closing_point
from subdiv.io import read_points, read_polygon, write_points

FORMATS = ("csv", "tsv", "json", "npy", "npz", "obj", "ply")
SCHEME = ("four-point", "-p", "w=1/16")
RNG = np.random.default_rng(20)
_t = np.linspace(0.0, 2 * np.pi, 9, endpoint=False)
POLYGONS = {  # control polygons whose ends differ, so "open" is not read as closed
    2: np.c_[np.cos(_t), 0.6 * np.sin(_t)] + 0.05 * RNG.normal(size=(9, 2)),
    3: np.c_[np.cos(_t), np.sin(_t), 0.3 * _t] + 0.05 * RNG.normal(size=(9, 3)),
}
SUMMARY = re.compile(r"wrote (\d+) points \(.*, (open|closed)\) to ")


def _refine(*args: str) -> tuple[int, str]:
    """Run ``subdiv refine`` (four-point w=1/16); the summary line's count and ends word."""
    result = CliRunner().invoke(main, ["refine", *SCHEME, *args])
    assert result.exit_code == 0, result.output
    found = SUMMARY.search(result.stderr)
    assert found, result.stderr
    return int(found.group(1)), found.group(2)


def _control_file(folder: Path, dims: int, closed: bool) -> Path:
    """The control polygon as a CSV file (closed: the first row repeated at the end)."""
    path = folder / "control.csv"
    write_points(path, POLYGONS[dims], closed=closed)
    return path


@pytest.mark.parametrize("dims", [2, 3])
@pytest.mark.parametrize("closed", [True, False], ids=["closed", "open"])
@pytest.mark.parametrize("fmt", FORMATS)
def test_cli_round_trip_keeps_closedness(tmp_path: Path, fmt: str, closed: bool,
                                         dims: int) -> None:
    control = _control_file(tmp_path, dims, closed)
    ends = "closed" if closed else "open"
    step1 = tmp_path / f"r1.{fmt}"
    count1, word1 = _refine("-i", str(control), "-k", "1", "-o", str(step1))
    assert word1 == ends
    count2, word2 = _refine("-i", str(step1), "-k", "1", "-o", str(tmp_path / "r2.npy"))
    assert word2 == ends  # read back from its own output with the same closedness
    direct_count, direct_word = _refine("-i", str(control), "-k", "2",
                                        "-o", str(tmp_path / "direct.npy"))
    assert (count2, word2) == (direct_count, direct_word)
    twice, twice_closed = read_polygon(tmp_path / "r2.npy")
    direct, direct_closed = read_polygon(tmp_path / "direct.npy")
    assert twice_closed is direct_closed is closed
    assert twice.shape == direct.shape == (count2, dims)
    np.testing.assert_allclose(twice, direct, rtol=0, atol=1e-12)
    if closed:
        assert count1 == 2 * len(POLYGONS[dims]) and count2 == 4 * len(POLYGONS[dims])


@pytest.mark.parametrize("dims", [2, 3])
@pytest.mark.parametrize("closed", [True, False], ids=["closed", "open"])
@pytest.mark.parametrize("fmt", FORMATS)
def test_api_round_trip_keeps_closedness(tmp_path: Path, fmt: str, closed: bool,
                                         dims: int) -> None:
    scheme = subdiv.scheme("four-point", w="1/16")
    once = subdiv.refine(scheme, POLYGONS[dims], 1, closed=closed)
    path = tmp_path / f"once.{fmt}"
    write_points(path, once, closed=closed)
    back, back_closed = read_polygon(path)
    assert back_closed is closed
    np.testing.assert_array_equal(back, once)
    twice = subdiv.refine(scheme, back, 1, closed=back_closed)
    np.testing.assert_allclose(twice, subdiv.refine(scheme, POLYGONS[dims], 2, closed=closed),
                               rtol=0, atol=1e-12)
    # read_points gives the closing rule's form in every format: the start repeated
    assert [len(p) for p in [read_points(path)]] == [len(once) + closed]
    rule_points, rule_closed = split_closing_point(read_points(path))
    assert rule_closed is closed
    np.testing.assert_array_equal(rule_points, once)


@pytest.mark.parametrize("fmt", ["json", "npy", "npz", "obj", "ply"])
def test_api_batch_round_trip(tmp_path: Path, fmt: str) -> None:
    batch = RNG.normal(size=(3, 6, 3))
    for closed in (True, False):
        path = tmp_path / f"batch-{closed}.{fmt}"
        write_points(path, batch, closed=closed)
        back, back_closed = read_polygon(path)
        assert back_closed is closed
        np.testing.assert_array_equal(back, batch)


def test_written_records_are_the_formats_own(tmp_path: Path) -> None:
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    for closed in (True, False):
        stem = tmp_path / ("closed" if closed else "open")
        for fmt in FORMATS:
            write_points(f"{stem}.{fmt}", square, closed=closed)
        rows = Path(f"{stem}.csv").read_text().splitlines()
        assert rows[1:] == ["0.0,0.0", "1.0,0.0", "1.0,1.0", "0.0,1.0"] + ["0.0,0.0"] * closed
        assert np.load(f"{stem}.npy").shape == (4 + closed, 2)
        assert Path(f"{stem}.json").read_text().rstrip().endswith(
            f'"closed": {"true" if closed else "false"}}}')
        with np.load(f"{stem}.npz") as saved:
            assert bool(saved["closed"]) is closed and saved["points"].shape == (4, 2)
        assert Path(f"{stem}.obj").read_text().splitlines()[-1] == \
            ("l 1 2 3 4 1" if closed else "l 1 2 3 4")
        ply = Path(f"{stem}.ply").read_text().splitlines()
        assert ply[-1] == ("3 0" if closed else "2 3")
    write_points(tmp_path / "plain.json", square)  # closed=None: nothing recorded
    assert '"closed"' not in (tmp_path / "plain.json").read_text()


@pytest.mark.parametrize("fmt", FORMATS)
def test_open_and_closed_override_the_file(tmp_path: Path, fmt: str) -> None:
    points = POLYGONS[2]
    n = len(points)
    closed_file, open_file = tmp_path / f"c.{fmt}", tmp_path / f"o.{fmt}"
    write_points(closed_file, points, closed=True)
    write_points(open_file, points, closed=False)
    # --open keeps the polyline the file describes, its return to the start included
    as_open, _ = read_polygon(closed_file, closed=False)
    np.testing.assert_array_equal(as_open, np.vstack([points, points[:1]]))
    count, word = _refine("-i", str(closed_file), "-k", "1", "--open",
                          "-o", str(tmp_path / "x.json"))
    assert word == "open"
    assert count == len(subdiv.refine(subdiv.scheme("four-point", w="1/16"), as_open, 1,
                                      closed=False))
    assert read_polygon(tmp_path / "x.json")[1] is False
    count, word = _refine("-i", str(open_file), "-k", "1", "--closed",
                          "-o", str(tmp_path / "x.csv"))
    assert (count, word) == (2 * n, "closed")
    back, back_closed = read_polygon(open_file, closed=True)
    assert back_closed and back.shape == (n, 2)


# files written by other tools -------------------------------------------------------------

VERTS = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"


@pytest.mark.parametrize(("text", "closed"), [
    (VERTS + "l 1 2 3 4\n", False),  # no repeated index: open
    (VERTS + "l 1 2 3 4 1\n", True),
    (VERTS + "l 3 4\nl 2 1\nl 2 3\nl 4 1\n", True),  # Blender: one l per edge, a loop
    (VERTS + "l 3 4\nl 2 1\nl 2 3\n", False),
    (VERTS + "v 0 0 0\n", True),  # no segments: the repeated-point rule
    (VERTS, False),
])
def test_obj_of_other_tools(tmp_path: Path, text: str, closed: bool) -> None:
    path = tmp_path / "other.obj"
    path.write_text(text)
    points, found = read_polygon(path)
    assert found is closed and points.shape == (4, 3)


def test_obj_mixing_closed_and_open_polylines_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "mixed.obj"
    path.write_text(VERTS + "v 5 0 0\nv 6 0 0\nv 6 1 0\nv 5 1 0\nl 1 2 3 4 1\nl 5 6 7 8\n")
    with pytest.raises(PointsFileError, match="1 of 2 polylines are closed"):
        read_polygon(path)


def _ascii_ply(edges: list[tuple[int, int]]) -> str:
    head = ["ply", "format ascii 1.0", "comment made by hand", "element vertex 4",
            "property float x", "property float y", "property float z"]
    if edges:
        head += [f"element edge {len(edges)}", "property int vertex1", "property int vertex2"]
    body = ["0 0 0", "1 0 0", "1 1 0", "0 1 0"] + [f"{a} {b}" for a, b in edges]
    return "\n".join([*head, "end_header", *body]) + "\n"


@pytest.mark.parametrize(("edges", "closed"), [
    ([(2, 3), (0, 1), (3, 0), (1, 2)], True),  # a cycle, in any order
    ([(0, 1), (1, 2), (2, 3)], False),
    ([], False),  # vertices only, no repeat: open
])
def test_ply_of_other_tools(tmp_path: Path, edges: list[tuple[int, int]],
                            closed: bool) -> None:
    path = tmp_path / "other.ply"
    path.write_text(_ascii_ply(edges))
    points, found = read_polygon(path)
    assert found is closed and points.shape == (4, 3)
    count, word = _refine("-i", str(path), "-k", "1", "-o", str(tmp_path / "r.csv"))
    assert count == (8 if closed else 7)
    assert word == ("closed" if closed else "open")


@pytest.mark.parametrize(("text", "closed", "count"), [
    ("[[0, 0], [1, 0], [1, 1], [0, 0]]", True, 3),  # no field: the repeated-point rule
    ("[[0, 0], [1, 0], [1, 1]]", False, 3),
    ('{"points": [[0, 0], [1, 0], [1, 1], [0, 0]]}', True, 3),
    ('{"points": [[0, 0], [1, 0], [1, 1]], "closed": true}', True, 3),
    ('{"points": [[0, 0], [1, 0], [1, 1], [0, 0]], "closed": true}', True, 3),  # both
    ('{"points": [[0, 0], [1, 0], [1, 1], [0, 0]], "closed": false}', False, 4),
])
def test_json_of_other_tools(tmp_path: Path, text: str, closed: bool, count: int) -> None:
    path = tmp_path / "other.json"
    path.write_text(text)
    points, found = read_polygon(path)
    assert found is closed and points.shape == (count, 2)


def test_npz_of_other_tools_and_bad_flags(tmp_path: Path) -> None:
    square = np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]])
    np.savez(tmp_path / "plain.npz", square)  # no flag: the repeated-point rule
    assert read_polygon(tmp_path / "plain.npz")[1] is False
    np.savez(tmp_path / "rule.npz", np.vstack([square, square[:1]]))
    assert read_polygon(tmp_path / "rule.npz")[1] is True
    np.savez(tmp_path / "first.npz", closed=np.array(1), pts=square)  # flag first, 0/1 int
    points, found = read_polygon(tmp_path / "first.npz")
    assert found is True and points.shape == (4, 2)
    np.savez(tmp_path / "bad.npz", points=square, closed=np.array([1, 0]))
    with pytest.raises(PointsFileError, match="'closed' array must hold one true/false"):
        read_polygon(tmp_path / "bad.npz")


def test_bad_json_flag_is_one_line_naming_it(tmp_path: Path) -> None:
    path = tmp_path / "bad.json"
    path.write_text('{"points": [[0, 0], [1, 0], [1, 1]], "closed": "yes"}')
    with pytest.raises(PointsFileError, match='"closed" must be true or false'):
        read_polygon(path)
    result = CliRunner().invoke(main, ["refine", *SCHEME, "-i", str(path), "-k", "1"])
    assert result.exit_code == 2 and len(result.stderr.strip().splitlines()) == 1
    assert '"closed" must be true or false' in result.stderr


# closed=True given points whose last repeats the first ------------------------------------

SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])


@pytest.mark.parametrize("fmt", [*FORMATS, "svg"])
def test_a_given_closing_repeat_is_written_once_in_every_format(tmp_path: Path,
                                                                fmt: str) -> None:
    # closed=True: the points are the vertices, so a repeated last point is the closing
    # repeat; every format writes what the vertices alone give and reads back 4 vertices
    repeated, plain = tmp_path / f"repeated.{fmt}", tmp_path / f"plain.{fmt}"
    write_points(repeated, np.vstack([SQUARE, SQUARE[:1]]), closed=True)
    write_points(plain, SQUARE, closed=True)
    if fmt != "npz":  # a zip member records its write time
        assert repeated.read_bytes() == plain.read_bytes()
    if fmt == "svg":
        return
    back, back_closed = read_polygon(repeated)
    assert back_closed is True
    np.testing.assert_array_equal(back, SQUARE)


@pytest.mark.parametrize("fmt", ["csv", "json", "npz"])
def test_the_closing_repeats_parameter_goes_with_it(tmp_path: Path, fmt: str) -> None:
    path = tmp_path / f"p.{fmt}"
    write_points(path, np.vstack([SQUARE, SQUARE[:1]]), closed=True,
                 parameters=np.array([0.0, 0.25, 0.5, 0.75, 1.0]))
    plain = tmp_path / f"plain.{fmt}"
    write_points(plain, SQUARE, closed=True, parameters=np.array([0.0, 0.25, 0.5, 0.75]))
    if fmt == "npz":
        with np.load(path) as a, np.load(plain) as b:
            assert sorted(a.files) == sorted(b.files)
            for key in a.files:
                np.testing.assert_array_equal(a[key], b[key])
    else:
        assert path.read_bytes() == plain.read_bytes()


@pytest.mark.parametrize("fmt", ["json", "npy", "npz", "obj", "ply"])
def test_a_batch_drops_the_repeat_only_when_every_curve_has_it(tmp_path: Path,
                                                               fmt: str) -> None:
    batch = RNG.normal(size=(3, 5, 2))
    path = tmp_path / f"b.{fmt}"
    write_points(path, np.concatenate([batch, batch[:, :1]], axis=1), closed=True)
    back, back_closed = read_polygon(path)
    assert back_closed is True
    np.testing.assert_array_equal(back, batch)
    # one curve that does not return to its start: every given point is a vertex
    mixed = np.concatenate([batch, batch[:, :1]], axis=1)
    mixed[1, -1] += 1.0
    write_points(path, mixed, closed=True)
    back, back_closed = read_polygon(path)
    assert back_closed is True
    np.testing.assert_array_equal(back, mixed)


@pytest.mark.parametrize("fmt", ["json", "npz", "obj", "ply"])
def test_an_explicitly_open_polyline_keeps_its_return_to_the_start(tmp_path: Path,
                                                                   fmt: str) -> None:
    # closed=False: nothing is dropped; the polyline ends where it began
    loop = np.vstack([SQUARE, SQUARE[:1]])
    path = tmp_path / f"o.{fmt}"
    write_points(path, loop, closed=False)
    back, back_closed = read_polygon(path)
    assert back_closed is False
    np.testing.assert_array_equal(back, loop)
