"""Run a snippet in a fresh interpreter and report how it ended, its time and its peak memory.

A snippet that aborts the process (a Rust allocation failure, a segfault) fails the test that
ran it instead of killing pytest. ``ru_maxrss`` is the process's high-water mark, so the
growth over the baseline taken after the imports and a warm-up refinement is the snippet's
peak memory above the interpreter's baseline.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

PYTHON_DIR = Path(__file__).resolve().parents[2] / "python"

PRELUDE = """
import json, resource, time, warnings
import numpy as np
import subdiv
from subdiv import _kernel
from subdiv.core.errors import SubdivError

def _rss_mib():
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024

subdiv.refine("chaikin", np.eye(4, 2))
BASE = _rss_mib()
T0 = time.perf_counter()

def report(**fields):
    fields.update(mib=_rss_mib() - BASE, seconds=time.perf_counter() - T0)
    print("REPORT " + json.dumps(fields), flush=True)

def outcome(fn):
    try:
        fn()
    except BaseException as err:  # what a caller would see, BaseException included
        report(error=type(err).__name__, subdiv=isinstance(err, SubdivError),
               exception=isinstance(err, Exception), message=str(err)[:400])
    else:
        report(error=None)
"""


def run_isolated(code: str, timeout: float = 120, memory_limit_mib: int | None = None) -> dict:
    """Run ``code`` after :data:`PRELUDE`; return its last ``report(...)`` as a dict.

    ``memory_limit_mib`` caps the address space (``RLIMIT_AS``), so an allocation the code
    should never attempt fails there instead of swapping the machine.
    """
    script = PRELUDE + "\n" + textwrap.dedent(code)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(PYTHON_DIR), *filter(None, [os.environ.get("PYTHONPATH")])]),
        RUST_BACKTRACE="0")

    def limit() -> None:
        if memory_limit_mib is not None:
            import resource

            size = memory_limit_mib * 2**20
            resource.setrlimit(resource.RLIMIT_AS, (size, size))

    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=timeout, env=env, preexec_fn=limit)
    assert proc.returncode == 0, (
        f"the process died (exit {proc.returncode}):\n{proc.stderr[-3000:]}")
    reports = [line for line in proc.stdout.splitlines() if line.startswith("REPORT ")]
    assert reports, f"no report:\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}"
    return json.loads(reports[-1][len("REPORT "):])
