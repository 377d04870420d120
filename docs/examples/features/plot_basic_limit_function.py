"""
The basic limit function and its derivatives
============================================

The limit of refining the data ``(..., 0, 1, 0, ...)`` is the scheme's basic limit
function phi: every limit curve is a sum of shifted copies of it weighted by the control
points. :func:`subdiv.plotting.plot_basic_limit_function` draws phi and, where the limit is
smooth enough, its derivatives, exact at the dyadic points. ``subdiv plot --kind basis``
draws the same.
"""

import matplotlib.pyplot as plt

import subdiv
from subdiv.plotting import plot_basic_limit_function

fig, axes = plt.subplots(1, 2, figsize=(10, 3.5), layout="constrained")
plot_basic_limit_function(subdiv.scheme("four-point", w="1/16"), ax=axes[0], derivatives=1)
axes[0].set_title("four-point, w = 1/16: phi and phi'", fontsize=9)
plot_basic_limit_function(subdiv.scheme("wang-li-2018", t="1/2"), ax=axes[1], derivatives=2)
axes[1].set_title("Wang-Li, t = 1/2: phi, phi', phi''", fontsize=9)
