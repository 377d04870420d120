"""``subdiv data``: the polygons shipped with subdiv, by the names ``-i`` accepts.

Examples
--------
>>> from click.testing import CliRunner
>>> from subdiv.cli.main import main
>>> "star" in CliRunner().invoke(main, ["data"]).output
True
"""

from __future__ import annotations

import json

import click

__all__ = ["register"]


def register(main: click.Group) -> None:
    """Add ``subdiv data`` to the command group."""
    from subdiv.cli.options import CLOSING_RULE, _one_line_errors

    @main.command("data", help="List the shipped polygons, or print one (NAME). Every "
                  "command's -i accepts these names, e.g. -i star. " + CLOSING_RULE)
    @click.argument("name", required=False)
    @click.option("--path", "show_path", is_flag=True,
                  help="With NAME: print the file's path instead of its contents.")
    @click.option("--json", "as_json", is_flag=True, help="Print the list as JSON.")
    @_one_line_errors
    def data_command(name: str | None, show_path: bool, as_json: bool) -> None:
        from subdiv.data import data_path, describe, names

        if name is not None:
            path = data_path(name)
            click.echo(str(path) if show_path else path.read_text(encoding="utf-8"),
                       nl=show_path)
            return
        rows = []
        for file_name in names():
            count, closed, header = describe(file_name)  # no numpy: a fast listing
            rows.append({"name": file_name.rsplit(".", 1)[0], "file": file_name,
                         "points": count, "columns": header,
                         "closed": closed, "path": str(data_path(file_name))})
        if as_json:
            click.echo(json.dumps(rows, indent=2))
            return
        width = max(len(r["name"]) for r in rows)
        for r in rows:
            ends = "closed" if r["closed"] else "open"
            click.echo(f"{r['name']:<{width}}  {r['points']:>3} points  {ends:<6}  "
                       f"columns {r['columns']}")
