"""Options and error handling shared by every ``subdiv`` command.

One place for the scheme options (NAME or ``--mask``), the polygon options, and the rule
that every failure prints one line and exits 2, so each command module imports from here
and none imports another.

Examples
--------
>>> resolve_scheme("four-point", None, ["w=1/16"], None, 2, None).label
'four-point(w=1/16)'
"""

from __future__ import annotations

import contextlib
import functools
import sys
import warnings
from collections.abc import Callable, Iterator, Sequence
from typing import Any, TypeVar

import click

from subdiv.core import catalog
from subdiv.core.errors import ParameterError, SubdivError, SubdivWarning
from subdiv.core.parse import parse_assignment
from subdiv.core.scheme import Scheme
from subdiv.refinement.plan import BOUNDARY_MODES

F = TypeVar("F", bound=Callable[..., Any])


def _one_line_warning(message: Any, category: Any, *args: Any, **kwargs: Any) -> None:
    click.echo(f"warning: {' '.join(str(message).split())}", err=True)


def _one_line_errors(func: F) -> F:
    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            with warnings.catch_warnings():  # subdiv's warnings print as one line each
                warnings.simplefilter("once", SubdivWarning)
                warnings.showwarning = _one_line_warning
                return func(*args, **kwargs)
        except SubdivError as err:
            message = " ".join(str(err).split())
            click.echo(f"error: {message}", err=True)
            sys.exit(2)
        except OSError as err:
            click.echo(f"error: {err.strerror or err}", err=True)
            sys.exit(2)

    return wrapper  # type: ignore[return-value]


def _parameter_values(pairs: Sequence[str]) -> dict[str, str]:
    values: dict[str, str] = {}
    for pair in pairs:
        name, _ = parse_assignment(pair)  # validates the name and the value's grammar
        if name in values:
            raise ParameterError(f"parameter {name!r} is given twice (-p {name}=...)")
        values[name] = pair.split("=", 1)[1].strip()
    return values


def resolve_scheme(name: str | None, mask_text: str | None, params: Sequence[str],
                   offset: int | None, arity: int, mask_params: str | None) -> Scheme:
    """The scheme named on the command line (catalogue name or ``--mask``), bound."""
    values = _parameter_values(params)
    if (name is None) == (mask_text is None):
        raise click.UsageError("give a scheme NAME or --mask TEXT (exactly one)")
    if mask_text is not None:
        declared = [p.strip() for p in (mask_params or "").split(",") if p.strip()]
        declared = sorted(set(declared) | set(values))
        scheme = Scheme.from_mask(mask_text, offset=offset, arity=arity, params=declared,
                                  name="custom")
        return scheme.bind(values) if values else scheme
    assert name is not None
    return catalog.scheme(name, **values)


class _OneLineErrors(click.Group):
    """A command group whose usage errors, like library errors, print one line."""

    def main(self, *args: Any, **kwargs: Any) -> Any:
        kwargs["standalone_mode"] = False
        try:
            result = super().main(*args, **kwargs)
        except click.ClickException as err:  # bad options, missing arguments, ...
            message = " ".join(err.format_message().split())
            click.echo(f"error: {message} (see --help)", err=True)
            sys.exit(err.exit_code)
        except click.Abort:
            click.echo("error: aborted", err=True)
            sys.exit(1)
        if isinstance(result, int) and result:
            sys.exit(result)
        return result


def _scheme_options(func: F) -> F:
    func = click.option("--mask-params", default=None,
                        help="Comma-separated parameter names used in --mask text.")(func)
    func = click.option("--arity", type=int, default=2, show_default=True,
                        help="Arity of a --mask scheme.")(func)
    func = click.option("--offset", type=int, default=None,
                        help="Exponent of the first --mask coefficient (default: centred).")(
        func)
    func = click.option("-p", "--param", "params", multiple=True, metavar="NAME=VALUE",
                        help="Bind a parameter, e.g. -p t=1/2 (exact) or -p w=0.05.")(func)
    func = click.option("--mask", "mask_text", default=None, metavar="TEXT",
                        help="A mask such as '[-1, 0, 9, 16, 9, 0, -1]/16'.")(func)
    return click.argument("name", required=False)(func)


def _polygon_input_option(func: F) -> F:
    """``-i/--input``, the control polygon file, shared by ``refine`` and ``limit``."""
    return click.option("-i", "--input", "input_path", required=True, metavar="FILE",
                        help="Control polygon (.csv, .tsv, .json, .npy, .npz[:NAME], .obj, .ply, "
                             "or - for stdin).")(func)


def _polygon_end_options(func: F) -> F:
    """``--open/--closed`` and ``--boundary``, shared by every command that refines."""
    func = click.option("--boundary", type=click.Choice(BOUNDARY_MODES), default="reflect",
                        show_default=True, help="End treatment of open polygons.")(func)
    return click.option("--open/--closed", "is_open", default=False,
                        help="Open or closed (periodic) polygon.  [default: closed]")(func)




@contextlib.contextmanager
def progress_reporter(what: str, quiet: bool = False
                      ) -> Iterator[Callable[[int, int], None] | None]:
    """A ``progress(done, total)`` callback drawing a bar on stderr, or None.

    The bar (rich) shows points done of the total, the rate and an estimate of the time
    left; it is drawn only when stderr is a terminal and ``--quiet`` is not given, so
    piped output and logs get nothing extra.
    """
    if quiet or not sys.stderr.isatty():
        yield None
        return
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    bar = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                   TimeElapsedColumn(), TextColumn("left"), TimeRemainingColumn(),
                   console=Console(stderr=True), transient=True)
    task = bar.add_task(what, total=None)

    def update(done: int, total: int) -> None:
        bar.update(task, completed=done, total=total)

    with bar:
        yield update


def quiet_option(func: F) -> F:
    """``--quiet``: no progress bar on stderr."""
    return click.option("-q", "--quiet", is_flag=True,
                        help="No progress bar on stderr (none is drawn when stderr is not "
                             "a terminal anyway).")(func)


def sweep_options(func: F) -> F:
    """Where and how a parameter sweep runs: results file, resume, Dask, time limit."""
    func = click.option("--time-limit", type=click.FloatRange(min=0, min_open=True),
                        default=None, metavar="SECONDS",
                        help="Stop the sweep after this long with what it finished "
                             "[default: 21600, 6 hours].")(func)
    func = click.option("--scheduler", default=None, metavar="ADDRESS",
                        help="Run on a Dask cluster, e.g. tcp://host:8786 [default: "
                             "$SUBDIV_SCHEDULER, else local processes].")(func)
    func = click.option("--resume", is_flag=True,
                        help="Continue the --results file of an interrupted sweep "
                             "(finished points are not recomputed).")(func)
    return click.option("--results", "results_path", default=None, metavar="FILE",
                        help="Append every finished point to this JSON Lines file, so "
                             "the sweep can be resumed.")(func)
