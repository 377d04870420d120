"""
Curvature and the curvature comb
================================

A curvature comb draws a tooth along the normal, as long as the curvature, at points of
the refined curve: it shows at a glance where a curve bends and whether its curvature is
continuous. Curvature needs a C^2 limit, so :func:`subdiv.plotting.plot_curvature` checks
the certified Hoelder exponent first (alpha = 4 for Wang-Li at t = 1/2) and refuses a
scheme that is not proven C^2 unless told otherwise. ``subdiv plot --kind comb`` draws
the same.
"""

import matplotlib.pyplot as plt

import subdiv
from subdiv.plotting import plot_curvature

star, closed = subdiv.data.load("star")
scheme = subdiv.scheme("wang-li-2018", t="1/2")

fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4), layout="constrained")
plot_curvature(scheme, star, levels=6, closed=closed, ax=left, comb=True)
left.set_title("curvature comb", fontsize=9)
plot_curvature(scheme, star, levels=6, closed=closed, ax=right)
right.set_title("curvature against the parameter", fontsize=9)
