"""OBJ, PLY and .npz polylines; standard input and output; format detection."""

from __future__ import annotations

import io
import struct
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from subdiv.cli.main import main
from subdiv.core.errors import PointsFileError
from subdiv.io import read_points, read_polygon, write_points
from subdiv.io.meshes import chains

RNG = np.random.default_rng(11)
CURVE2 = RNG.normal(size=(7, 2))
CURVE3 = RNG.normal(size=(9, 3))
BATCH = RNG.normal(size=(3, 5, 3))


@pytest.mark.parametrize("suffix", ["obj", "ply", "npz", "npy", "json"])
@pytest.mark.parametrize("points", [CURVE2, CURVE3, BATCH], ids=["2d", "3d", "batch"])
@pytest.mark.parametrize("closed", [True, False])
def test_round_trip(tmp_path: Path, suffix: str, points: np.ndarray, closed: bool) -> None:
    path = tmp_path / f"c.{suffix}"
    write_points(path, points, closed=closed)
    back, back_closed = read_polygon(path)
    np.testing.assert_array_equal(back, points)
    assert back_closed is closed
    # read_points gives a closed curve with its first point repeated, in every format
    expected = np.concatenate([points, points[..., :1, :]], axis=-2) if closed else points
    np.testing.assert_array_equal(read_points(path), expected)


def test_obj_text_follows_the_spec(tmp_path: Path) -> None:
    path = tmp_path / "c.obj"
    write_points(path, np.array([[0.0, 0.5, 1.0], [2.0, 3.0, 4.0], [5.0, 6.0, 7.5]]),
                 closed=True)
    lines = [ln for ln in path.read_text().splitlines() if not ln.startswith("#")]
    assert lines == ["v 0.0 0.5 1.0", "v 2.0 3.0 4.0", "v 5.0 6.0 7.5", "l 1 2 3 1"]
    write_points(path, CURVE2[:3], closed=False)
    text = path.read_text()
    assert "# subdiv: 2-D" in text and text.rstrip().endswith("l 1 2 3")
    assert all(ln.endswith(" 0") for ln in text.splitlines() if ln.startswith("v "))


def test_obj_from_other_writers(tmp_path: Path) -> None:
    """Blender writes one 'l' per edge, in any direction; negative and v/vt indices."""
    path = tmp_path / "b.obj"
    path.write_text("o curve\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                    "l 3 4\nl 2 1\nl 2 3\nvt 0 0\n")
    np.testing.assert_array_equal(read_points(path),
                                  [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
    path.write_text("v 0 0 0\nv 1 0 0\nv 2 0 0\nl -3/1 -2/2 -1/3\n")
    assert read_points(path).shape == (3, 3)
    path.write_text("v 0 0 1\nv 1 0 1\nv 5 5 1\n")  # no 'l': the vertices in order
    assert read_points(path).tolist() == [[0, 0, 1], [1, 0, 1], [5, 5, 1]]


@pytest.mark.parametrize(("text", "message"), [
    ("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nl 1 2\nl 1 3\nl 1 4\n", "on 3 segments"),
    ("v 0 0 0\nv 1 0 0\nl 1 5\n", "vertex 5, but there are 2"),
    ("v 0 0 0\nv 1 0 0\nl 1 0\n", "refers to no vertex"),
    ("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n", "faces but no polyline"),
    ("v 0 0 x\n", "not a vertex"),
    ("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 9 9 9\nl 1 2 3\n", "vertex 4 is on no segment"),
    ("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 3 3\nv 4 4 4\nl 1 2 3\nl 4 5\n", "different lengths"),
])
def test_obj_errors(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "e.obj"
    path.write_text(text)
    with pytest.raises(PointsFileError, match=message):
        read_points(path)


def test_ply_text_follows_the_spec(tmp_path: Path) -> None:
    path = tmp_path / "c.ply"
    write_points(path, np.array([[0.0, 1.0], [2.0, 3.0], [4.0, 5.0]]), closed=True)
    lines = path.read_text().splitlines()
    assert lines[:2] == ["ply", "format ascii 1.0"]
    assert "element vertex 3" in lines and "element edge 3" in lines
    assert "property double z" not in lines
    body = lines[lines.index("end_header") + 1:]
    assert body == ["0.0 1.0", "2.0 3.0", "4.0 5.0", "0 1", "1 2", "2 0"]


def _binary_ply(order: str, vertices: np.ndarray, edges: np.ndarray) -> bytes:
    fmt = "binary_little_endian" if order == "<" else "binary_big_endian"
    header = (f"ply\nformat {fmt} 1.0\nelement vertex {len(vertices)}\nproperty float x\n"
              "property float y\nproperty float z\nproperty uchar red\n"
              f"element edge {len(edges)}\nproperty int vertex1\nproperty int vertex2\n"
              "element face 0\nproperty list uchar int vertex_indices\nend_header\n")
    body = b"".join(struct.pack(order + "fffB", *v, 7) for v in vertices.tolist())
    body += b"".join(struct.pack(order + "ii", *e) for e in edges.tolist())
    return header.encode() + body


@pytest.mark.parametrize("order", ["<", ">"])
def test_binary_ply_read(tmp_path: Path, order: str) -> None:
    vertices = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 1]], dtype=np.float32)
    path = tmp_path / "b.ply"
    path.write_bytes(_binary_ply(order, vertices, np.array([[0, 1], [1, 2], [2, 3]])))
    np.testing.assert_array_equal(read_points(path), vertices.astype(np.float64))
    path.write_bytes(_binary_ply(order, vertices, np.array([[0, 1]]))[:-2])
    with pytest.raises(PointsFileError):
        read_points(path)


def test_ply_header_claiming_more_than_the_file(tmp_path: Path) -> None:
    raw = _binary_ply("<", np.zeros((2, 3)), np.array([[0, 1]]))
    path = tmp_path / "h.ply"
    path.write_bytes(raw.replace(b"element vertex 2", b"element vertex 100000000000"))
    with pytest.raises(PointsFileError, match="claims 100,000,000,000 vertex"):
        read_points(path)
    path.write_text("ply\nformat ascii 1.0\nelement vertex 100000000000\nproperty float x\n"
                    "property float y\nend_header\n0 0\n")
    with pytest.raises(PointsFileError, match="ends before"):
        read_points(path)


def test_chains_orders() -> None:
    cycle = chains(4, np.array([[0, 1], [1, 2], [2, 3], [3, 0]]), "x")
    assert [c.tolist() for c in cycle] == [[0, 1, 2, 3]]
    two = chains(6, np.array([[3, 4], [4, 5], [0, 1], [1, 2]]), "x")
    assert [c.tolist() for c in two] == [[0, 1, 2], [3, 4, 5]]


def test_npz_named_and_first_array(tmp_path: Path) -> None:
    path = tmp_path / "a.npz"
    np.savez(path, first=CURVE2, second=CURVE3)
    np.testing.assert_array_equal(read_points(path), CURVE2)
    np.testing.assert_array_equal(read_points(path, key="second"), CURVE3)
    np.testing.assert_array_equal(read_points(f"{path}:second"), CURVE3)
    with pytest.raises(PointsFileError, match=r"no array 'third'.*first, second"):
        read_points(path, key="third")
    write_points(tmp_path / "w.npz", CURVE2, parameters=np.arange(7.0))
    with np.load(tmp_path / "w.npz") as saved:
        assert sorted(saved.files) == ["parameters", "points"]
        np.testing.assert_array_equal(saved["parameters"], np.arange(7.0))
    (tmp_path / "bad.npz").write_bytes(b"PK\x03\x04 not really")
    with pytest.raises(PointsFileError, match="npz"):
        read_points(tmp_path / "bad.npz")


def test_stdin_sniffs_binary_and_text_formats(tmp_path: Path) -> None:
    for suffix in ("npy", "npz", "ply", "obj", "json", "csv"):
        path = tmp_path / f"p.{suffix}"
        write_points(path, CURVE3)
        stream = io.TextIOWrapper(io.BufferedReader(io.BytesIO(path.read_bytes())))
        np.testing.assert_array_equal(read_points("-", stdin=stream), CURVE3)


@pytest.mark.parametrize("suffix", ["csv", "json", "obj", "ply", "npy", "npz"])
def test_cli_reads_stdin_and_writes_stdout(tmp_path: Path, suffix: str) -> None:
    source = tmp_path / f"in.{suffix}"
    write_points(source, CURVE2)
    out_format = "npy" if suffix in ("npy", "npz") else suffix
    result = CliRunner().invoke(main, ["refine", "chaikin", "-k", "1", "-i", "-", "--open",
                                       "--format", out_format], input=source.read_bytes())
    assert result.exit_code == 0, result.output
    (tmp_path / f"out.{out_format}").write_bytes(result.stdout_bytes)
    refined = read_points(tmp_path / f"out.{out_format}")
    assert refined.ndim == 2 and refined.shape[1] == 2
    expected = CliRunner().invoke(main, ["refine", "chaikin", "-k", "1", "-i", str(source),
                                         "--open", "-o", str(tmp_path / "e.npy")])
    assert expected.exit_code == 0
    np.testing.assert_array_equal(refined, read_points(tmp_path / "e.npy"))


@pytest.mark.parametrize("command", [["limit", "chaikin"], ["shape", "b-spline"]])
def test_other_commands_read_stdin(command: list[str]) -> None:
    data = "0,0\n1,1\n2,4\n3,9\n4,16\n"
    result = CliRunner().invoke(main, [*command, "-i", "-"], input=data)
    assert result.exit_code == 0, result.output
