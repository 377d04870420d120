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


# to_limit: project_to_limit allocated output-sized temporaries outside any budget (the audit
# measured 2.1-2.3x); it now accumulates chunk by chunk into its output -------------------

PROJECT = """
    from subdiv.analysis.limit import limit_stencil, project_to_limit, projection_workspace_bytes
    P = subdiv.refine("chaikin", np.random.default_rng(0).random((1000, 2)), 12)  # 62.5 MiB
    workspace = projection_workspace_bytes("chaikin", 2)
    stencil = limit_stencil("chaikin", 0)
    def reference(points):  # the position stencil by whole-array rolls (independent)
        return sum(w * np.roll(points, -o, axis=0)
                   for o, w in zip(stencil.offsets, stencil.as_float()))
"""


def test_to_limit_stays_within_its_budget() -> None:
    got = run_isolated("""
        before = _rss_mib() - BASE
        limit = P.nbytes + workspace
        Q = project_to_limit("chaikin", P, 12, memory_limit=limit)
        report(before=before, limit_mib=limit / 2**20, out_mib=P.nbytes / 2**20)
        assert np.allclose(Q, reference(P), rtol=0, atol=1e-12)
    """, setup=PROJECT)
    assert got["outcome"] == "ok", got
    assert got["mib"] - got["before"] <= got["limit_mib"] + SLACK_MIB, got
    assert got["limit_mib"] - got["out_mib"] < 8, got  # the workspace is a few MiB


def test_to_limit_in_place_needs_only_the_workspace() -> None:
    got = run_isolated("""
        expected = reference(P)[:5000].copy()
        before = _rss_mib() - BASE
        Q = project_to_limit("chaikin", P, 12, out=P, memory_limit=workspace)
        report(before=before, limit_mib=workspace / 2**20, same=Q is P)
        assert np.allclose(P[:5000], expected, rtol=0, atol=1e-12)
    """, setup=PROJECT)
    assert got["outcome"] == "ok" and got["same"], got
    assert got["mib"] - got["before"] <= got["limit_mib"] + SLACK_MIB, got


def test_to_limit_of_a_batch_stays_within_its_budget() -> None:
    # a batch was projected curve by curve and stacked: twice the output
    got = run_isolated("""
        B = P.reshape(4, -1, 2)
        before = _rss_mib() - BASE
        limit = B.nbytes + workspace
        Q = project_to_limit("chaikin", B, memory_limit=limit, closed=False)
        report(before=before, limit_mib=limit / 2**20)
    """, setup=PROJECT)
    assert got["outcome"] == "ok", got
    assert got["mib"] - got["before"] <= got["limit_mib"] + SLACK_MIB, got


def test_to_limit_over_its_budget_is_refused_before_allocating() -> None:
    got = run_isolated("""
        before = _rss_mib() - BASE
        outcome(lambda: project_to_limit("chaikin", P, memory_limit=P.nbytes // 2))
        _FIELDS["before"] = before
    """, setup=PROJECT)
    assert got["error"] == "MemoryBudgetError" and got["subdiv"], got
    assert "projection onto the limit curve" in got["message"], got
    assert got["mib"] - got["before"] < 2, got


def test_to_limit_refusal_in_process_names_the_budget() -> None:
    from subdiv.analysis.limit import project_to_limit

    P = np.zeros((1000, 2))
    with pytest.raises(MemoryBudgetError, match="over the memory budget"):
        project_to_limit("chaikin", P, memory_limit=P.nbytes)  # output fits, workspace not
    project_to_limit("chaikin", P, out=P.copy(), memory_limit=2**23)  # in a given buffer


def test_cli_to_limit_stays_within_memory_limit(tmp_path) -> None:
    # subdiv refine --to-limit: refine's output and parameters, the projection and the write
    # together within --memory-limit (before: the output three times besides)
    src = tmp_path / "in.npy"
    np.save(src, np.random.default_rng(1).random((100, 2)))
    got = run_isolated(f"""
        from subdiv.cli.main import main
        try:
            main(["refine", "chaikin", "-k", "16", "-i", {str(src)!r}, "-o",
                  {str(tmp_path / "out.npy")!r}, "--to-limit", "--memory-limit", "200"],
                 standalone_mode=False)
        except SystemExit as err:
            assert not err.code, err.code
        report(points=np.load({str(tmp_path / "out.npy")!r}, mmap_mode="r").shape[0])
    """)
    assert got["outcome"] == "ok" and got["points"] >= 99 * 2**16, got  # open: 99 segments
    assert got["mib"] <= 200 + SLACK_MIB, got


# numpy backend with a huge memory_limit: it grew level by level past 5 GiB; now every
# backend refuses what the machine (memory, RLIMIT_AS) cannot hold, before the first level --

@pytest.mark.parametrize("closed", [True, False])
@pytest.mark.parametrize("backend", ["numpy", "rust"])
def test_a_huge_memory_limit_is_capped_by_the_machine(backend: str, closed: bool) -> None:
    got = run_isolated(f"""
        outcome(lambda: subdiv.refine("chaikin", np.zeros((4, 2)), 40, closed={closed},
                                      memory_limit=2**80, backend={backend!r}))
    """, memory_limit_mib=2048)
    assert got["error"] == "MemoryBudgetError" and got["subdiv"], got
    assert "more than this process can allocate" in got["message"], got
    assert got["mib"] < 20, got


@pytest.mark.parametrize("backend", ["numpy", "rust"])
def test_the_address_space_limit_caps_the_budget(backend: str) -> None:
    # 1.5-2.5 GiB needed, 1 GiB of address space: refused up front, not part-way
    got = run_isolated(f"""
        outcome(lambda: subdiv.refine("chaikin", np.zeros((1000, 2)), 16, closed=False,
                                      memory_limit=2**40, backend={backend!r}))
    """, memory_limit_mib=1024)
    assert got["error"] == "MemoryBudgetError", got
    assert "address-space limit" in got["message"], got
    assert got["mib"] < 20, got


def test_machine_memory_is_known_and_positive() -> None:
    from subdiv.core.budget import machine_memory_bytes
    from subdiv.refinement import refine as refine_module

    cap = machine_memory_bytes()
    assert refine_module.machine_memory_bytes is machine_memory_bytes  # the old name works
    assert cap is not None and cap > 2**26


@pytest.mark.parametrize("text, capped", [("1073741824\n", True), ("max\n", False),
                                          ("9223372036854771712\n", False)])
def test_a_container_memory_limit_caps_the_machine(tmp_path, monkeypatch, text: str,
                                                   capped: bool) -> None:
    # a cgroup limit kills the process past it instead of refusing an allocation
    from subdiv.core import budget

    limit_file = tmp_path / "memory.max"
    limit_file.write_text(text)
    budget._physical_memory_bytes.cache_clear()
    monkeypatch.setattr(budget, "CGROUP_LIMIT_FILES", (str(limit_file),))
    try:
        physical = budget._physical_memory_bytes()
    finally:
        budget._physical_memory_bytes.cache_clear()
    assert (physical == 2**30) == capped and physical >= 2**30
