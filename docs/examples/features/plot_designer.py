"""
The designer: ``subdiv serve``
==============================

``subdiv serve --open`` (the ``web`` extra) opens an interactive designer in the browser:
drag the control points, move the parameters' sliders, type a mask, and read the certified
smoothness beside the curve. The three screenshots are the committed
``docs/figures/web-*.png``, taken in Chromium by ``benchmarks/web.py --screenshots`` (a
browser cannot run while this site builds, so they are shown, not retaken): Wang-Li at
t = 1/2 with its curvature comb and alpha(t); Tan-Wang-Shi on monotone data with the shape
checks and the (u, v) map; a typed mask with the parser's message for an unfinished edit.
"""

from pathlib import Path

import matplotlib.image
import matplotlib.pyplot as plt

try:
    here = Path(__file__).resolve().parent
except NameError:  # run as a notebook cell
    here = Path.cwd()
figures = next(p / "figures" for p in [here, *here.parents] if (p / "figures").is_dir()
               and (p / "figures" / "web-wang-li.png").is_file())

for name in ("web-wang-li", "web-tws-map", "web-typed-mask"):
    image = matplotlib.image.imread(figures / f"{name}.png")
    height, width = image.shape[:2]
    fig = plt.figure(figsize=(width / 150, height / 150), dpi=150)
    ax = fig.add_axes((0, 0, 1, 1))
    ax.imshow(image)
    ax.set_axis_off()
