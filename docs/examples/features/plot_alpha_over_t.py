"""
alpha(t): smoothness over a parameter
=====================================

The critical Hoelder exponent alpha of the Wang-Li family over its parameter t, sampled
on a grid plus every exact special value (where alpha is known in closed form, e.g.
alpha(1/2) = 4), with the certified lower and upper bounds. The limit is C^k wherever
alpha > k. This is :func:`subdiv.plotting.parameters.plot_alpha`, the code behind
``subdiv plot wang-li-2018 --kind alpha --over t``.
"""

import matplotlib.pyplot as plt

import subdiv
from subdiv.plotting.parameters import plot_alpha

fig, ax = plt.subplots(figsize=(6.5, 3.6), layout="constrained")
plot_alpha(subdiv.scheme("wang-li-2018"), "t", window=("-1/2", "3/2"), points=21, ax=ax)

# %%
# The same exponents as numbers, at a few exact values of t:
sweep = subdiv.regularity_sweep(subdiv.scheme("wang-li-2018"), "t", ["0", "1/4", "1/2", "1"])
print(sweep)
