"""Exact work and time budgets outside the kernel (issue 11, audit H1, H2, H3 fractal, H5):
each heavy input is refused with a SubdivError in a fresh interpreter, and the refusal
grows its peak RSS by less than 100 MiB (the audit saw 0.9-5.2 GiB before the fix)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from subdiv.analysis.jsr import DEFAULT_TIME_LIMIT, JSRError, joint_spectral_radius
from subdiv.core.errors import SubdivError

from .isolated import run_isolated

MiB = 2**20
HEAVY = {
    "radicals ^32 bound to t": """
        subdiv.scheme('wang-li-2018').bind(t='(sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7))^32')""",
    "six radicals ^64 bound to t": """
        subdiv.scheme('wang-li-2018').bind(
            t='(sqrt(2)+sqrt(3)+sqrt(5)+sqrt(7)+sqrt(11)+sqrt(13))^64')""",
    "(a+b+c+d)^32 in a mask": """
        subdiv.Scheme.from_mask('[(a+b+c+d)^32, 1, 1]', params=list('abcd'))""",
    "(a+...+h)^64 in a mask": """
        subdiv.Scheme.from_mask('[(a+b+c+d+e+f+g+h)^64, 1, 1]', params=list('abcdefgh'))""",
    "rule arity 10^9": """
        subdiv.parse_rules('P_{10^9 i} = P_i')""",
    "rule offset 10^64": """
        subdiv.Scheme.from_rules('P_{2i} = P_{i+10^64}, P_{2i+1} = P_i')""",
    "sparse rules spanning 10^9": """
        subdiv.Mask.from_rules({0: {0: 1, 10**9: 1}, 1: {0: 1}}, arity=2)""",
    "fractal_report 60 levels": """
        subdiv.analysis.fractal.fractal_report('chaikin', np.eye(5, 2), levels=60)""",
}


@pytest.mark.parametrize("case", sorted(HEAVY))
def test_heavy_exact_input_is_refused_within_memory(case: str) -> None:
    out = run_isolated(HEAVY[case], memory_limit_mib=3072)  # a runaway fails, never swaps
    assert "SubdivError" in out["outcome"].split(), out
    assert out["growth"] < 100 * MiB, f"{case}: peak RSS grew {out['growth'] / MiB:.0f} MiB"


def test_fractal_report_refuses_before_the_first_level() -> None:
    from subdiv.analysis import fractal
    from subdiv.core.errors import MemoryBudgetError

    calls = []
    real = fractal.subdiv_refine
    try:
        fractal.subdiv_refine = lambda *a, **k: calls.append(1) or real(*a, **k)
        with pytest.raises(MemoryBudgetError, match=r"level 22 of 60"):
            fractal.fractal_report("chaikin", np.eye(5, 2), levels=60)
        # 6 arrays of (5 points + 4 taps) * 2^level points x 2 coordinates x 8 bytes:
        # 1728 bytes at level 1, 3456 at level 2
        with pytest.raises(MemoryBudgetError, match=r"level 2 of 4 .*3,456 bytes"):
            fractal.fractal_report("chaikin", np.eye(5, 2), levels=4, memory_limit=2000)
    finally:
        fractal.subdiv_refine = real
    assert calls == []  # nothing was refined
    report = fractal.fractal_report("chaikin", np.eye(5, 2), levels=9)
    assert report.levels == 9


@pytest.mark.parametrize("levels", [0, -1, 2.5, True])
def test_fractal_report_checks_levels(levels: object) -> None:
    from subdiv.analysis.fractal import fractal_report

    with pytest.raises(SubdivError, match=r"levels"):
        fractal_report("chaikin", np.eye(5, 2), levels=levels)


# time budgets -----------------------------------------------------------------------

def test_jsr_time_limit_stops_with_bounds() -> None:
    rng = np.random.default_rng(3)
    mats = rng.standard_normal((2, 40, 40))
    res = joint_spectral_radius(mats, time_limit=0.2)
    assert res.budget_hit == "time" and not res.exact
    # the bounds it returns are still bounds: the spectral radius of each matrix is below
    # the upper bound and at most the lower bound's witness
    radii = [max(abs(np.linalg.eigvals(m))) for m in mats]
    assert max(radii) <= res.upper * (1 + 1e-9)
    assert res.lower >= max(radii) * (1 - 1e-9)
    assert DEFAULT_TIME_LIMIT == 20.0


@pytest.mark.parametrize("bad", [0, -1, math.nan, math.inf, True, "1"])
def test_time_limit_must_be_positive_and_finite(bad: object) -> None:
    with pytest.raises(JSRError, match=r"time_limit"):
        joint_spectral_radius(np.eye(2)[None], time_limit=bad)


def test_refusals_benchmark_smoke() -> None:
    import re
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[2] / "benchmarks" / "refusals.py"
    out = subprocess.run([sys.executable, str(script), "--smoke"], capture_output=True,
                         text=True, timeout=300, check=True).stdout
    assert re.search(r"bind t=.*WorkLimitError\s+[\d.]+\s+[\d.]+\s+[\d.]+\s+\d+x", out), out
    assert "ParseError" in out and "MemoryBudgetError" in out


def test_fractal_report_budget_is_capped_by_what_the_machine_holds() -> None:
    from subdiv.analysis import fractal
    from subdiv.core.errors import MemoryBudgetError
    from subdiv.refinement.refine import machine_memory_bytes

    if machine_memory_bytes() is None:
        pytest.skip("the machine's memory is not known here")
    with pytest.raises(MemoryBudgetError, match="what this process can allocate"):
        fractal.fractal_report("chaikin", np.eye(5, 2), levels=60, memory_limit=2**80)
