"""No traceback, ever: every command under a closed stdout, a full device and every numeric
option given an out-of-range number.

The commands and their numeric options are enumerated from the click group, so a new
command or option is covered without editing this file; only a command's base arguments
(a quick run that works) are written here, and a new command without one fails
:func:`test_every_command_has_a_base_invocation`. A failure must be one line on stderr and
exit status 2; a reader that went away (broken pipe) stays quiet with status 141.
The number cases run in-process (click's CliRunner); a closed stdout and ``/dev/full`` need
a real file descriptor, so those run as subprocesses.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import click
import numpy as np
import pytest
from click.testing import CliRunner

import subdiv
from subdiv.cli.main import main

HOSTILE_NUMBERS = ("0", "-1", "1e308", "nan", "inf", str(10**30))
PYTHONPATH = str(Path(subdiv.__file__).resolve().parents[1])


def _commands(group: click.Group = main, path: tuple[str, ...] = ()
              ) -> dict[tuple[str, ...], click.Command]:
    found: dict[tuple[str, ...], click.Command] = {}
    for name, command in group.commands.items():
        if isinstance(command, click.Group):
            found.update(_commands(command, (*path, name)))
        else:
            found[(*path, name)] = command
    return found


COMMANDS = _commands()


def _is_numeric(param: click.Parameter) -> bool:
    kind = param.type
    if isinstance(kind, click.types.IntParamType | click.types.FloatParamType):
        return True  # IntRange and FloatRange included
    return type(kind).__module__.startswith("subdiv")  # our own number types


def _flag(param: click.Parameter) -> str:
    return max(param.opts, key=len)


NUMERIC = sorted((path, _flag(p)) for path, command in COMMANDS.items()
                 for p in command.params if isinstance(p, click.Option) and _is_numeric(p))

# numbers typed as text: parsed by the command, not by click
TEXT_NUMBERS = [(("fit",), "--smoothing"), (("ranges",), "--interval"),
                (("refine",), "-p")]


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    folder = tmp_path_factory.mktemp("hostile")
    net = folder / "net.npy"
    from subdiv.surface import torus_net

    np.save(net, torus_net(6, 5))
    from subdiv.analysis.regularity import hoelder_regularity

    certificate = folder / "chaikin.cert.json"
    certificate.write_text(json.dumps(hoelder_regularity("chaikin").certificate))
    return {"net": str(net), "dir": str(folder), "certificate": str(certificate)}


def base(path: tuple[str, ...], files: dict[str, str], out: str | None = None
         ) -> list[str] | None:
    """Arguments of a quick run of the command that succeeds; ``out`` replaces its file."""
    d = files["dir"]

    def o(suffix: str) -> str:
        return out if out is not None else os.path.join(d, f"out{suffix}")

    table: dict[tuple[str, ...], list[str]] = {
        ("schemes",): [],
        ("show",): ["chaikin"],
        ("refine",): ["chaikin", "-i", "star", "-k", "2", "-o", o(".csv")],
        ("analyze",): ["chaikin", "--lmax", "2"],
        ("ranges",): ["four-point", "--over", "w", "--lmax", "1", "--nmax", "0"],
        ("plot",): ["chaikin", "-i", "star", "-k", "2", "-o", o(".png")],
        ("figures",): ["--list"],
        ("shape",): ["tan-wang-shi-2017-four-point", "-i", "monotone-increasing"],
        ("regularity",): ["chaikin"],
        ("limit",): ["chaikin", "-i", "star", "-o", o(".csv")],
        ("surface",): ["chaikin", "-i", files["net"], "-k", "1", "-o", o(".obj")],
        ("fit",): ["b-spline", "-i", "star", "-o", o(".csv")],
        ("serve",): None,  # would start a server; its numbers are checked below
        ("data",): ["star"],
        ("verify",): [files["certificate"]],
        ("design",): ["--length", "5", "--symmetric"],
    }
    return table.get(path)


def check(result_code: int | None, stderr: str, what: str) -> None:
    assert "Traceback" not in stderr, f"{what}: {stderr}"
    assert "internal error" not in stderr, f"{what}: {stderr}"
    assert result_code in (0, 2, 141), f"{what}: exit {result_code}: {stderr}"
    if result_code == 2:
        lines = stderr.strip("\n").split("\n")
        errors = [line for line in lines if line.startswith("error:")]
        assert len(errors) == 1 and lines[-1] == errors[0], f"{what}: {stderr!r}"


def test_every_command_has_a_base_invocation(files: dict[str, str]) -> None:
    missing = [" ".join(p) for p in COMMANDS if p not in
               {("schemes",), ("show",), ("refine",), ("analyze",), ("ranges",), ("plot",),
                ("figures",), ("shape",), ("regularity",), ("limit",), ("surface",), ("fit",),
                ("serve",), ("data",), ("verify",), ("design",)}]
    assert not missing, f"add a base invocation for {missing} in tests/test_cli_hostile.py"
    assert len(NUMERIC) > 20  # the enumeration sees the options


@pytest.mark.parametrize(("path", "flag"), NUMERIC + TEXT_NUMBERS,
                         ids=[" ".join(p) + " " + f for p, f in NUMERIC + TEXT_NUMBERS])
def test_out_of_range_numbers(path: tuple[str, ...], flag: str, files: dict[str, str]) -> None:
    args = base(path, files)
    if args is None:  # serve: a valid number starts the server
        args, values = [], [v for v in HOSTILE_NUMBERS if v != "0"]
    else:
        values = list(HOSTILE_NUMBERS)
    runner = CliRunner()
    failures = []
    for value in values:
        given = [flag, f"w={value}" if flag == "-p" else value]
        if flag == "--interval":
            given = [flag, f"{value},1"]
        result = runner.invoke(main, [*path, *args, *given])
        what = f"subdiv {' '.join([*path, *given])}"
        try:
            if result.exception is not None and not isinstance(result.exception, SystemExit):
                raise AssertionError(f"{what}: {result.exception!r}")
            check(result.exit_code, result.stderr, what)
        except AssertionError as err:
            failures.append(str(err).split("\n")[0])
    assert not failures, "\n".join(failures)


def _run(args: list[str], **kwargs: object) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "subdiv", *args], text=True,
                          stderr=subprocess.PIPE, timeout=300,
                          env={"PYTHONPATH": PYTHONPATH, "PATH": "/usr/bin:/bin",
                               "MPLBACKEND": "Agg"}, **kwargs)  # type: ignore[call-overload]


@pytest.mark.parametrize("path", sorted(COMMANDS), ids=" ".join)
def test_closed_stdout(path: tuple[str, ...], files: dict[str, str]) -> None:
    args = base(path, files, out="-")
    if args is None:
        pytest.skip("serve runs until stopped")
    done = _run([*path, *args], stdout=subprocess.DEVNULL, preexec_fn=lambda: os.close(1))
    check(done.returncode, done.stderr, f"subdiv {' '.join([*path, *args])} >&-")


@pytest.mark.parametrize("path", sorted(COMMANDS), ids=" ".join)
def test_full_device(path: tuple[str, ...], files: dict[str, str]) -> None:
    args = base(path, files, out="/dev/full")
    if args is None:
        pytest.skip("serve runs until stopped")
    with open("/dev/full", "w") as full:  # stdout on a full device, and -o /dev/full
        done = _run([*path, *args], stdout=full)
    check(done.returncode, done.stderr, f"subdiv {' '.join([*path, *args])} >/dev/full")


FORMAT_COMMANDS = sorted(path for path, command in COMMANDS.items()
                         if any("--format" in p.opts for p in command.params)
                         and any("-o" in p.opts for p in command.params))


@pytest.mark.parametrize("path", FORMAT_COMMANDS, ids=" ".join)
def test_full_device_named_with_its_format(path: tuple[str, ...],
                                           files: dict[str, str]) -> None:
    """``-o /dev/full --format F``: the write itself fails, with one line naming the file."""
    args = base(path, files, out="/dev/full")
    assert args is not None
    fmt = "obj" if path == ("surface",) else "csv"
    done = _run([*path, *args, "--format", fmt], stdout=subprocess.DEVNULL)
    check(done.returncode, done.stderr, f"subdiv {' '.join(path)} -o /dev/full --format {fmt}")
    assert done.returncode == 2
    assert "/dev/full" in done.stderr and "No space left on device" in done.stderr, done.stderr


@pytest.mark.parametrize("args", [["--help"], ["--version"], ["refine", "--help"],
                                  ["verify", "--help"]], ids=" ".join)
@pytest.mark.parametrize("target", ["closed", "full"])
def test_help_into_a_closed_or_full_stdout_is_one_line(args: list[str], target: str) -> None:
    if target == "closed":
        done = _run(args, stdout=subprocess.DEVNULL, preexec_fn=lambda: os.close(1))
    else:
        with open("/dev/full", "w") as full:
            done = _run(args, stdout=full)
    check(done.returncode, done.stderr, f"subdiv {' '.join(args)} ({target} stdout)")
    assert done.returncode == 2 and "internal error" not in done.stderr, done.stderr


def test_bare_subdiv_prints_the_help() -> None:
    done = subprocess.run([sys.executable, "-m", "subdiv"], capture_output=True, text=True,
                          env={"PYTHONPATH": PYTHONPATH, "PATH": "/usr/bin:/bin"},
                          timeout=120)
    assert done.returncode == 0 and done.stderr == "", done.stderr
    assert done.stdout.startswith("Usage: ") and "Commands:" in done.stdout


@pytest.mark.parametrize("args", [
    ["refine", "chaikin", "-p", "q" * 300 + "=1", "-i", "star"],
    ["refine", "chaikin", "-i", "/tmp/" + "a" * 300 + ".csv"],
    ["refine", "q" * 300, "-i", "star"],
    ["q" * 300],
], ids=["long -p name", "long -i path", "long scheme", "long command"])
def test_errors_echoing_long_input_stay_short(args: list[str]) -> None:
    result = CliRunner().invoke(main, args)
    check(result.exit_code, result.stderr, "long input")
    assert result.exit_code == 2 and len(result.stderr.strip()) <= 300, result.stderr


def test_no_minus_zero_in_text_outputs(tmp_path: Path) -> None:
    """-0.0 (star's bottom point, a limit stencil's cancellation) is written as 0.0."""
    out = tmp_path / "l.csv"
    for args in (["data", "star"], ["limit", "four-point", "-i", "star", "-o", str(out)],
                 ["fit", "four-point", "-i", "star", "-o", str(out)]):
        result = CliRunner().invoke(main, args)
        assert result.exit_code == 0, result.stderr
        text = result.stdout if args[0] == "data" else out.read_text()
        cells = [c for line in text.splitlines() for c in line.split(",")]
        assert "-0.0" not in cells and "-0" not in cells, args
