"""
Fractal curves
==============

Outside its smooth range a scheme still converges, to a continuous but nowhere smooth
curve, or it diverges. :func:`subdiv.fractal.fractal_report` classifies the limit from the
exact Hoelder exponent and estimates the box-counting dimension of the refined curve
(an estimate from a few levels, not a proof). Four Wang-Li parameters on one polygon,
from smooth to rough.
"""

import matplotlib.pyplot as plt

import subdiv
from subdiv.fractal import fractal_report

star, closed = subdiv.data.load("star")
values = ["1/2", "-1/2", "-1", "2"]

fig, axes = plt.subplots(1, len(values), figsize=(12, 3.8), layout="constrained")
for ax, t in zip(axes, values, strict=True):
    scheme = subdiv.scheme("wang-li-2018", t=t)
    report = fractal_report(scheme, star, levels=7, closed=closed)
    curve = subdiv.refine(scheme, star, levels=7)
    ax.plot(curve[:, 0], curve[:, 1], lw=0.6)
    ax.plot(star[:, 0], star[:, 1], ".", color="gray")
    ax.set_title(f"t = {t}: {report.verdict}\nbox dimension ~ {report.box.dimension:.2f}",
                 fontsize=8)
    ax.set_aspect("equal")
    ax.set_axis_off()
