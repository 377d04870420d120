"""Threads: one shared pool for the process, ``threads`` clamped to the cores (issue 11, H4/E9).
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import subdiv
from subdiv.core.errors import SubdivWarning
from subdiv.refinement.refine import available_threads
from subdiv.refinement.stencil import StencilTable

from .isolated import run_isolated


def test_distinct_thread_counts_do_not_accumulate_os_threads() -> None:
    # one cached pool per distinct threads= value: 64 values left 2 082 OS threads
    got = run_isolated("""
        import os, warnings
        warnings.simplefilter("ignore")
        P = np.random.default_rng(0).normal(size=(5000, 2))
        before = len(os.listdir("/proc/self/task"))
        for t in range(1, 65):
            subdiv.refine("chaikin", P, 3, threads=t)
            subdiv.StencilTable.from_local([0, 1], [0.5, 0.5], 5000).apply(P, threads=t)
        after = len(os.listdir("/proc/self/task"))
        report(error=None, before=before, after=after, cores=_kernel.default_threads())
    """)
    # the warm-up refinement started the one pool; nothing is added per threads= value
    assert got["after"] <= got["before"] + 1, got
    assert got["after"] <= got["cores"] + 4, got


def test_threads_above_the_cores_are_clamped_with_a_warning() -> None:
    # threads=4096 started 4096 OS threads (21.9 s on 2 cores) or failed with ValueError
    P = np.random.default_rng(1).normal(size=(50, 2))
    want = subdiv.refine("chaikin", P, 4)
    with pytest.warns(SubdivWarning, match=f"using {available_threads()}"):
        got = subdiv.refine("chaikin", P, 4, threads=4096)
    assert np.array_equal(got, want)
    with pytest.warns(SubdivWarning):
        StencilTable.from_local([0, 1], [0.5, 0.5], 50).apply(P, threads=10**30)


def test_threads_within_the_cores_do_not_warn() -> None:
    P = np.random.default_rng(2).normal(size=(50, 2))
    with warnings.catch_warnings():
        warnings.simplefilter("error", SubdivWarning)
        subdiv.refine("chaikin", P, 2, threads=1)
        subdiv.refine("chaikin", P, 2, threads=available_threads())


def test_huge_thread_count_in_a_small_address_space_runs() -> None:
    # under RLIMIT_AS = 2 GiB, threads=4096 raised "ValueError: cannot start 4096 threads"
    got = run_isolated("""
        import warnings
        warnings.simplefilter("ignore")
        out = subdiv.refine("chaikin", np.eye(4, 2), 3, threads=4096)
        report(error=None, rows=out.shape[0])
    """, memory_limit_mib=2048)
    assert got == {**got, "error": None, "rows": 32}, got


def test_every_thread_count_gives_identical_results() -> None:
    P = np.random.default_rng(3).normal(size=(3, 3000, 3))
    want = subdiv.refine(subdiv.scheme("four-point", w="1/16"), P, 4, threads=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SubdivWarning)
        for t in (2, 3, 5, 64):
            got = subdiv.refine(subdiv.scheme("four-point", w="1/16"), P, 4, threads=t)
            assert np.array_equal(got, want), t
