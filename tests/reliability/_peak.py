"""Run a snippet in a fresh interpreter and report its outcome and peak memory.

The child imports subdiv, records its peak RSS (``VmHWM``), runs the snippet, and prints
the exception type (or ``ok``) with the growth of the peak RSS over that baseline. A crash
or a kill shows up as a non-zero return code, so the parent never shares its fate.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

PYTHON_DIR = Path(__file__).resolve().parents[2] / "python"

_CHILD = """
import json, resource, sys, time
def hwm():
    with open('/proc/self/status') as f:
        for line in f:
            if line.startswith('VmHWM:'):
                return int(line.split()[1]) * 1024
import numpy as np, sympy, subdiv
import subdiv.analysis.fractal, subdiv.analysis.ranges, subdiv.core.parse
resource.setrlimit(resource.RLIMIT_AS, ({cap}, {cap}))  # a runaway fails, never swaps
before = hwm()
outcome, message = 'ok', ''
start = time.process_time()
try:
{body}
except BaseException as err:
    outcome = ' '.join(c.__name__ for c in type(err).__mro__)
    message = str(err)[:2000]
print(json.dumps({{'outcome': outcome, 'message': message, 'growth': hwm() - before,
                  'cpu': time.process_time() - start}}))
"""


def run_isolated(body: str, cap_bytes: int = 3 * 1024**3, timeout: float = 120,
                 env: dict[str, str] | None = None) -> dict:
    """Run ``body`` (statements) in a child; return outcome, message, RSS growth, CPU s."""
    code = _CHILD.format(body=textwrap.indent(textwrap.dedent(body), "    "),
                         cap=cap_bytes)
    child_env = dict(os.environ, PYTHONPATH=str(PYTHON_DIR), **(env or {}))
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=timeout, env=child_env)
    assert proc.returncode == 0, f"child died ({proc.returncode}): {proc.stderr[-2000:]}"
    return json.loads(proc.stdout.strip().splitlines()[-1])
