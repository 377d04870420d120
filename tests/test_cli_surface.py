"""``subdiv surface``: the written mesh (read back with trimesh/meshio) is the refined net,
--analyze reports surface_regularity, --json parses; every error is one line, exit 2, and
writes nothing (an existing file is left as it was)."""

from __future__ import annotations

import json

import meshio
import numpy as np
import pytest
import trimesh
from click.testing import CliRunner

import subdiv
from subdiv.cli.main import main
from subdiv.surface import refine, surface_regularity, torus_net, write_net


@pytest.fixture
def net_file(tmp_path):
    path = tmp_path / "torus.npy"
    np.save(path, torus_net(8, 6))
    return path


def run(*args: str):
    return CliRunner().invoke(main, ["surface", *args])


def test_writes_the_refined_torus_as_obj(tmp_path, net_file) -> None:
    out = tmp_path / "torus.obj"
    result = run("wang-li-2018", "-p", "t=1/2", "-i", str(net_file), "-o", str(out), "-k", "2")
    assert result.exit_code == 0, result.output
    expected = refine(subdiv.scheme("wang-li-2018", t="1/2"), torus_net(8, 6), 2)
    mesh = trimesh.load(str(out), process=False)
    np.testing.assert_allclose(mesh.vertices, expected.reshape(-1, 3), atol=1e-7)
    assert len(mesh.faces) == 2 * 32 * 24  # closed both ways: every quad wraps
    assert result.output.startswith(f"wrote {out}: 32 x 24 grid, 768 vertices")


def test_open_directions_two_schemes_quads_and_csv_input(tmp_path) -> None:
    i, j = np.meshgrid(np.arange(6.0), np.arange(5.0), indexing="ij")
    net = np.stack([i, j, np.sin(i + j)], axis=-1)
    write_net(str(tmp_path / "patch.csv"), net)
    out = tmp_path / "patch.ply"
    result = run("b-spline", "--v-scheme", "four-point", "--v-param", "w=1/16", "--open-u",
                 "--open-v", "--boundary", "linear", "--faces", "quad", "-k", "2",
                 "-i", str(tmp_path / "patch.csv"), "-o", str(out))
    assert result.exit_code == 0, result.output
    expected = refine(("b-spline", subdiv.scheme("four-point", w="1/16")), net, 2,
                      closed=False, boundary="linear")
    mesh = meshio.read(str(out))
    np.testing.assert_allclose(mesh.points, expected.reshape(-1, 3), atol=1e-6)
    rows, cols = expected.shape[:2]
    assert mesh.cells_dict["quad"].shape == ((rows - 1) * (cols - 1), 4)


def test_analyze_and_json(tmp_path, net_file) -> None:
    wl = subdiv.scheme("wang-li-2018", t="-1")
    result = run("wang-li-2018", "-p", "t=-1", "-i", str(net_file), "--analyze")
    assert result.exit_code == 0, result.output
    assert result.output.splitlines()[0] == str(surface_regularity(wl)).splitlines()[0]
    grid = tmp_path / "grid.npy"
    result = run("wang-li-2018", "-p", "t=1/2", "--v-scheme", "chaikin", "-i", str(net_file),
                 "--analyze", "--json", "-o", str(grid), "-k", "1")
    report = json.loads(result.output)
    assert report["regularity"]["alpha"] == 2.0 and report["regularity"]["limiting"] == "v"
    assert report["grid"] == [16, 12, 3] and np.load(grid).shape == (16, 12, 3)


@pytest.mark.parametrize(("args", "message"), [
    (["-o", "OUT.stl", "--faces", "quad"], "--faces quad needs an OBJ or PLY"),
    (["-o", "OUT.xyz"], "-o/--output (suffix) or --format: unknown mesh format"),
    (["-o", "OUT.obj", "-k", "14"], "use fewer levels (-k)"),
    (["-o", "OUT.obj", "-k", "-1"], "levels"),
    (["-o", "OUT.obj", "--open-u", "--boundary", "reflect", "-k", "1", "--v-scheme",
      "nonesuch"], "nonesuch"),
    ([], "nothing to do"),
    (["-o", "OUT.obj", "--v-param", "w=1"], "--v-param needs --v-scheme"),
])
def test_errors_are_one_line_exit_2_and_write_nothing(tmp_path, net_file, args, message):
    keep = tmp_path / "OUT.obj"
    keep.write_text("old")
    args = [a.replace("OUT", str(tmp_path / "OUT")) for a in args]
    result = run("chaikin", "-i", str(net_file), *args)
    assert result.exit_code == 2
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and message in lines[0], lines
    assert keep.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["OUT.obj", "torus.npy"]


def test_bad_input_names_the_input_flag(tmp_path) -> None:
    bad = tmp_path / "net.csv"
    bad.write_text("0,0,1\n0,1,1\n1,1,1\n")
    result = run("chaikin", "-i", str(bad), "-o", str(tmp_path / "x.obj"))
    assert result.exit_code == 2
    assert result.output.startswith("error: -i/--input: ") and "missing" in result.output
    assert not (tmp_path / "x.obj").exists()


def test_mesh_write_progress_on_a_terminal_only(net_file, tmp_path) -> None:
    from _terminal import run_on_a_terminal

    out = tmp_path / "t.obj"
    args = ["surface", "b-spline", "-i", str(net_file), "-k", "3", "-o", str(out)]
    stdout, term = run_on_a_terminal(args)
    assert f"writing {out}" in term and "wrote" in stdout
    _, quiet = run_on_a_terminal([*args, "--quiet"])
    assert f"writing {out}" not in quiet


def test_obj_progress_counts_the_bytes_written(tmp_path, monkeypatch) -> None:
    from subdiv.core import floattext
    from subdiv.surface.mesh import write_mesh

    monkeypatch.setattr(floattext, "CHUNK_BYTES", 4096)
    calls: list[tuple[int, int]] = []
    path = tmp_path / "p.obj"
    grid = refine("b-spline", torus_net(8, 6), levels=2)
    write_mesh(str(path), grid, closed=(True, True),
               progress=lambda done, total: calls.append((done, total)))
    done = [d for d, _ in calls]
    assert len(calls) > 3 and done == sorted(done) and done[-1] == path.stat().st_size
    assert all(total >= d for d, total in calls)


def test_output_that_is_not_a_file_is_one_line(net_file, tmp_path) -> None:
    for target, words in ((str(tmp_path), "is a folder"), ("-", "is standard output")):
        result = run("b-spline", "-i", str(net_file), "-o", target)
        assert result.exit_code == 2 and words in result.output and ".npy" in result.output
    result = run("b-spline", "-i", str(net_file), "-o", str(tmp_path / "x.xyz"))
    assert result.exit_code == 2 and "npy/csv for the refined grid" in result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == ["torus.npy"]
