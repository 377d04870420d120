"""
Schemes side by side
====================

Five schemes of the catalogue on the same closed control polygon (the shipped ``star``).
The four-point scheme interpolates: its curve passes through the control points. The
others approximate and cut the corners. Each panel is :func:`subdiv.plotting.plot_curve`;
the title gives the exact Hoelder exponent alpha of the limit
(:func:`subdiv.hoelder_regularity`), so C^k for every k < alpha.
"""

import matplotlib.pyplot as plt

import subdiv
from subdiv.plotting import plot_curve

star, closed = subdiv.data.load("star")
schemes = [
    subdiv.scheme("chaikin"),
    subdiv.scheme("b-spline"),
    subdiv.scheme("four-point", w="1/16"),
    subdiv.scheme("wang-li-2018", t="1/2"),
    subdiv.scheme("tan-wang-shi-2017", u="1", v="0"),
]

fig, axes = plt.subplots(1, len(schemes), figsize=(3 * len(schemes), 3.2),
                         layout="constrained")
for ax, scheme in zip(axes, schemes, strict=True):
    plot_curve(scheme, star, levels=6, closed=closed, ax=ax)
    reg = subdiv.hoelder_regularity(scheme)
    exact = "" if reg.exact else " (bounds)"
    ax.set_title(f"{scheme.label}\nalpha = {reg.alpha:.3g}{exact}", fontsize=8)
    ax.set_axis_off()

# %%
# The same comparison in numbers: ``subdiv analyze NAME`` prints the symbol, the norm
# certificate and the Hoelder exponent of one scheme.
for scheme in schemes:
    print(f"{scheme.label:40s} interpolatory: {scheme.is_interpolatory}")
