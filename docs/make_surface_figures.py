"""Regenerate the surface figures of docs/surface.md and the README gallery.

Run from the repository root (needs the ``plot`` extra):

    python docs/make_surface_figures.py [--out docs/figures]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from subdiv.plotting.surface import torus_figure


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="docs/figures", help="folder for the PNG files")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    target = out / "surface-torus.png"
    torus_figure(target)
    print(target)


if __name__ == "__main__":
    main()
