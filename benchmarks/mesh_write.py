"""Writing a refined surface as OBJ: ``subdiv.surface.write_mesh`` against trimesh and meshio.

One grid (a torus net refined by the cubic B-spline, 3-D float64 points, vertex normals),
written as an OBJ with a normal referenced by every face, three ways in the same run (best
of ``--repeat``):

* ``write_mesh``: subdiv's streamed writer (the Ryu formatter of ``subdiv.core.floattext``,
  shortest round-trip coordinates, so the file reads back to the same floats);
* ``trimesh``: ``Trimesh.export(file_type="obj", include_normals=True)``, what
  ``write_mesh`` called before (8 decimals: the coordinates do not round-trip);
* ``meshio``: ``meshio.write`` of the same triangles with ``obj:vn`` point data.

It prints seconds, MB/s of ours and the ratios. Run ``python benchmarks/mesh_write.py``
(``--levels K``, default 6: 1280 x 1280 = 1.6 million vertices; ``--smoke``: a small grid,
one run, for the tests).
"""

from __future__ import annotations

import argparse
import os
import tempfile

import meshio
import numpy as np
import trimesh
from _timing import best_time

from subdiv.surface import refine, torus_net
from subdiv.surface.mesh import grid_faces, vertex_normals, write_mesh


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="OBJ mesh writing")
    parser.add_argument("--levels", type=int, default=6)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--smoke", action="store_true", help="a small grid, one run")
    args = parser.parse_args(argv)
    levels, repeat = (2, 1) if args.smoke else (args.levels, args.repeat)
    closed = (True, True)
    grid = refine("b-spline", torus_net(20, 20), levels=levels, closed=closed)
    vertices = grid.reshape(-1, 3)
    faces = grid_faces(grid.shape[:2], closed, "triangle")
    normals = vertex_normals(grid, closed).reshape(-1, 3)
    folder = tempfile.mkdtemp(prefix="subdiv-mesh-bench-")
    path = lambda name: os.path.join(folder, name)  # noqa: E731

    ours = best_time(lambda: write_mesh(path("ours.obj"), grid, closed=closed), repeat)
    mesh = trimesh.Trimesh(vertices=vertices, faces=faces, vertex_normals=normals,
                           process=False)
    with_trimesh = best_time(lambda: mesh.export(path("trimesh.obj"), file_type="obj",
                                            include_normals=True), repeat)
    cells = meshio.Mesh(vertices, [("triangle", faces)], point_data={"obj:vn": normals})
    with_meshio = best_time(lambda: meshio.write(path("meshio.obj"), cells), repeat)
    back = meshio.read(path("ours.obj"))
    assert np.array_equal(back.points, vertices)  # exact coordinates
    assert np.array_equal(back.cells_dict["triangle"], faces)

    size = os.path.getsize(path("ours.obj")) / 1e6
    print(f"# OBJ of a {grid.shape[0]} x {grid.shape[1]} grid: {vertices.shape[0]:,} vertices,"
          f" {faces.shape[0]:,} triangles, normals; best of {repeat}")
    print("| writer | s | MB/s | ours faster by |")
    print("|---|---|---|---|")
    print(f"| subdiv write_mesh | {ours:.2f} | {size / ours:.0f} | - |")
    for name, other in (("trimesh export", with_trimesh), ("meshio write", with_meshio)):
        print(f"| {name} | {other:.2f} | - | {other / ours:.1f}x |")
    for name in os.listdir(folder):
        os.unlink(path(name))
    os.rmdir(folder)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
