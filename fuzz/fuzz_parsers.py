"""Coverage-guided fuzzing of subdiv's text parsers (atheris), with a hypothesis fallback.

Each input is one selector byte and UTF-8 text. The selector picks the entry point:
``parse_expression``, ``parse_mask``, ``parse_rules``, ``parse_assignment``, or the paths
that expand what they parse (``Scheme.from_mask``, ``Scheme.from_rules``, binding a
parameter). The promise checked: every text gives a value or a ``SubdivError`` (a
``ParseError`` from the bare parsers), within :data:`TIME_CAP` seconds. Anything else (another
exception, a hang) is a crash; atheris then writes the input to ``crash-<hash>``, which
belongs in ``fuzz/corpus/parsers/`` so that the test suite replays it.

Run::

    python fuzz/fuzz_parsers.py -max_total_time=20            # CI's time box
    python fuzz/fuzz_parsers.py -max_total_time=3600 -jobs=2  # longer, two processes

Options are libFuzzer's (``-runs=N``, ``-max_len=N``, ...). Without atheris installed the
same command runs hypothesis for the given ``-max_total_time`` (or ``-runs``).
"""

from __future__ import annotations

import os
import shutil
import signal
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
CORPUS = HERE / "corpus" / "parsers"
sys.path.insert(0, str(HERE.parent / "python"))

TIME_CAP = 10
"""Seconds one input may take before it counts as a hang (the caps aim at well under 1 s;
this is generous so a loaded machine does not report false hangs)."""
PARAMS = ("w", "t")

try:
    import atheris
except ImportError:  # the hypothesis fallback below needs nothing compiled
    atheris = None

if atheris is not None:
    with atheris.instrument_imports(include=["subdiv"]):
        import subdiv.core.mask
        import subdiv.core.parse
        import subdiv.core.scheme
else:  # pragma: no cover - depends on what is installed
    import subdiv.core.mask
    import subdiv.core.parse
    import subdiv.core.scheme

from subdiv.core.catalog import scheme as catalogue_scheme  # noqa: E402
from subdiv.core.errors import ParseError, SubdivError  # noqa: E402

parse = subdiv.core.parse
Scheme = subdiv.core.scheme.Scheme
_FAMILY = catalogue_scheme("wang-li-2018")

TARGETS: list[tuple[str, Any, type[Exception]]] = [
    ("parse_expression", lambda s: parse.parse_expression(s, PARAMS), ParseError),
    ("parse_mask", lambda s: parse.parse_mask(s, PARAMS), ParseError),
    ("parse_rules", lambda s: parse.parse_rules(s, PARAMS), ParseError),
    ("parse_assignment", lambda s: parse.parse_assignment(s, PARAMS), ParseError),
    ("Scheme.from_mask", lambda s: Scheme.from_mask(s, params=PARAMS), SubdivError),
    ("Scheme.from_rules", lambda s: Scheme.from_rules(s, params=PARAMS), SubdivError),
    ("bind", lambda s: _FAMILY.bind(t=s), SubdivError),
]


class HangError(Exception):
    """An input ran past TIME_CAP: the work it caused was not bounded."""


def _on_alarm(signum: int, frame: object) -> None:
    raise HangError(f"no answer within {TIME_CAP} s")


def check_one(data: bytes) -> None:
    """Run one fuzz input; raise on anything but a value or the allowed error."""
    if not data:
        return
    name, target, allowed = TARGETS[data[0] % len(TARGETS)]
    text = data[1:].decode("utf-8", errors="replace")
    previous = signal.signal(signal.SIGALRM, _on_alarm)
    signal.alarm(TIME_CAP)
    try:
        target(text)
    except allowed:
        pass
    except HangError as err:
        raise HangError(f"{name}({text[:200]!r}): {err}") from None
    except Exception as err:
        raise AssertionError(f"{name}({text[:200]!r}) raised {type(err).__name__}: "
                             f"{str(err)[:300]}") from err
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


def _options(argv: list[str]) -> dict[str, str]:
    return dict(a[1:].split("=", 1) for a in argv if a.startswith("-") and "=" in a)


def _run_hypothesis(argv: list[str]) -> None:  # pragma: no cover - fallback path
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    opts = _options(argv)
    budget = float(opts.get("max_total_time", 20))
    runs = int(opts.get("runs", 10**9))
    end = time.monotonic() + budget
    grammar = st.lists(st.sampled_from(["1", "2", "w", "t", "sqrt(", "(", ")", "^", "+",
                                        "-", "*", "/", "[", "]", ",", "P_{", "}", "i",
                                        "=", "^{", "64", "10^9"]), max_size=40).map("".join)

    @settings(max_examples=runs, deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(st.integers(0, 255), st.one_of(grammar, st.text(max_size=60)))
    def one(selector: int, text: str) -> None:
        if time.monotonic() > end:
            return
        check_one(bytes([selector]) + text.encode())

    for seed in sorted(CORPUS.glob("*")):
        check_one(seed.read_bytes())
    while time.monotonic() < end and runs > 0:
        one()
        runs -= 1
    print(f"hypothesis fallback: no failure in {budget:g} s")


def main(argv: list[str]) -> None:
    """Fuzz with atheris (corpus seeds copied to a scratch folder), else hypothesis."""
    if atheris is None:
        _run_hypothesis(argv)
        return
    args = list(argv)
    scratch = None
    if not any(not a.startswith("-") for a in args[1:]):  # no corpus folder given
        scratch = tempfile.mkdtemp(prefix="subdiv-fuzz-parsers-")
        for seed in CORPUS.glob("*"):
            shutil.copy(seed, scratch)
        args.append(scratch)
    if not any(a.startswith("-timeout=") for a in args):
        args.append(f"-timeout={TIME_CAP + 5}")
    try:
        atheris.Setup(args, check_one)
        atheris.Fuzz()
    finally:
        if scratch is not None:
            shutil.rmtree(scratch, ignore_errors=True)


if __name__ == "__main__":
    os.environ.setdefault("PYTHONHASHSEED", "0")
    main(sys.argv)
