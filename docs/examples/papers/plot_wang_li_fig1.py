"""
Wang & Li (2018), figure 1
==========================

The curves of the Wang-Li family for t = 0, 0.4, 0.5, 0.6 and 1 on one control polygon.

The drawing is ``FIGURES["wang-li-fig1"]`` (:data:`subdiv.plotting.figures.FIGURES`), the
code behind ``subdiv figures --only wang-li-fig1``, which also writes
``docs/figures/wang-li-fig1.png`` (the README's copy).
"""

from subdiv.plotting.figures import FIGURES

fig = FIGURES["wang-li-fig1"]()
