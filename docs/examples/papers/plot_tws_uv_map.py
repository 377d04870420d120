"""
Certified smoothness over (u, v) (Tan-Wang-Shi)
===============================================

The highest C^k the norm criterion certifies at each (u, v), with the exact polygons of
the L = 1 criterion.

The drawing is ``FIGURES["tws-uv-map"]`` (:data:`subdiv.plotting.figures.FIGURES`), the
code behind ``subdiv figures --only tws-uv-map``, which also writes
``docs/figures/tws-uv-map.png`` (the README's copy).
"""

from subdiv.plotting.figures import FIGURES

fig = FIGURES["tws-uv-map"]()
