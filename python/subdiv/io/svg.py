"""SVG output for :mod:`.points`: curves as polylines (or polygons when closed), an
optional dashed control polygon, and a note when coordinates beyond the first two are not
drawn. :mod:`.points` exports both names (``subdiv.io.render_svg``).

Examples
--------
>>> import numpy as np
>>> render_svg(np.array([[0.0, 0.0], [1.0, 1.0]]), closed=False).count("<polyline")
1
"""

from __future__ import annotations

import re

import numpy as np

from subdiv.core._checks import check_bool, check_int
from subdiv.core.errors import InvalidPointsError, PointsFileError
from subdiv.io.values import _numeric

__all__ = ["render_svg", "svg_projection_note"]

_STROKE = re.compile(r"#?[A-Za-z0-9]{1,32}")


def svg_projection_note(dims: int) -> str | None:
    """What an SVG of points with ``dims`` coordinates leaves out, or None (1-D and 2-D).

    SVG is a plane: 3-D (or higher) points are drawn as their orthographic projection onto
    the first two coordinates. :func:`render_svg` writes this note into the file (as a
    ``<desc>`` and as a visible caption) and ``subdiv refine`` / ``subdiv fit`` print it on
    stderr, so the dropped coordinates are never dropped silently.

    Examples
    --------
    >>> svg_projection_note(3)
    'SVG is 2-D: drawn is the projection onto (x, y); z is not drawn'
    >>> svg_projection_note(2) is None
    True
    """
    dims = check_int(dims, "dims", lo=1, hi=1 << 20, error=PointsFileError)
    if dims <= 2:
        return None
    if dims == 3:
        return "SVG is 2-D: drawn is the projection onto (x, y); z is not drawn"
    return f"SVG is 2-D: drawn is the projection onto (x0, x1); x2..x{dims - 1} are not drawn"


def render_svg(curves: np.ndarray, control: np.ndarray | None = None, closed: bool = True,
               size: int = 800, stroke: str = "#1f4e9c") -> str:
    """An SVG document drawing each curve as a polyline (first two coordinates).

    ``control`` (optional) is drawn as a dashed grey polygon with its vertices marked.
    One-dimensional data are drawn against the point index. Points with more than two
    coordinates are projected onto the first two, and the file says so
    (:func:`svg_projection_note`) in a ``<desc>`` and in a caption under the drawing.

    Examples
    --------
    >>> svg = render_svg(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]))
    >>> svg.count("<polygon"), svg.rstrip().endswith("</svg>")
    (1, True)
    >>> "z is not drawn" in render_svg(np.array([[0.0, 0, 0], [1, 0, 2], [0, 1, 4]]))
    True
    """
    curves = _numeric(curves, "curves")
    control = None if control is None else _numeric(control, "control")
    closed = check_bool(closed, "closed", InvalidPointsError)
    size = check_int(size, "size", lo=16, hi=100_000, error=PointsFileError)
    if not isinstance(stroke, str) or not _STROKE.fullmatch(stroke):
        raise PointsFileError(f"stroke must be a colour such as '#1f4e9c' or 'black', got "
                              f"{stroke!r}")
    batch = curves if curves.ndim == 3 else curves[None]
    ctrl = None if control is None else (control if control.ndim == 3 else control[None])

    def planar(arr: np.ndarray) -> np.ndarray:
        if arr.shape[-1] >= 2:
            return arr[..., :2]
        idx = np.linspace(0.0, 1.0, arr.shape[-2]) * max(1.0, float(np.ptp(arr)) or 1.0)
        return np.stack([np.broadcast_to(idx, arr.shape[:-1]), arr[..., 0]], axis=-1)

    shapes = [planar(batch)] + ([planar(ctrl)] if ctrl is not None else [])
    stacked = np.concatenate([s.reshape(-1, 2) for s in shapes])
    lo, hi = stacked.min(axis=0), stacked.max(axis=0)
    span = float(max(hi[0] - lo[0], hi[1] - lo[1])) or 1.0
    margin = 0.05 * span
    scale = size / (span + 2 * margin)

    def coords(poly: np.ndarray) -> str:
        x = (poly[:, 0] - lo[0] + margin) * scale
        y = (hi[1] - poly[:, 1] + margin) * scale  # SVG's y axis points down
        return " ".join(f"{a:.3f},{b:.3f}" for a, b in zip(x, y, strict=True))

    width = (float(hi[0] - lo[0]) + 2 * margin) * scale
    height = (float(hi[1] - lo[1]) + 2 * margin) * scale
    note = svg_projection_note(max(batch.shape[-1], 0 if ctrl is None else ctrl.shape[-1]))
    caption = 22.0 if note else 0.0  # a strip under the drawing for the note
    tag = "polygon" if closed else "polyline"
    parts = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" '
        f'height="{height + caption:.0f}" viewBox="0 0 {width:.3f} {height + caption:.3f}">',
    ]
    if note:
        parts.append(f"<desc>{note}</desc>")
        parts.append(f'<text x="4" y="{height + caption - 6:.3f}" font-family="sans-serif" '
                     f'font-size="12" fill="#444444">{note}</text>')
    if ctrl is not None:
        for poly in planar(ctrl):
            parts.append(f'<{tag} points="{coords(poly)}" fill="none" stroke="#888888" '
                         'stroke-width="1" stroke-dasharray="4 3"/>')
            for pt in coords(poly).split():
                x, y = pt.split(",")
                parts.append(f'<circle cx="{x}" cy="{y}" r="3" fill="#888888"/>')
    for poly in planar(batch):
        parts.append(f'<{tag} points="{coords(poly)}" fill="none" stroke="{stroke}" '
                     'stroke-width="1.5"/>')
    parts.append("</svg>")
    return "\n".join(parts) + "\n"
