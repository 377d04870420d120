"""``subdiv.fractal``: the short path of :mod:`subdiv.analysis.fractal`, the fractal
diagnostics (fractal_report, box_counting_dimension).

``import subdiv.fractal`` and ``from subdiv.fractal import ...`` give that module itself, not a
copy: this file puts it in ``sys.modules`` under its own name while it is imported.

Examples
--------
>>> import subdiv.fractal
>>> import subdiv.analysis.fractal
>>> subdiv.fractal is subdiv.analysis.fractal
True
>>> from subdiv.fractal import fractal_report
"""

from __future__ import annotations

import sys

from subdiv.analysis import fractal as _module

sys.modules[__name__] = _module
