"""The sweep engine: results files, resume after a kill, Dask, progress, time limits."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from subdiv.analysis import regularity
from subdiv.analysis import regularity_sweep as regularity_sweep_module
from subdiv.analysis.regularity import (
    SweepRun,
    exact_grid,
    hoelder_regularity,
    load_results,
    regularity_grid,
    regularity_sweep,
)
from subdiv.analysis.sweep import ResultsFileError, SweepStore, chunked, run_chunks
from subdiv.core.catalog import scheme


def _square(chunk: list[int]) -> list[int]:
    return [x * x for x in chunk]


def _slow_square(chunk: list[int]) -> list[int]:
    time.sleep(0.2)
    return [x * x for x in chunk]


def test_chunks_are_contiguous_and_cover_everything() -> None:
    items = list(range(103))
    for workers in (1, 2, 7, 200):
        chunks = chunked(items, workers)
        assert [x for c in chunks for x in c] == items
        assert max(len(c) for c in chunks) <= 16


@pytest.mark.parametrize("workers", [1, 2])
def test_run_chunks_keeps_the_order_and_reports_progress(workers: int) -> None:
    seen: list[tuple[int, int]] = []
    out = run_chunks(_square, list(range(40)), workers=workers,
                     progress=lambda d, t: seen.append((d, t)))
    assert out == [x * x for x in range(40)]
    assert seen[0] == (0, 40) and seen[-1] == (40, 40)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_time_limit_stops_with_what_finished() -> None:
    out = run_chunks(_slow_square, list(range(8)), workers=1, time_limit=0.3)
    done = [x for x in out if x is not None]
    assert 1 <= len(done) < 8
    assert out[: len(done)] == [x * x for x in range(len(done))]


def _mark_unless_first(chunk: list[tuple[str, int]]) -> list[int]:
    # the first item answers at once; any other sleeps, then leaves a file saying it
    # finished, which a worker stopped at once never writes
    for folder, i in chunk:
        if i:
            time.sleep(1.5)
            Path(folder, str(i)).write_text("finished")
    return [i for _, i in chunk]


def test_an_error_in_a_callback_stops_the_running_workers_at_once(tmp_path: Path) -> None:
    def fail(item: object, result: object) -> None:
        raise RuntimeError("callback failed")

    with pytest.raises(RuntimeError, match="callback failed"):
        run_chunks(_mark_unless_first, [(str(tmp_path), i) for i in range(4)], workers=2,
                   on_result=fail)
    time.sleep(2.5)  # longer than a running chunk needs to finish and leave its file
    assert list(tmp_path.iterdir()) == []


def test_store_refuses_another_sweep_and_an_unasked_overwrite(tmp_path: Path) -> None:
    path = tmp_path / "r.jsonl"
    SweepStore(path, {"scheme": "a"}, resume=False).append("1", [1.0])
    with pytest.raises(ResultsFileError, match="exists"):
        SweepStore(path, {"scheme": "a"}, resume=False)
    with pytest.raises(ResultsFileError, match="another sweep"):
        SweepStore(path, {"scheme": "b"}, resume=True)
    assert SweepStore(path, {"scheme": "a"}, resume=True).done == {"1": [1.0]}


def test_store_drops_a_torn_last_line(tmp_path: Path) -> None:
    path = tmp_path / "r.jsonl"
    store = SweepStore(path, {"scheme": "a"}, resume=False)
    store.append("1", [1.0])
    with open(path, "a") as fh:
        fh.write('{"key": "2", "val')  # killed while writing
    again = SweepStore(path, {"scheme": "a"}, resume=True)
    assert again.done == {"1": [1.0]}
    again.append("3", [3.0])
    lines = path.read_text().splitlines()
    assert [json.loads(x)["key"] for x in lines[1:]] == ["1", "3"]


def test_a_finished_sweep_is_not_recomputed(tmp_path: Path, monkeypatch) -> None:
    path = tmp_path / "w.jsonl"
    grid = exact_grid("0", "1/8", 5)
    first = regularity_sweep("four-point", "w", grid, run=SweepRun(workers=1, results=path))

    def boom(*args: object) -> None:
        raise AssertionError("a finished point was recomputed")

    monkeypatch.setattr(regularity_sweep_module, "_alpha_chunk", boom)
    again = regularity_sweep("four-point", "w", grid,
                             run=SweepRun(workers=1, results=path, resume=True))
    np.testing.assert_array_equal(first.alpha, again.alpha)
    np.testing.assert_array_equal(first.exact, again.exact)
    loaded = load_results(path)
    np.testing.assert_allclose(loaded.alpha, first.alpha)


def test_warm_start_changes_nothing_but_the_order_of_candidates() -> None:
    for t in ("-1", "1/3", "2"):
        s = scheme("wang-li-2018", t=t)
        cold = hoelder_regularity(s)
        for hint in [(0,), (1,), (0, 0, 1, 1), (5,)]:  # (5,) is out of range: ignored
            warm = hoelder_regularity(s, hint=hint)
            assert warm.exact == cold.exact
            assert warm.lower == pytest.approx(cold.lower, abs=1e-9)
            assert warm.upper == pytest.approx(cold.upper, abs=1e-9)


SCRIPT = textwrap.dedent("""
    import sys
    from subdiv.analysis.regularity import SweepRun, exact_grid, regularity_sweep
    grid = exact_grid("-1", "2.5", 36)
    run = SweepRun(workers=1, results=sys.argv[1], resume=True)
    s = regularity_sweep("wang-li-2018", "t", grid, run=run)
    print(s.missing)
""")


def test_a_killed_sweep_resumes_to_the_same_result(tmp_path: Path) -> None:
    path = tmp_path / "t.jsonl"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(sys.path)}
    proc = subprocess.Popen([sys.executable, "-c", SCRIPT, str(path)], env=env)
    deadline = time.monotonic() + 120
    try:
        while time.monotonic() < deadline:  # wait for a few finished points, then kill
            if path.exists() and len(path.read_text().splitlines()) >= 6:
                break
            if proc.poll() is not None:
                break
            time.sleep(0.05)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait()
    partial = len(path.read_text().splitlines()) - 1
    assert 1 <= partial < 36, "the kill should land inside the sweep"
    grid = exact_grid("-1", "2.5", 36)
    resumed = regularity_sweep("wang-li-2018", "t", grid,
                               run=SweepRun(workers=1, results=path, resume=True))
    fresh = regularity_sweep("wang-li-2018", "t", grid, workers=1)
    assert resumed.complete
    np.testing.assert_allclose(resumed.lower, fresh.lower, rtol=0, atol=1e-12)
    np.testing.assert_allclose(resumed.upper, fresh.upper, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(resumed.exact, fresh.exact)
    assert len(path.read_text().splitlines()) - 1 == 36


def test_partial_sweep_says_so() -> None:
    grid = exact_grid("-1", "2.5", 36)
    s = regularity_sweep("wang-li-2018", "t", grid, run=SweepRun(workers=1,
                                                                 time_limit=0.05))
    assert not s.complete and s.missing > 0
    assert int(np.isnan(s.alpha).sum()) >= s.missing
    assert s.to_dict()["complete"] is False


def test_dask_sweep_with_no_worker_answering_ends_at_its_time_limit() -> None:
    """A cluster whose workers never answer (here: none at all) ends the sweep at the time
    limit, partial, as a local sweep does; it used to wait for ever."""
    distributed = pytest.importorskip("distributed")
    grid = exact_grid("0", "1/8", 5)
    with distributed.LocalCluster(n_workers=0, processes=True, dashboard_address=None,
                                  host="127.0.0.1") as cluster:
        s = regularity_sweep("four-point", "w", grid,
                             run=SweepRun(scheduler=cluster.scheduler_address,
                                          time_limit=1.0))
    assert not s.complete and s.missing == 5


def test_dask_cluster_gives_the_local_result() -> None:
    distributed = pytest.importorskip("distributed")
    grid = exact_grid("0", "1/8", 9)
    local = regularity_sweep("four-point", "w", grid, workers=1)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, host="127.0.0.1") as cluster:
        # a time limit: a cluster whose workers die under load fails the test, not hangs
        run = SweepRun(scheduler=cluster.scheduler_address, time_limit=300)
        remote = regularity_sweep("four-point", "w", grid, run=run)
        two = regularity_grid("tan-wang-shi-2017", ("u", "v"), ["0", "1/8"], ["0", "1"],
                              run=run)
    np.testing.assert_array_equal(local.alpha, remote.alpha)
    np.testing.assert_array_equal(local.exact, remote.exact)
    here = regularity_grid("tan-wang-shi-2017", ("u", "v"), ["0", "1/8"], ["0", "1"],
                           workers=1)
    np.testing.assert_array_equal(here.alpha, two.alpha)


def test_the_grid_is_the_same_in_any_order_of_work() -> None:
    us, vs = ["0", "1/16", "1/8"], ["0", "1/2", "1"]
    serial = regularity_grid("tan-wang-shi-2017", ("u", "v"), us, vs, workers=1)
    for i, u in enumerate(us):
        for j, v in enumerate(vs):
            r = hoelder_regularity(scheme("tan-wang-shi-2017", u=u, v=v),
                                   regularity.DEFAULT_SWEEP_BUDGET)
            assert serial.alpha[i, j] == pytest.approx(r.alpha, abs=1e-9)
