"""
Shape checks: does the curve keep the data monotone?
====================================================

Tan, Wang & Shi give sufficient conditions under which their four-point scheme (5) keeps
monotone (or convex) functional data (x_i, f_i) monotone (convex). :func:`subdiv.shape.check`
applies the paper's conditions to the data; :func:`subdiv.shape.verify` refines and looks
at every level for the first violation, exactly. The command line is ``subdiv shape``.
"""

import matplotlib.pyplot as plt
import numpy as np

import subdiv

five = subdiv.scheme("tan-wang-shi-2017-four-point")
x = np.array([0, 1, 2, 3, 4, 5, 6, 7], dtype=float)
f = np.array([0, 0.6, 1.5, 2.9, 4.9, 7.6, 11, 15.2])

print(subdiv.shape.check(five, x, f))
verdict = subdiv.shape.verify(five, x, f, levels=5, prop="monotone")
print(verdict)

# %%
# The refined curve of the data, drawn as a function graph:
curve = subdiv.refine(five, np.c_[x, f], levels=5, closed=False, boundary="linear")
fig, ax = plt.subplots(figsize=(5.5, 3.5), layout="constrained")
ax.plot(curve[:, 0], curve[:, 1], label="refined, 5 levels")
ax.plot(x, f, "o--", color="gray", label="data")
ax.set_xlabel("x")
ax.set_ylabel("f")
ax.legend()
ax.set_title("scheme (5) on monotone data", fontsize=9)
