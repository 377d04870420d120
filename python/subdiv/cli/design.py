"""Command-line command ``subdiv design``: a family from constraints, and its smoothest member.

``subdiv design --length 7 --interpolatory --symmetric --sum-rules 2 --maximise alpha``
prints the family, the optimum (exact parameters where they are exact) and whether its
Hoelder exponent is certified; ``--json`` prints ``family``, ``parameters``, ``mask``,
``alpha_bounds``, ``certified`` and more; ``subdiv design four-point --maximise alpha``
searches a catalogue family instead; ``--table`` prints the table of docs/design.md.

Examples
--------
>>> import click
>>> from click.testing import CliRunner
>>> group = click.Group()
>>> register(group)
>>> result = CliRunner().invoke(group, ["design", "--length", "5", "--symmetric"])
>>> result.exit_code, result.output.splitlines()[0]
(0, 'family: arity 2, support -2..2, symmetric about 0, 1 sum rules')
"""

from __future__ import annotations

import json
from typing import Any

import click

__all__ = ["register"]


def _support(text: str | None) -> tuple[int, int] | None:
    from subdiv.design import DesignError

    if text is None:
        return None
    lo, sep, hi = text.partition(":")
    try:
        if not sep or len(text) > 40:
            raise ValueError
        return int(lo), int(hi)
    except ValueError:
        raise DesignError(f"--support must look like -3:3 (first and last exponent), got "
                          f"{text[:40]!r}") from None


def _fixed(pairs: tuple[str, ...]) -> dict[int, str]:
    from subdiv.core.errors import ParseError
    from subdiv.core.parse import parse_number
    from subdiv.design import DesignError

    out: dict[int, str] = {}
    for pair in pairs:
        e, sep, v = pair.partition("=")
        try:
            if not sep or len(e) > 8:
                raise ValueError
            exponent = int(e)
        except ValueError:
            raise DesignError(f"--fix must look like -3=-1/16 (exponent=value), got "
                              f"{pair[:40]!r}") from None
        if exponent in out:
            raise DesignError(f"--fix gives a_{exponent} twice")
        try:
            parse_number(v)
        except ParseError as err:
            raise DesignError(f"--fix {pair[:40]}: {err}") from None
        out[exponent] = v.strip()
    return out


_FLAGS = (("sum_rules", "--sum-rules"), ("length", "--length"), ("the mask length", "--length"),
          ("arity", "--arity"), ("reproduction", "--reproduction"), ("shift", "--shift"),
          ("fixed", "--fix"), ("a fixed", "--fix"), ("grid", "--grid"),
          ("support", "--support"), ("interpolatory", "--interpolatory"))


def _flagged(message: str) -> str:
    """A library message with the flag that fixes it in front (``--sum-rules: ...``)."""
    if message.startswith("-"):
        return message
    for word, flag in _FLAGS:
        if message.startswith(word):
            return f"{flag}: {message}"
    return message


def register(main: click.Group) -> None:
    """Add the ``design`` command to the ``subdiv`` group."""
    from subdiv.cli.options import PositiveFinite, _one_line_errors, quiet_option

    @main.command("design")
    @click.argument("name", required=False, default=None)
    @click.option("--arity", type=int, default=2, show_default=True, help="Dilation factor m.")
    @click.option("--length", type=int, default=None, help="Number of mask coefficients.")
    @click.option("--support", "support_text", default=None, metavar="LO:HI",
                  help="First and last exponent instead of --length, e.g. -4:5.")
    @click.option("--symmetric", is_flag=True, help="Symmetric about the support's centre.")
    @click.option("--interpolatory", is_flag=True, help="Keeps the coarse points.")
    @click.option("--sum-rules", type=int, default=1, show_default=True,
                  help="Sum rules N (generation degree N - 1).")
    @click.option("--reproduction", type=int, default=None, metavar="D",
                  help="Reproduce polynomials of degree D.")
    @click.option("--shift", default=None, metavar="TAU",
                  help="The shift tau for --reproduction of a mask neither symmetric nor "
                       "interpolatory.")
    @click.option("--fix", "fixed", multiple=True, metavar="E=V",
                  help="Hold a_E at V (exact), e.g. --fix -3=-1/16; repeatable.")
    @click.option("--maximise", "--maximize", "objective", type=click.Choice(["alpha"]),
                  default=None, help="Search the family for the largest certified alpha.")
    @click.option("--grid", type=int, default=None,
                  help="Grid points per parameter [default: 81, 41, 15 for 1, 2, 3].")
    @click.option("--time-limit", type=PositiveFinite(), default=120.0, show_default=True,
                  metavar="SECONDS", help="Time for the search (the certificate comes on top).")
    @click.option("--certificate", "certificate_path", default=None, metavar="FILE",
                  help="Write the optimum's certificate (docs/certificates.md); - for stdout.")
    @click.option("--table", is_flag=True,
                  help="Print the table of best certified alpha against mask length "
                       "(docs/design.md) and exit.")
    @click.option("--json", "as_json", is_flag=True, help="Print JSON.")
    @quiet_option
    @_one_line_errors
    def design_command(name: str | None, arity: int, length: int | None,
                       support_text: str | None, symmetric: bool, interpolatory: bool,
                       sum_rules: int, reproduction: int | None, shift: str | None,
                       fixed: tuple[str, ...], objective: str | None, grid: int | None,
                       time_limit: float, certificate_path: str | None, table: bool,
                       as_json: bool, quiet: bool) -> None:
        """Derive a scheme family from constraints and find its smoothest member.

        Give the constraints (--length or --support, --symmetric, --interpolatory,
        --sum-rules, --reproduction, --fix), or NAME for a catalogue family; with
        --maximise alpha the member with the largest Hoelder exponent is certified.
        Exit status 2 with one line for inconsistent constraints.
        """
        from subdiv.design import DesignError

        try:
            _run(name, arity, length, support_text, symmetric, interpolatory, sum_rules,
                 reproduction, shift, fixed, objective, grid, time_limit, certificate_path,
                 table, as_json, quiet)
        except DesignError as err:
            raise DesignError(_flagged(str(err))) from None


def _run(name: str | None, arity: int, length: int | None, support_text: str | None,
     symmetric: bool, interpolatory: bool, sum_rules: int, reproduction: int | None,
     shift: str | None, fixed: tuple[str, ...], objective: str | None, grid: int | None,
     time_limit: float, certificate_path: str | None, table: bool, as_json: bool,
     quiet: bool) -> None:
    from subdiv.cli.options import progress_reporter
    from subdiv.design import DesignError, design_family, optimise

    if table:
        from subdiv.design.table import markdown_table, pareto_table

        with progress_reporter("design table rows", quiet) as progress:
            rows = pareto_table(progress=progress)
        click.echo(json.dumps([r.to_dict() for r in rows], indent=2) if as_json
                   else markdown_table(rows))
        return
    constraints = (length is not None or support_text is not None or symmetric or
                   interpolatory or reproduction is not None or fixed or shift is not None)
    info: Any = None
    if name is not None:
        if constraints:
            raise DesignError("give a catalogue NAME or constraints (--length ...), "
                              "not both")
        from subdiv.core import catalog

        scheme = catalog.scheme(name)
    else:
        if length is None and support_text is None:
            raise DesignError("give the mask's --length (or --support LO:HI), or a "
                              "catalogue NAME")
        info = design_family(arity, length, support=_support(support_text),
                             symmetric=symmetric, interpolatory=interpolatory,
                             sum_rules=sum_rules, reproduction=reproduction,
                             shift=shift, fixed=_fixed(fixed))
        scheme = info.scheme
    if objective is None:
        if certificate_path is not None:
            raise DesignError("--certificate needs --maximise alpha")
        if as_json:
            out = info.to_dict() if info is not None else {"constraints": None}
            click.echo(json.dumps({"family": scheme.label, **out}, indent=2))
        else:
            click.echo(str(info) if info is not None else str(scheme))
        return
    with progress_reporter(f"estimates over {scheme.label}", quiet) as progress:
        result = optimise(scheme, objective, grid=grid, time_limit=time_limit,
                          progress=progress)
    if certificate_path is not None:
        from subdiv.cli.regularity import write_certificate

        write_certificate(certificate_path, result.regularity)
        if certificate_path == "-":
            return
    if as_json:
        data = result.to_dict()
        if info is not None:
            data["family_info"] = info.to_dict()
        click.echo(json.dumps(data, indent=2))
        return
    if info is not None:
        click.echo(str(info))
    click.echo(str(result))
