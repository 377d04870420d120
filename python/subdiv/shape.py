"""``subdiv.shape``: the short path of :mod:`subdiv.analysis.shape`, the shape-preservation
checks (check, induction_bound, verify, preservation_bound).

``import subdiv.shape`` and ``from subdiv.shape import ...`` give that module itself, not a
copy: this file puts it in ``sys.modules`` under its own name while it is imported.

Examples
--------
>>> import subdiv.shape
>>> import subdiv.analysis.shape
>>> subdiv.shape is subdiv.analysis.shape
True
>>> from subdiv.shape import check
"""

from __future__ import annotations

import sys

from subdiv.analysis import shape as _module

sys.modules[__name__] = _module
