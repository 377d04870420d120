"""
Wang & Li (2018), figure 1
==========================

The curves of the two-parameter-free family of Wang & Li for several values of ``t`` on
one control polygon, as in the paper's first figure. The drawing is
:func:`subdiv.plotting.figures.wang_li_fig1`, the code behind
``subdiv figures --only wang-li-fig1``.
"""

from subdiv.plotting.figures import FIGURES

fig = FIGURES["wang-li-fig1"]()
