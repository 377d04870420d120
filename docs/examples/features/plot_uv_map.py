"""
The (u, v) map of a two-parameter family
========================================

Where in the (u, v) plane is the Tan-Wang-Shi scheme C^0, C^1, C^2? The map colours each
grid point by the highest order the L-step norm criterion certifies (L <= 2; sufficient
only, so the true smoothness can be higher). The window is fitted to the certified
region. This is :func:`subdiv.plotting.parameters.plot_certified_orders`, the code behind
``subdiv plot tan-wang-shi-2017 --kind region --over u,v``; the exact L = 1 polygons are
``subdiv ranges tan-wang-shi-2017``.
"""

import matplotlib.pyplot as plt

import subdiv
from subdiv.plotting.parameters import plot_certified_orders

fig, ax = plt.subplots(figsize=(8, 4.8), layout="constrained")
plot_certified_orders(subdiv.scheme("tan-wang-shi-2017"), ("u", "v"), points=25, lmax=2,
                      ax=ax)
