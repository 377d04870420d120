"""Symbolic work has a budget (issue 20, item 8): masks of algebraic numbers that make sympy
run for minutes (many distinct surds, nested radicals, huge rationals) are answered or
refused within the time budget plus 1 s, by every command that does exact work and by the
Python API under :func:`subdiv.core.budget.symbolic_time_limit`.

The masks are drawn by hypothesis; the commands run in-process (click's CliRunner, the
main thread, as the console script runs them) with ``--symbolic-time-limit``. A refusal must
be one ``error:`` line naming the budget or another input limit, never a traceback. The
wall-time bound is the issue's requirement ("refuses within 1 s of it"); it has slack for a
loaded 2-core machine (:data:`SLACK`).
"""

from __future__ import annotations

import time

import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from subdiv.cli.main import main
from subdiv.core.budget import symbolic_time_limit
from subdiv.core.errors import SubdivError

BUDGET = 1.0
"""Seconds of symbolic work each call may take (``--symbolic-time-limit 1``)."""
SLACK = 1.0
"""The issue's 1 s beyond the budget: parsing, the refusal, start-up of the section."""
PRIMES = [p for p in range(2, 1700) if all(p % q for q in range(2, int(p**0.5) + 1))]


def _surd(index: int) -> str:
    return f"sqrt({PRIMES[index % len(PRIMES)]})"


surds = st.lists(st.integers(0, len(PRIMES) - 1), min_size=3, max_size=120, unique=True
                 ).map(lambda idx: [_surd(i) for i in idx])
nested = st.lists(st.tuples(st.integers(2, 400), st.integers(2, 400)), min_size=3,
                  max_size=30).map(lambda pairs: [f"sqrt({a} + sqrt({b}))" for a, b in pairs])
huge_rationals = st.lists(st.tuples(st.integers(10**40, 10**150), st.integers(10**40, 10**150)),
                          min_size=3, max_size=12).map(
    lambda pairs: [f"{a}/{b}" for a, b in pairs])
mixed = st.lists(st.one_of(st.integers(0, len(PRIMES) - 1).map(_surd),
                           st.integers(1, 99).map(lambda k: f"{k}/{k + 7}"),
                           st.tuples(st.integers(2, 50), st.integers(2, 50)).map(
                               lambda ab: f"(sqrt({ab[0]}) + sqrt({ab[1]}))^3")),
                 min_size=3, max_size=60)
MASKS = st.one_of(surds, nested, huge_rationals, mixed).map(lambda c: f"[{', '.join(c)}]")
"""Mask text: every shape of algebraic number the issue names, within the text caps."""

COMMANDS = {
    "show": [],
    "analyze": [],
    "regularity": [],
    "fit": ["-i", "star", "-o", "-"],
}

EXAMPLES = settings(max_examples=6, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


_WARMED: set[str] = set()


def _warm(command: str) -> None:
    """Run the command once on a small mask first: the bound is about exact work, not the
    first import of scipy or sympy's modules (seconds on a loaded machine)."""
    if command not in _WARMED:
        CliRunner().invoke(main, [command, "--mask", "[1, 2, 1]/2", *COMMANDS.get(command, [])])
        _WARMED.add(command)


def _run_cli(args: list[str]) -> tuple[float, int, str]:
    _warm(args[0])
    start = time.perf_counter()
    result = CliRunner().invoke(main, [*args, "--symbolic-time-limit", str(BUDGET)])
    elapsed = time.perf_counter() - start
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        raise AssertionError(f"subdiv {' '.join(args)[:120]}: {result.exception!r}")
    return elapsed, result.exit_code, result.stderr


def _check(elapsed: float, code: int, stderr: str, what: str) -> None:
    assert "Traceback" not in stderr and "internal error" not in stderr, (what, stderr)
    assert code in (0, 2), (what, code, stderr)
    if code == 2:
        errors = [line for line in stderr.splitlines() if line.startswith("error:")]
        assert len(errors) == 1, (what, stderr)
    assert elapsed <= BUDGET + SLACK, f"{what}: {elapsed:.2f} s for a {BUDGET:g} s budget"


@pytest.mark.parametrize("command", sorted(COMMANDS))
@EXAMPLES
@given(mask=MASKS)
def test_commands_answer_or_refuse_within_the_budget(command: str, mask: str) -> None:
    args = [command, "--mask", mask, *COMMANDS[command]]
    _check(*_run_cli(args), f"subdiv {command} --mask {mask[:80]}...")


@EXAMPLES
@given(coefficients=st.one_of(surds, mixed))
def test_ranges_answers_or_refuses_within_the_budget(coefficients: list[str]) -> None:
    """A one-parameter family: w multiplies every other coefficient."""
    terms = [f"({c})*w" if i % 2 else c for i, c in enumerate(coefficients)]
    args = ["ranges", "--mask", f"[{', '.join(terms)}]", "--mask-params", "w", "--over",
            "w", "--lmax", "1"]
    _check(*_run_cli(args), f"subdiv ranges --mask {terms[:3]}...")


@EXAMPLES
@given(mask=MASKS)
def test_python_api_answers_or_refuses_within_the_budget(mask: str) -> None:
    """The same work from Python: the scheme is read and analysed under the budget."""
    import subdiv
    from subdiv.analysis.symbols import analyse_symbol

    start = time.perf_counter()
    try:
        with symbolic_time_limit(BUDGET):
            analyse_symbol(subdiv.Scheme.from_mask(mask).mask)
    except SubdivError:
        pass
    elapsed = time.perf_counter() - start
    assert elapsed <= BUDGET + SLACK, f"analyse_symbol({mask[:80]}...): {elapsed:.2f} s"


def test_the_issue_example_is_refused_naming_the_flag() -> None:
    """`subdiv show --mask "[sqrt(2), ..., sqrt(257)]"` ran 10 minutes; now a refusal that
    says which budget and which flag raises it."""
    mask = "[" + ", ".join(f"sqrt({k})" for k in range(2, 258)) + "]"
    elapsed, code, stderr = _run_cli(["show", "--mask", mask])
    _check(elapsed, code, stderr, "subdiv show --mask [sqrt(2), ..., sqrt(257)]")
    assert code == 2 and "--symbolic-time-limit" in stderr and "budget" in stderr, stderr
