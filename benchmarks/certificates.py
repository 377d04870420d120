"""Benchmark: checking certificates of alpha, against the floating-point analysis that made
them, in one run.

Run with ``.venv/bin/python benchmarks/certificates.py``. For a five-point scheme (the
Tan-Wang-Shi family at its default u = 1, v = 0: exact mode) and the six-point scheme
(rounded mode, more vertices), and then every catalogue scheme at its defaults, it prints
the time to check the certificate with :func:`subdiv.checker.verify` (target: under 1 s
for the five-point scheme), the time to make it, and the ratio of the check to the anchor:
the floating-point :func:`~subdiv.analysis.regularity.hoelder_regularity` without
certification, measured in the same run.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _timing import best_time

from subdiv.analysis.certificates import hoelder_certificate
from subdiv.analysis.regularity import hoelder_regularity
from subdiv.checker import verify
from subdiv.core.catalog import entry, names, scheme


def row(label: str, s: Any) -> str:
    mask = s.mask
    anchor = best_time(lambda: hoelder_regularity(s, certify=False), 3, warm=True)
    reg = hoelder_regularity(s, certify=False)
    make = best_time(lambda: hoelder_certificate(mask, reg.jsr), 3)
    cert = hoelder_certificate(mask, reg.jsr).certificate
    if cert is None:
        return f"| {label} | no certificate | | | |"
    check = best_time(lambda: verify(cert), 3)
    size = len(cert["polytope"]["vertices"])
    return (f"| {label} | {size} | {1e3 * check:.1f} | {1e3 * make:.1f} | "
            f"{1e3 * anchor:.1f} | {check / anchor:.2f} |")


if __name__ == "__main__":
    print("| scheme | vertices | check ms | make ms | float analysis ms (anchor) | "
          "check / anchor |")
    print("| --- | --- | --- | --- | --- | --- |")
    picks = [("five-point: tan-wang-shi-2017-four-point", scheme("tan-wang-shi-2017-four-point")),
             ("six-point (w = 3/256)", scheme("six-point", w="3/256"))]
    picks += [(name, scheme(name, **dict(entry(name).defaults))) for name in names()]
    for label, s in picks:
        print(row(label, s))
