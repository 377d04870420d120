"""
Tan, Wang & Shi (2017), figure 2: monotone data
===============================================

Scheme (5) of the paper on monotone data sets; each title gives the number that decides
whether the paper's sufficient condition holds.

The drawing is ``FIGURES["tws-fig2"]`` (:data:`subdiv.plotting.figures.FIGURES`), the
code behind ``subdiv figures --only tws-fig2``, which also writes
``docs/figures/tws-fig2.png`` (the README's copy).
"""

from subdiv.plotting.figures import FIGURES

fig = FIGURES["tws-fig2"]()
