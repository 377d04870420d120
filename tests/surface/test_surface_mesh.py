"""Mesh files read back with meshio and trimesh (the libraries, not our code) and compared
with the grid, the faces and the normals; net files (.npy, grid CSV) round trip; bad input
names the problem and leaves no file."""

from __future__ import annotations

import os

import meshio
import numpy as np
import pytest
import trimesh

from subdiv.surface import (
    MeshError,
    NetError,
    grid_faces,
    read_net,
    refine,
    torus_net,
    vertex_normals,
    write_mesh,
    write_net,
)

CLOSED = {"torus": (True, True), "cylinder": (True, False), "patch": (False, False)}


def grid(kind: str) -> np.ndarray:
    net = torus_net(8, 6)
    if kind == "patch":
        net = net[:5, :4]
    return refine("b-spline", net, levels=2, closed=CLOSED[kind])


def expected_face_count(shape, closed) -> int:
    rows = shape[0] if closed[0] else shape[0] - 1
    cols = shape[1] if closed[1] else shape[1] - 1
    return rows * cols


def only_mesh(path: str) -> trimesh.Trimesh:
    loaded = trimesh.load(path, process=False)
    return next(iter(loaded.geometry.values())) if hasattr(loaded, "geometry") else loaded


@pytest.mark.parametrize("kind", list(CLOSED))
@pytest.mark.parametrize(("fmt", "tol"), [("obj", 1e-7), ("ply", 1e-6), ("glb", 1e-6)])
def test_triangles_with_normals_read_back_by_trimesh(tmp_path, kind, fmt, tol) -> None:
    g = grid(kind)
    path = str(tmp_path / f"s.{fmt}")
    info = write_mesh(path, g, closed=CLOSED[kind])
    mesh = only_mesh(path)
    np.testing.assert_allclose(mesh.vertices, g.reshape(-1, 3), atol=tol)
    assert info["faces"] == 2 * expected_face_count(g.shape, CLOSED[kind])
    np.testing.assert_array_equal(mesh.faces, grid_faces(g.shape[:2], CLOSED[kind], "triangle"))
    assert "vertex_normals" in mesh._cache.cache  # read from the file, not recomputed
    np.testing.assert_allclose(mesh.vertex_normals, vertex_normals(g, CLOSED[kind]), atol=tol)


@pytest.mark.parametrize("kind", list(CLOSED))
def test_stl_facets_and_their_normals(tmp_path, kind) -> None:
    g = grid(kind)
    path = str(tmp_path / "s.stl")
    write_mesh(path, g, closed=CLOSED[kind])
    mesh = trimesh.load(path, process=False)
    tri = grid_faces(g.shape[:2], CLOSED[kind], "triangle")
    corners = g.reshape(-1, 3)[tri]
    np.testing.assert_allclose(mesh.vertices[mesh.faces], corners, atol=1e-6)
    normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    np.testing.assert_allclose(mesh.face_normals, normal, atol=1e-5)


@pytest.mark.parametrize("fmt", ["obj", "ply"])
def test_quads_with_normals_read_back_by_meshio(tmp_path, fmt) -> None:
    g = grid("cylinder")
    path = str(tmp_path / f"q.{fmt}")
    write_mesh(path, g, closed=CLOSED["cylinder"], faces="quad")
    mesh = meshio.read(path)
    np.testing.assert_allclose(mesh.points, g.reshape(-1, 3), atol=1e-6)
    np.testing.assert_array_equal(mesh.cells_dict["quad"],
                                  grid_faces(g.shape[:2], CLOSED["cylinder"], "quad"))
    data = mesh.point_data
    normals = (data["obj:vn"] if fmt == "obj" else
               np.column_stack([data["nx"], data["ny"], data["nz"]]))
    np.testing.assert_allclose(normals, vertex_normals(g, CLOSED["cylinder"]), atol=1e-6)


def test_normals_are_oriented_like_the_limit_normals() -> None:
    from subdiv.surface import limit_surface

    def outward(points: np.ndarray) -> np.ndarray:
        """From the tube's centre circle (radius 2 in the xy-plane) to the point."""
        centre = points.copy()
        centre[..., :2] *= 2.0 / np.linalg.norm(points[..., :2], axis=-1, keepdims=True)
        centre[..., 2] = 0.0
        return points - centre

    net = torus_net(8, 6)
    g = refine("b-spline", net, levels=3)
    mesh_side = np.sign(np.sum(vertex_normals(g, True).reshape(g.shape) * outward(g), -1))
    lim = limit_surface("b-spline", net)
    limit_side = np.sign(np.sum(lim.unit_normals() * outward(lim.points.astype(float)), -1))
    assert abs(mesh_side.mean()) == 1 and abs(limit_side.mean()) == 1  # one side everywhere
    assert mesh_side.mean() == limit_side.mean()


def test_given_normals_and_2d_grids(tmp_path) -> None:
    i, j = np.meshgrid(np.arange(3.0), np.arange(4.0), indexing="ij")
    flat = np.stack([i, j], axis=-1)
    normals = np.zeros((3, 4, 3))
    normals[..., 2] = -1.0
    path = str(tmp_path / "f.obj")
    write_mesh(path, flat, normals=normals)
    mesh = only_mesh(path)
    np.testing.assert_allclose(mesh.vertices[:, 2], 0.0)
    np.testing.assert_allclose(mesh.vertex_normals, normals.reshape(-1, 3))


def test_bad_requests_raise_and_leave_no_file(tmp_path) -> None:
    g = grid("patch")
    for name, kwargs, message in [
        ("a.stl", {"faces": "quad"}, "triangles only"),
        ("a.glb", {"faces": "quad"}, "triangles only"),
        ("a.xyz", {}, "unknown mesh format"),
        ("a.obj", {"faces": "hexagon"}, "face kind"),
        ("a.obj", {"normals": np.zeros((2, 2, 3))}, "normals"),
    ]:
        with pytest.raises((MeshError, NetError), match=message):
            write_mesh(str(tmp_path / name), g, **kwargs)
    with pytest.raises(NetError, match="shape"):
        write_mesh(str(tmp_path / "b.obj"), np.zeros((3, 3, 4)))
    (tmp_path / "dir.obj").mkdir()
    with pytest.raises(MeshError, match="folder"):
        write_mesh(str(tmp_path / "dir.obj"), g)
    assert sorted(os.listdir(tmp_path)) == ["dir.obj"]


def test_net_files_round_trip(tmp_path) -> None:
    net = torus_net(5, 4) + 1e-3 * np.random.default_rng(0).normal(size=(5, 4, 3))
    for name in ["n.npy", "n.csv"]:
        write_net(str(tmp_path / name), net)
        np.testing.assert_array_equal(read_net(str(tmp_path / name)), net)


def test_net_csv_writes_the_shortest_round_trip_decimals(tmp_path) -> None:
    """Each coordinate as Python's repr (the shortest text that reads back to the same
    float), as the curve writers do; 17 digits (0.57629734082637596) were written before."""
    net = torus_net(5, 4) + 1e-3 * np.random.default_rng(0).normal(size=(5, 4, 3))
    write_net(str(tmp_path / "n.csv"), net)
    lines = (tmp_path / "n.csv").read_text().splitlines()
    assert lines[0] == "i,j,x,y,z" and len(lines) == 1 + 5 * 4
    for line in lines[1:]:
        i, j, *xyz = line.split(",")
        assert xyz == [repr(float(v)) for v in net[int(i), int(j)]], line


def test_grid_csv_any_order_whitespace_and_comments(tmp_path) -> None:
    path = tmp_path / "g.txt"
    path.write_text("# a 2 x 3 net of 2-D points\n1 2 5 6\n0 0 0 0\n0 1 0 1\n0 2 0 2\n"
                    "1 0 1 0\n1 1 1 1\n")
    net = read_net(str(path))
    assert net.shape == (2, 3, 2) and net[1, 2].tolist() == [5.0, 6.0]


@pytest.mark.parametrize(("text", "message"), [
    ("i,j,x\n0,0,1\n0,1,1\n1,1,1\n", "missing"),
    ("0,0,1\n0,0,2\n", "twice"),
    ("0,0,1,2\n0,1,1\n", "coordinates"),
    ("0,0.5,1\n", "integers"),
    ("0,0\n", "at least one coordinate"),
    ("i,j,x\n0,0,abc\n", "line 2"),
    ("# nothing\n", "no grid lines"),
])
def test_bad_grid_csv_names_the_problem(tmp_path, text, message) -> None:
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(MeshError, match=message):
        read_net(str(path))


def test_bad_net_files(tmp_path) -> None:
    np.save(tmp_path / "flat.npy", np.zeros((4, 3)))
    with pytest.raises(NetError, match="shape"):
        read_net(str(tmp_path / "flat.npy"))
    with pytest.raises(MeshError, match="cannot read"):
        read_net(str(tmp_path / "missing.npy"))
    with pytest.raises(MeshError, match="unknown net format"):
        read_net(str(tmp_path / "net.obj"))


def test_a_failing_writer_leaves_the_old_file_untouched(tmp_path, monkeypatch) -> None:
    target = tmp_path / "keep.ply"
    target.write_text("old")

    def broken_export(self, path, **kwargs):
        with open(path, "w") as handle:
            handle.write("partial")
        raise OSError("disk full")

    monkeypatch.setattr(trimesh.Trimesh, "export", broken_export)
    with pytest.raises(OSError, match="disk full"):
        write_mesh(str(target), grid("patch"))
    assert target.read_text() == "old" and sorted(os.listdir(tmp_path)) == ["keep.ply"]


def test_a_streamed_obj_failing_half_way_leaves_the_old_file(tmp_path, monkeypatch) -> None:
    from subdiv.core.errors import PointsFileError
    from subdiv.surface import mesh as mesh_module

    target = tmp_path / "keep.obj"
    target.write_text("old")
    calls = []
    real = mesh_module.format_rows

    def fail_on_faces(block, *args, **kwargs):
        calls.append(block.shape)
        if len(calls) == 3:  # v and vn are out; the faces fail
            raise OSError("disk full")
        return real(block, *args, **kwargs)

    monkeypatch.setattr(mesh_module, "format_rows", fail_on_faces)
    with pytest.raises(PointsFileError, match=r"cannot write .*disk full"):
        write_mesh(str(target), grid("patch"))
    assert target.read_text() == "old" and sorted(os.listdir(tmp_path)) == ["keep.obj"]


def test_obj_is_streamed_in_chunks_with_exact_coordinates(tmp_path, monkeypatch) -> None:
    from subdiv.core import floattext

    monkeypatch.setattr(floattext, "CHUNK_BYTES", 2048)  # many chunks on a small grid
    g = grid("torus") * (1 / 3)  # coordinates with 16-17 significant digits
    path = tmp_path / "t.obj"
    info = write_mesh(str(path), g, closed=CLOSED["torus"], faces="quad")
    lines = path.read_text().splitlines()
    coords = np.array([[float(x) for x in ln.split()[1:]] for ln in lines if ln[:2] == "v "])
    np.testing.assert_array_equal(coords, g.reshape(-1, 3))  # shortest repr round-trips
    faces = [ln for ln in lines if ln.startswith("f ")]
    assert len(faces) == info["faces"] and all(len(f.split()) == 5 for f in faces)
    first = grid_faces(g.shape[:2], CLOSED["torus"], "quad")[0] + 1
    assert faces[0] == "f " + " ".join(f"{i}//{i}" for i in first)


def test_vertex_bound_is_checked_before_building(tmp_path) -> None:
    with pytest.raises(MeshError, match="fewer levels"):
        write_mesh(str(tmp_path / "big.obj"), np.zeros((30, 30, 3)), max_vertices=899)
    assert os.listdir(tmp_path) == []


def test_missing_libraries_say_how_to_install(tmp_path, monkeypatch) -> None:
    import sys

    from subdiv.surface import MeshDependencyError

    monkeypatch.setitem(sys.modules, "trimesh", None)  # import trimesh now raises
    monkeypatch.setitem(sys.modules, "meshio", None)
    for faces in ("triangle", "quad"):
        with pytest.raises(MeshDependencyError, match=r"pip install 'subdiv\[mesh\]'"):
            write_mesh(str(tmp_path / "a.ply"), grid("patch"), faces=faces)
    assert os.listdir(tmp_path) == []
    write_mesh(str(tmp_path / "a.obj"), grid("patch"))  # OBJ needs no library
    assert os.listdir(tmp_path) == ["a.obj"]


@pytest.mark.parametrize("scale", [1.7e308 / 3, 1e-300])
def test_normals_of_huge_or_tiny_grids_are_those_of_the_unit_grid(scale) -> None:
    g = grid("torus")
    unit = vertex_normals(g, CLOSED["torus"])
    g_scaled = g / np.max(np.abs(g)) * scale
    with np.errstate(all="raise"):  # no overflow, no invalid value on the way
        scaled = vertex_normals(g_scaled, CLOSED["torus"])
    np.testing.assert_allclose(scaled, unit, atol=1e-12)
    assert np.allclose(np.linalg.norm(scaled, axis=-1), 1.0)
