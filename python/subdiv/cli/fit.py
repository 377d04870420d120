"""``subdiv fit``: control points from data (interpolation or a smoothed least-squares fit).

Examples
--------
>>> import tempfile, os
>>> from click.testing import CliRunner
>>> from subdiv.cli.main import main
>>> from subdiv.data import data_path
>>> out = os.path.join(tempfile.mkdtemp(), "control.csv")
>>> r = CliRunner().invoke(main, ["fit", "b-spline", "-i", str(data_path("star.csv")),
...                               "-o", out])
>>> r.exit_code, "interpolation" in r.output
(0, True)
"""

from __future__ import annotations

import json
import math

import click

from subdiv.core.display import count_text

__all__ = ["register"]


def _smoothing(text: str) -> float | str:
    if text.strip().lower() == "gcv":
        return "gcv"
    from subdiv.core.errors import ParseError
    from subdiv.core.parse import MAX_EXPONENT, parse_number
    from subdiv.fit.errors import FitError

    allowed = (f"a finite number >= 0 (exponents at most {MAX_EXPONENT} in size, e.g. "
               f"1e{MAX_EXPONENT}) or 'gcv'")
    try:
        value = float(parse_number(text))
    except ParseError as exc:  # say what the parser refused (an exponent cap, a bad name)
        raise FitError(f"--smoothing must be {allowed}, got {text!r}: {exc}") from None
    except Exception:  # non-real values: one clear message
        raise FitError(f"--smoothing must be {allowed}, got {text!r}") from None
    if not math.isfinite(value) or value < 0:
        raise FitError(f"--smoothing must be {allowed}, got {text!r}")
    return value


def register(main: click.Group) -> None:
    """Add ``subdiv fit`` to the command group."""
    from subdiv.cli.options import (
        _one_line_errors,
        _polygon_end_options,
        _scheme_options,
        resolve_member,
        shipped_or_path,
        with_note,
    )
    from subdiv.io.formats import FORMATS

    @main.command("fit")
    @_scheme_options
    @click.option("-i", "--input", "input_path", required=True, metavar="FILE",
                  callback=shipped_or_path,
                  help="Data points (.csv, .tsv, .json, .npy, - for stdin, or a shipped "
                       "name such as star), read as by refine.")
    @click.option("-o", "--output", "output_path", required=True, metavar="FILE",
                  help="Control points to write (.csv, .tsv, .json, .npy, .svg, or -).")
    @click.option("--interpolate", "interpolate_flag", is_flag=True,
                  help="Interpolate the data (the default without --control).")
    @click.option("--control", "n_control", type=int, default=None, metavar="N",
                  help="Least-squares fit with N control points (N <= number of data).")
    @click.option("--smoothing", default="0", show_default=True, metavar="S|gcv",
                  help="Weight of the penalty on the K-th control-point differences, or "
                       "'gcv' to choose it by generalised cross-validation (--control).")
    @click.option("--order", type=int, default=2, show_default=True, metavar="K",
                  help="Difference order of the smoothing penalty (--control).")
    @click.option("--parameterization", "parameterization", default="uniform",
                  show_default=True, type=click.Choice(("uniform", "chord", "centripetal")),
                  help="Data parameters of a least-squares fit (--control); -p/--param "
                       "binds scheme parameters.")
    @click.option("--lstsq", is_flag=True,
                  help="Interpolation: return the least-squares solution of an "
                       "ill-conditioned system instead of refusing.")
    @click.option("--exact", is_flag=True,
                  help="Interpolation in rational arithmetic (the input values exactly; "
                       "the file gets the nearest floats, --json the exact values).")
    @_polygon_end_options
    @click.option("--format", "fmt", type=click.Choice(FORMATS), default=None,
                  help="Output format (default: from the suffix; csv for stdout).")
    @click.option("--input-format", type=click.Choice(("csv", "tsv", "json", "npy")),
                  default=None, help="Input format (default: from the suffix).")
    @click.option("--json", "as_json", is_flag=True,
                  help="Print the fit report as JSON on standard output.")
    @_one_line_errors
    def fit_command(name: str | None, mask_text: str | None, params: tuple[str, ...],
                    offset: int | None, arity: int, mask_params: str | None,
                    input_path: str, output_path: str, interpolate_flag: bool,
                    n_control: int | None, smoothing: str, order: int,
                    parameterization: str, lstsq: bool, exact: bool, is_open: bool | None,
                    boundary: str, fmt: str | None, input_format: str | None,
                    as_json: bool) -> None:
        """Fit control points to data: the limit curve through (or near) the points.

        Without -p a catalogue family uses its default member, as refine does (see
        `subdiv schemes`).
        """
        import numpy as np

        from subdiv.fit import gcv_smoothing, interpolate, least_squares
        from subdiv.io.points import read_polygon, write_points

        if interpolate_flag and n_control is not None:
            raise click.UsageError("--interpolate and --control N exclude each other")
        if as_json and output_path == "-":
            raise click.UsageError("--json prints the report on standard output; give a file "
                                   "with -o")
        lsq_only = {"--smoothing": smoothing.strip() != "0", "--order": order != 2,
                    "--parameterization": parameterization != "uniform"}
        if n_control is None and any(lsq_only.values()):
            given = ", ".join(k for k, v in lsq_only.items() if v)
            raise click.UsageError(f"{given}: only for a least-squares fit; add --control N")
        if n_control is not None and (lstsq or exact):
            raise click.UsageError("--lstsq and --exact apply to interpolation, not to "
                                   "--control N")
        scheme, note = resolve_member(name, mask_text, params, offset, arity, mask_params)
        data, closed = read_polygon(input_path, input_format,
                                    closed=None if is_open is None else not is_open)
        if data.ndim != 2:
            from subdiv.fit.errors import FitDataError

            raise FitDataError(f"fit takes one curve of points (n, d), got shape {data.shape}")
        report: dict
        if n_control is None:
            result = interpolate(scheme, data, closed=closed, boundary=boundary,
                                 method="lstsq" if lstsq else "solve",
                                 exact=bool(exact))
            control = np.asarray(result.control, dtype=float)
            report, summary = result.to_dict(), str(result)
        else:
            weight = _smoothing(smoothing)
            if weight == "gcv":
                chosen = gcv_smoothing(scheme, data, n_control, order=order,
                                       parameterization=parameterization, closed=closed,
                                       boundary=boundary)
                fitted = chosen.fit
                summary = str(chosen)
                report = chosen.to_dict()
            else:
                fitted = least_squares(scheme, data, n_control, smoothing=weight, order=order,
                                       parameterization=parameterization, closed=closed,
                                       boundary=boundary)
                summary, report = str(fitted), fitted.to_dict()
            control = fitted.control
        write_points(output_path, control, fmt, closed=closed)
        from subdiv.cli.options import say_projection

        say_projection(output_path, fmt, control.shape[-1])
        if as_json:
            from subdiv.cli.options import printed_warnings

            click.echo(json.dumps({**report, "warnings": printed_warnings()}, indent=2))
        elif output_path != "-":
            click.echo(summary)
        if output_path != "-":
            click.echo(with_note(f"wrote {count_text(control.shape[0])} control points "
                                 f"({scheme.label}) to {output_path}", note), err=True)
        elif note:
            from subdiv.core.display import message_line

            click.echo(message_line(f"note: {note}"), err=True)
