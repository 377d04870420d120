"""
Tan, Wang & Shi (2017), figure 3: convex data
=============================================

Scheme (5) on convex data sets, titled with the convexity condition's number.

The drawing is ``FIGURES["tws-fig3"]`` (:data:`subdiv.plotting.figures.FIGURES`), the
code behind ``subdiv figures --only tws-fig3``, which also writes
``docs/figures/tws-fig3.png`` (the README's copy).
"""

from subdiv.plotting.figures import FIGURES

fig = FIGURES["tws-fig3"]()
