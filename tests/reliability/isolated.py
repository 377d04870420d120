"""Run a snippet in a fresh interpreter and report how it ended, its time and its peak memory.

The one helper for peak-memory measurements: the reliability tests use it, and so do
``benchmarks/refusals.py`` and ``benchmarks/kernel_limits.py`` (which put this folder on
``sys.path``). A snippet that aborts the process (a Rust allocation failure, a segfault)
fails the test that ran it instead of killing pytest.

The child imports numpy, sympy and subdiv (with the modules the snippets use), runs
``setup``, warms up one refinement, and then takes its baseline: the peak RSS so far
(``VmHWM``, the same as ``ru_maxrss``). It runs the snippet inside ``try``; the snippet may
call ``report(**fields)`` (which also records the peak and the time so far) and
``outcome(fn)`` (which reports how ``fn()`` ended). The last line it prints is one JSON
object:

* ``outcome``: ``"ok"``, or the names of the exception's classes (its MRO, so
  ``"SubdivError" in outcome.split()`` asks for any subclass);
* ``message``: the exception's text (2000 characters at most);
* ``growth`` (bytes) and ``mib``: the growth of the peak RSS over the baseline;
* ``cpu`` (CPU seconds) and ``seconds`` (wall seconds) of the snippet;
* and the fields of the last ``report(...)``, which take precedence (``mib`` and
  ``seconds`` then measure up to that call).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any

PYTHON_DIR = Path(__file__).resolve().parents[2] / "python"

PRELUDE = """
import json, resource, sys, time, warnings
import numpy as np, sympy
import subdiv
import subdiv.analysis.fractal, subdiv.analysis.ranges, subdiv.core.parse
from subdiv import _kernel
from subdiv.core.errors import SubdivError

def _hwm():
    with open('/proc/self/status') as f:
        for line in f:
            if line.startswith('VmHWM:'):
                return int(line.split()[1]) * 1024
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024

def _rss_mib():
    return _hwm() / 2**20

_FIELDS = {}

def report(**fields):
    fields.update(mib=_rss_mib() - BASE, seconds=time.perf_counter() - T0)
    _FIELDS.clear()
    _FIELDS.update(fields)

def outcome(fn):
    try:
        fn()
    except BaseException as err:  # what a caller would see, BaseException included
        report(error=type(err).__name__, subdiv=isinstance(err, SubdivError),
               exception=isinstance(err, Exception), message=str(err)[:400])
    else:
        report(error=None)
"""

BODY = """
{setup}
subdiv.refine("chaikin", np.eye(4, 2))
BASE = _rss_mib()
T0 = time.perf_counter()
_CPU0 = time.process_time()
_RESULT = {{'outcome': 'ok', 'message': ''}}
try:
{body}
except BaseException as err:
    _RESULT.update(outcome=' '.join(c.__name__ for c in type(err).__mro__),
                   message=str(err)[:2000])
_RESULT.update(growth=_hwm() - int(BASE * 2**20), mib=_rss_mib() - BASE,
               cpu=time.process_time() - _CPU0, seconds=time.perf_counter() - T0)
_RESULT.update(_FIELDS)
print("REPORT " + json.dumps(_RESULT), flush=True)
"""


def run_isolated(code: str, *, setup: str = "", timeout: float = 120,
                 memory_limit_mib: int | None = None, env: dict[str, str] | None = None,
                 check: bool = True) -> dict[str, Any]:
    """Run ``code`` (statements) in a fresh interpreter; return its report (see the module).

    ``memory_limit_mib`` caps the address space (``RLIMIT_AS``) of the whole child, so an
    allocation the code should never attempt fails there instead of swapping the machine.
    ``env`` adds environment variables. With ``check`` (the default) a child that dies is an
    assertion error; without, the report is ``{"outcome": "died (RC)", ...}``.
    """
    script = PRELUDE + BODY.format(setup=textwrap.dedent(setup),
                                   body=textwrap.indent(textwrap.dedent(code), "    "))
    child_env = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [str(PYTHON_DIR), *filter(None, [os.environ.get("PYTHONPATH")])]),
        RUST_BACKTRACE="0", **(env or {}))

    def limit() -> None:
        if memory_limit_mib is not None:
            import resource

            size = memory_limit_mib * 2**20
            resource.setrlimit(resource.RLIMIT_AS, (size, size))

    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=timeout, env=child_env, preexec_fn=limit)
    reports = [line for line in proc.stdout.splitlines() if line.startswith("REPORT ")]
    if not check and (proc.returncode != 0 or not reports):
        return {"outcome": f"died ({proc.returncode})", "message": proc.stderr[-400:],
                "growth": 0, "mib": 0.0, "cpu": 0.0, "seconds": 0.0}
    assert proc.returncode == 0, (
        f"the process died (exit {proc.returncode}):\n{proc.stderr[-3000:]}")
    assert reports, f"no report:\n{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}"
    return json.loads(reports[-1][len("REPORT "):])
