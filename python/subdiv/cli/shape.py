"""``subdiv shape``: the Tan-Wang-Shi shape checks and a verification by refinement.

Examples
--------
>>> from click.testing import CliRunner
>>> from subdiv.cli.main import main
>>> from subdiv.data import data_path
>>> out = CliRunner().invoke(main, ["shape", "tws-four-point", "-i",
...                                 str(data_path("monotone-increasing.csv"))]).output
>>> "monotone: certified" in out
True
"""

from __future__ import annotations

import json

import click

__all__ = ["register"]


def register(main: click.Group) -> None:
    """Add ``subdiv shape`` to the command group."""
    from subdiv.cli.options import (
        _one_line_errors,
        _scheme_options,
        resolve_scheme,
        shipped_or_path,
    )

    @main.command("shape")
    @_scheme_options
    @click.option("-i", "--input", "input_path", required=True, metavar="FILE",
                  callback=shipped_or_path,
                  help="Functional data: two columns x, f (a file or a shipped name).")
    @click.option("-k", "--levels", type=click.IntRange(min=1), default=6, show_default=True,
                  help="Levels for the verification by refinement.")
    @click.option("--exact", is_flag=True, help="Verify in exact rational arithmetic.")
    @click.option("--boundary", type=click.Choice(("linear", "reflect", "interior")),
                  default="linear", show_default=True,
                  help="Ends in the verification: linear (ghosts continue the end segments, "
                       "adding no shape) and reflect check the whole extent; interior checks "
                       "only the points the data determine, a window that narrows each "
                       "level. The output says how much of the data range was checked.")
    @click.option("--bounds", "with_bounds", is_flag=True,
                  help="Also estimate the largest preserved ratio bounds (slower).")
    @click.option("--json", "as_json", is_flag=True, help="Print the results as JSON.")
    @_one_line_errors
    def shape_command(name: str | None, mask_text: str | None, params: tuple[str, ...],
                      offset: int | None, arity: int, mask_params: str | None,
                      input_path: str, levels: int, exact: bool, boundary: str,
                      with_bounds: bool, as_json: bool) -> None:
        """Check monotonicity/convexity preservation for data (x_i, f_i)."""
        from subdiv.analysis.shape import check, preservation_bound, verify
        from subdiv.core.errors import ShapeDataError
        from subdiv.io.points import read_points

        scheme = resolve_scheme(name, mask_text, params, offset, arity, mask_params)
        data = read_points(input_path)
        if data.ndim != 2 or data.shape[1] != 2:
            raise ShapeDataError(f"shape data need two columns x, f; got shape {data.shape}")
        x, f = data[:, 0], data[:, 1]
        result = check(scheme, x, f)
        checks = [verify(scheme, x, f, levels, prop, exact, boundary)
                  for prop in ("monotone", "convex") if getattr(result, prop).applicable]
        bounds = ([preservation_bound(scheme, order=k, levels=levels) for k in (1, 2)]
                  if with_bounds else [])
        if as_json:
            click.echo(json.dumps({"check": result.to_dict(),
                                   "verification": [c.to_dict() for c in checks],
                                   "bounds": [b.to_dict() for b in bounds]}, indent=2))
            return
        click.echo(str(result))
        for c in checks:
            outcome = ("preserved at every level" if c.preserved else
                       f"violated first at level {c.first_violation[0]}, index "
                       f"{c.first_violation[1]} (value {c.first_violation[2]:.6g})")
            mode = "exact" if c.exact else "float"
            click.echo(f"  refinement ({c.levels} levels, {mode}, {c.boundary} ends; "
                       f"{c.extent()}): {c.property} {outcome}")
        for b in bounds:
            click.echo(f"  {b}")
