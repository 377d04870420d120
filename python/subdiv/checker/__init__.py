"""The independent checker of subdiv's certificates: :func:`verify`.

A certificate (a versioned JSON file, docs/certificates.md) states a claim about a mask
(its Hoelder exponent, a C^n norm criterion, its sum rules) with everything needed to
check it. :mod:`.check` recomputes the matrices and polynomials from the mask, in exact
rational arithmetic and arb balls, and imports nothing from :mod:`subdiv.analysis`
(tests/test_layers.py keeps it so).

Examples
--------
>>> from subdiv.checker import verify
>>> verify({"format": "subdiv-certificate", "version": 1, "claim": "sum-rules",
...         "mask": {"arity": 2, "start": 0, "coefficients": ["1", "1"]},
...         "sum_rules": 1, "quotient": ["1"]}).ok
True
"""

from __future__ import annotations

from subdiv.checker.check import FORMAT, VERSION, CertificateError, Verdict, verify
from subdiv.core.lazy import lazy_exports

__all__ = ["FORMAT", "VERSION", "CertificateError", "Verdict", "verify"]

# submodules load on first use: `subdiv.checker.ranges` works without importing it
__getattr__, __dir__ = lazy_exports(__name__, globals(), {})
