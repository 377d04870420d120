"""``subdiv surface``: refine a control net with a tensor-product scheme, write a mesh.

Examples
--------
>>> import os, tempfile
>>> import numpy as np
>>> from click.testing import CliRunner
>>> from subdiv.cli.main import main
>>> from subdiv.surface import torus_net
>>> folder = tempfile.mkdtemp()
>>> net = os.path.join(folder, "torus.npy")
>>> np.save(net, torus_net(8, 6))
>>> mesh = os.path.join(folder, "torus.obj")
>>> result = CliRunner().invoke(main, ["surface", "wang-li-2018", "-p", "t=1/2", "-i", net,
...                                    "-o", mesh, "-k", "2", "--analyze"])
>>> print(result.output.strip())
wrote ...torus.obj: 32 x 24 grid, 768 vertices, 1,536 triangle faces (obj)
surface: alpha = 4 (exact); C^3; limited by both
  u: ...
"""

from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Iterator
from typing import Any

import click

from subdiv.core.display import count_text
from subdiv.refinement.modes import BOUNDARY_MODES

__all__ = ["register"]


@contextlib.contextmanager
def _for_flag(flag: str) -> Iterator[None]:
    """Prefix a library error with the option that fixes it (one-line CLI errors)."""
    from subdiv.core.errors import InvalidArgumentError, SubdivError

    try:
        yield
    except SubdivError as err:
        raise InvalidArgumentError(f"{flag}: {err}") from None


def register(main: click.Group) -> None:
    """Add ``subdiv surface`` to the command group."""
    from subdiv.cli.options import (
        _one_line_errors,
        _scheme_options,
        progress_reporter,
        quiet_option,
        resolve_scheme,
        working_indicator,
    )

    @main.command("surface")
    @_scheme_options
    @click.option("-i", "--input", "input_path", required=True, metavar="FILE",
                  help="Control net: .npy array (m, n, d) or grid .csv (i, j, x, y, z).")
    @click.option("-o", "--output", "output_path", default=None, metavar="FILE",
                  help="Mesh file (.obj, .ply, .stl, .glb) or the refined grid (.npy, .csv).")
    @click.option("-k", "--levels", type=int, default=3, show_default=True,
                  help="Refinement levels in both directions.")
    @click.option("--closed-u/--open-u", "closed_u", default=True,
                  help="Direction u (rows i) periodic or open.  [default: closed]")
    @click.option("--closed-v/--open-v", "closed_v", default=True,
                  help="Direction v (columns j) periodic or open.  [default: closed]")
    @click.option("--boundary", type=click.Choice(BOUNDARY_MODES), default="reflect",
                  show_default=True, help="End treatment of the open directions.")
    @click.option("--v-scheme", "v_name", default=None, metavar="NAME",
                  help="A different catalogue scheme for direction v (default: the same).")
    @click.option("--v-param", "v_params", multiple=True, metavar="NAME=VALUE",
                  help="Bind a parameter of --v-scheme, e.g. --v-param w=1/16.")
    @click.option("--faces", type=click.Choice(("triangle", "quad")), default="triangle",
                  show_default=True, help="Mesh faces (quads: OBJ and PLY only).")
    @click.option("--format", "fmt", default=None,
                  help="Output format instead of the suffix (obj, ply, stl, glb, npy, csv).")
    @click.option("--analyze", is_flag=True,
                  help="Report the surface Hoelder exponent (min of the two directions').")
    @click.option("--json", "as_json", is_flag=True, help="Print JSON.")
    @quiet_option
    @_one_line_errors
    def surface_command(name: str | None, mask_text: str | None, params: tuple[str, ...],
                        offset: int | None, arity: int, mask_params: str | None,
                        input_path: str, output_path: str | None, levels: int,
                        closed_u: bool, closed_v: bool, boundary: str, v_name: str | None,
                        v_params: tuple[str, ...], faces: str, fmt: str | None,
                        analyze: bool, as_json: bool, quiet: bool) -> None:
        """Refine a control net with a tensor-product scheme; write a mesh or the grid.

        NAME (or --mask) is the scheme of direction u, and of v unless --v-scheme is given.
        Nothing is written when anything fails.
        """
        from subdiv.core.errors import InvalidArgumentError, SubdivError
        from subdiv.surface import (
            as_mask_pair,
            net_plans,
            read_net,
            refine,
            surface_regularity,
            write_net,
        )
        from subdiv.surface.mesh import (
            MAX_MESH_VERTICES,
            MESH_FORMATS,
            mesh_format,
            require_mesh_libraries,
            write_mesh,
        )
        from subdiv.surface.nets import NET_FORMATS, net_format

        if output_path is None and not analyze:
            raise click.UsageError("nothing to do: give -o/--output FILE, --analyze, or both")
        scheme_u = resolve_scheme(name, mask_text, params, offset, arity, mask_params)
        if v_params and v_name is None:
            raise click.UsageError("--v-param needs --v-scheme NAME")
        scheme_v = (resolve_scheme(v_name, None, v_params, None, 2, None)
                    if v_name is not None else scheme_u)
        closed = (closed_u, closed_v)
        kind = None
        if output_path is not None:  # decide the writer before any work
            if output_path == "-" or os.path.isdir(output_path):
                what = "standard output" if output_path == "-" else "a folder"
                raise InvalidArgumentError(
                    f"-o {output_path} is {what}; give a file: a mesh (.obj, .ply, .stl, "
                    ".glb) or the refined grid (.npy, .csv)")
            given = (fmt or "").lower().lstrip(".") or None
            suffix = output_path.rsplit(".", 1)[-1].lower() if "." in output_path else ""
            choice = given or suffix
            if choice in NET_FORMATS:
                kind = "net"
                net_format(output_path, choice)
            else:
                kind = "mesh"
                try:
                    mesh_format(output_path, given)
                except SubdivError as err:
                    raise InvalidArgumentError(
                        f"-o/--output (suffix) or --format: {err}, or npy/csv for the refined "
                        "grid") from None
                require_mesh_libraries(faces, mesh_format(output_path, given))
                if faces == "quad" and mesh_format(output_path, given) not in ("obj", "ply"):
                    raise InvalidArgumentError(
                        "--faces quad needs an OBJ or PLY output (STL and glTF store "
                        f"triangles only); formats: {', '.join(MESH_FORMATS)}")
        with _for_flag("-i/--input"):
            net = read_net(input_path)
        schemes = (scheme_u, scheme_v)
        plan_u, plan_v = net_plans(as_mask_pair(schemes), net.shape[:2], levels, closed,
                                   boundary)  # sizes and boundary checks, before any work
        vertices = plan_u.output_size * plan_v.output_size
        if kind == "mesh" and net.shape[-1] not in (2, 3):
            raise InvalidArgumentError(
                f"a mesh needs 2-D or 3-D points, the net has d = {net.shape[-1]}; write the "
                "refined grid as .npy instead (-o FILE.npy)")
        if kind == "mesh" and vertices > MAX_MESH_VERTICES:
            raise InvalidArgumentError(
                f"-k {levels} gives a {plan_u.output_size:,} x {plan_v.output_size:,} grid, "
                f"{vertices:,} vertices, more than the {MAX_MESH_VERTICES:,} of one mesh file;"
                " use fewer levels (-k)")
        report: dict[str, Any] = {"input": input_path, "net": list(net.shape),
                                  "schemes": [scheme_u.label, scheme_v.label],
                                  "levels": levels, "closed": list(closed)}
        regularity = None
        if analyze:
            with working_indicator("alpha of both directions: joint spectral radius search",
                                   quiet):
                regularity = surface_regularity(schemes)
        if output_path is not None:
            grid = refine(schemes, net, levels, closed, boundary)
            report["grid"] = list(grid.shape)
            if kind == "net":
                write_net(output_path, grid, fmt)
                report["output"] = {"path": output_path, "format": "grid"}
            else:
                with progress_reporter(f"writing {output_path}", quiet, unit="bytes") as progress:
                    report["output"] = write_mesh(output_path, grid, closed, faces,
                                                  format=fmt, progress=progress)
        if regularity is not None:
            report["regularity"] = regularity.to_dict()
        if as_json:
            click.echo(json.dumps(report, indent=2))
            return
        if output_path is not None:
            out = report["output"]
            m, n = report["grid"][:2]
            if kind == "net":
                click.echo(f"wrote {output_path}: refined grid {m} x {n} x {grid.shape[-1]}")
            else:
                click.echo(f"wrote {output_path}: {m} x {n} grid, "
                           f"{count_text(out['vertices'])} vertices, "
                           f"{count_text(out['faces'])} {out['face_kind']} faces ({out['format']})")
        if regularity is not None:
            click.echo(str(regularity))
