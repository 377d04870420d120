"""The figure of docs/nonstationary.md: a hexagon refined by the conic four-point scheme
(theta = 2 pi / 6) and by the stationary four-point scheme (w = 1/16), and each one's
radial deviation from the unit circle.

Run from the repository root (needs the ``plot`` extra):

    python docs/make_nonstationary_figure.py [--out docs/figures]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import subdiv


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="docs/figures", help="folder for the PNG file")
    args = parser.parse_args()
    points, _ = subdiv.data.load("hexagon")
    levels = 8
    conic = subdiv.refine(subdiv.scheme("conic-four-point", theta="2*pi/6"), points, levels)
    plain = subdiv.refine(subdiv.scheme("four-point", w="1/16"), points, levels)
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4.3))
    t = np.linspace(0, 2 * np.pi, 400)
    left.plot(np.cos(t), np.sin(t), color="0.8", lw=6, label="unit circle")
    closed = np.vstack([points, points[:1]])
    left.plot(closed[:, 0], closed[:, 1], "o--", color="0.4", lw=1, label="hexagon")
    for curve, label, style in ((plain, "four-point w = 1/16", "C1"),
                                (conic, "conic four-point, theta = 2 pi/6", "C0")):
        c = np.vstack([curve, curve[:1]])
        left.plot(c[:, 0], c[:, 1], color=style, lw=1.2, label=label)
    left.set_aspect("equal")
    left.legend(loc="center", fontsize=8, frameon=False)
    left.set_title(f"hexagon refined {levels} levels")
    angle = np.unwrap(np.arctan2(conic[:, 1], conic[:, 0])) / np.pi * 180
    for curve, label, style in ((plain, "four-point w = 1/16", "C1"),
                                (conic, "conic four-point", "C0")):
        dev = np.abs(np.hypot(curve[:, 0], curve[:, 1]) - 1)
        right.semilogy(angle, np.maximum(dev, 1e-17), style, lw=1, label=label)
    right.axhline(1e-13, color="0.5", ls=":", lw=1)
    right.text(2, 1.6e-13, "1e-13", color="0.4", fontsize=8)
    right.set_xlabel("angle (degrees)")
    right.set_ylabel("| |p| - 1 |  (zero shown as 1e-17)")
    right.set_title("radial deviation from the circle")
    right.legend(fontsize=8, loc="center right")
    fig.tight_layout()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    target = out / "nonstationary-circle.png"
    fig.savefig(target, dpi=110)
    print(target, f"max deviation: conic {np.abs(np.hypot(*conic.T) - 1).max():.1e}, "
          f"four-point {np.abs(np.hypot(*plain.T) - 1).max():.1e}")


if __name__ == "__main__":
    main()
