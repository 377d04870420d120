"""The memory budget counts everything a refinement allocates (issue 11, H3, kernel part).

Peak memory is measured in a fresh interpreter (``ru_maxrss`` above the baseline after the
imports), against ``memory_limit``: what the budget lets through must stay within it, and
what it refuses must be refused before anything large is allocated.
"""

from __future__ import annotations

import numpy as np
import pytest

import subdiv
from subdiv.core.errors import MemoryBudgetError

from .isolated import run_isolated

MIB = 2**20
SLACK_MIB = 12  # allocator and page-table overhead, numpy's small temporaries


def test_kernel_tables_and_buffers_are_counted() -> None:
    # a 1000-tap mask on (4, 100000) points: 6 MiB of output took 1.24 GiB
    got = run_isolated("""
        mask = subdiv.Mask([1 / 500] * 1000, start=-500)
        P = np.zeros((4, 100_000))
        out_bytes = 8 * 4 * 100_000 * 8
        try:
            subdiv.refine(mask, P, memory_limit=out_bytes)
            refused = False
        except subdiv.MemoryBudgetError as err:
            refused = "tables" in str(err)
        refused_mib = _rss_mib() - BASE
        limit = 64 * 2**20
        out = subdiv.refine(mask, P, memory_limit=limit)
        report(error=None, refused=refused, refused_mib=refused_mib, limit_mib=limit / 2**20)
    """)
    assert got["refused"], got  # the output alone fits: the tables and buffers do not
    assert got["refused_mib"] < 20, got
    assert got["mib"] <= got["limit_mib"] + SLACK_MIB, got


@pytest.mark.parametrize("d", [1, 2])
def test_return_parameters_are_counted(d: int) -> None:
    # return_parameters=True peaked at 2.83x memory_limit (d = 1): only the output counted
    got = run_isolated(f"""
        P = np.zeros((1000, {d}))
        limit = ({d} + 1) * 32 * 2**20 + 4 * 2**20
        levels = 12  # 4.1 M points: output {d * 31} MiB + parameters 31 MiB
        out, t = subdiv.refine("chaikin", P, levels, return_parameters=True,
                               memory_limit=limit)
        try:
            subdiv.refine("chaikin", P, levels, return_parameters=True,
                          memory_limit=out.nbytes + 1024)
            refused = False
        except subdiv.MemoryBudgetError:
            refused = True
        report(error=None, refused=refused, limit_mib=limit / 2**20,
               params_ok=bool(t[0] < t[-1] and t.shape == (out.shape[0],)))
    """)
    assert got["refused"] and got["params_ok"], got
    assert got["mib"] <= got["limit_mib"] + SLACK_MIB, got


def test_refusals_allocate_nothing_large() -> None:
    got = run_isolated("""
        P = np.zeros((1000, 2))
        for kw in ({}, {"return_parameters": True}, {"backend": "numpy"},
                   {"dtype": np.float32}):
            try:
                subdiv.refine("chaikin", P, 30, memory_limit=2**30, **kw)
                raise SystemExit(f"not refused: {kw}")
            except subdiv.MemoryBudgetError:
                pass
        report(error=None)
    """)
    assert got["error"] is None and got["mib"] < 20, got


def test_budget_message_names_the_limit() -> None:
    with pytest.raises(MemoryBudgetError, match="memory budget"):
        subdiv.refine("chaikin", np.zeros((1000, 2)), 6, memory_limit=1000 * 64 * 16,
                      return_parameters=True)


def test_an_allocation_the_machine_refuses_is_a_budget_error() -> None:
    # memory_limit=2**80 with levels=40 raised numpy's MemoryError on the Rust path
    got = run_isolated("""
        outcome(lambda: subdiv.refine("chaikin", np.zeros((4, 2)), 40, memory_limit=2**80))
    """, memory_limit_mib=2048)
    assert got["error"] == "MemoryBudgetError" and got["subdiv"], got
    assert got["mib"] < 20, got
