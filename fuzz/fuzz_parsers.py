"""Coverage-guided fuzzing of subdiv's text parsers (atheris), with a hypothesis fallback.

Each input is one selector byte and UTF-8 text. The selector picks the entry point:
``parse_expression``, ``parse_mask``, ``parse_rules``, ``parse_assignment``, or the paths
that expand what they parse (``Scheme.from_mask``, ``Scheme.from_rules``, binding a
parameter). The promise checked: every text gives a value or a ``SubdivError`` (a
``ParseError`` from the bare parsers), within :data:`TIME_CAP` seconds. Anything else (another
exception, a hang) is a crash, written to ``fuzz/corpus/parsers/crash-<sha1>``, where the
test suite replays it (the command line and both modes: ``fuzz/_harness.py``).

Run::

    python fuzz/fuzz_parsers.py -max_total_time=20            # CI's time box
    python fuzz/fuzz_parsers.py -max_total_time=3600 -jobs=2  # longer, two processes

Options are libFuzzer's (``-runs=N``, ``-max_len=N``, ...). Without atheris installed the
same command runs hypothesis for the given ``-max_total_time`` (or ``-runs``).
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _harness import HangError, instrumented, main, time_cap  # the shared harness

CORPUS = Path(__file__).resolve().parent / "corpus" / "parsers"
PARAMS = ("w", "t")

with instrumented(__name__ == "__main__", ["subdiv"]):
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


def check_one(data: bytes) -> None:
    """Run one fuzz input; raise on anything but a value or the allowed error."""
    if not data:
        return
    name, target, allowed = TARGETS[data[0] % len(TARGETS)]
    text = data[1:].decode("utf-8", errors="replace")
    try:
        with time_cap():
            target(text)
    except allowed:
        pass
    except HangError as err:
        raise HangError(f"{name}({text[:200]!r}): {err}") from None
    except Exception as err:
        raise AssertionError(f"{name}({text[:200]!r}) raised {type(err).__name__}: "
                             f"{str(err)[:300]}") from err


def inputs() -> Any:
    """Hypothesis inputs: a selector byte and grammar-shaped or random text."""
    from hypothesis import strategies as st

    grammar = st.lists(st.sampled_from(["1", "2", "w", "t", "sqrt(", "(", ")", "^", "+",
                                        "-", "*", "/", "[", "]", ",", "P_{", "}", "i",
                                        "=", "^{", "64", "10^9"]), max_size=40).map("".join)
    return st.builds(lambda selector, text: bytes([selector]) + text.encode(),
                     st.integers(0, 255), st.one_of(grammar, st.text(max_size=60)))


if __name__ == "__main__":
    raise SystemExit(main(sys.argv, check_one, inputs, CORPUS))
