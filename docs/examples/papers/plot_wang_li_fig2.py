"""
Wang & Li (2018), figure 2
==========================

The Wang-Li curves for t = 0, 0.25, 0.4, 0.5, 0.75 and 1 on a second polygon.

The drawing is ``FIGURES["wang-li-fig2"]`` (:data:`subdiv.plotting.figures.FIGURES`), the
code behind ``subdiv figures --only wang-li-fig2``, which also writes
``docs/figures/wang-li-fig2.png`` (the README's copy).
"""

from subdiv.plotting.figures import FIGURES

fig = FIGURES["wang-li-fig2"]()
