"""
Shape-preservation thresholds of scheme (5)
===========================================

The bounds on the data ratios under which scheme (5) preserves monotonicity and
convexity: the paper's and the ones subdiv's induction proves.

The drawing is ``FIGURES["shape-thresholds"]`` (:data:`subdiv.plotting.figures.FIGURES`), the
code behind ``subdiv figures --only shape-thresholds``, which also writes
``docs/figures/shape-thresholds.png`` (the README's copy).
"""

from subdiv.plotting.figures import FIGURES

fig = FIGURES["shape-thresholds"]()
