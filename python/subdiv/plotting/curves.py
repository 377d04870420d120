"""Plots every user of subdivision curves asks for, drawn with matplotlib.

matplotlib is imported only when a function here is called (install the ``plot`` extra).
Every function takes ``ax=None`` (a new figure is made), forwards extra keyword arguments to
the main matplotlib call, and returns the artists it created so callers and tests can inspect
or restyle them.

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> import numpy as np
>>> import subdiv
>>> star = np.loadtxt(subdiv.data_path("star.csv"), delimiter=",", skiprows=1)
>>> artists = plot_curve(subdiv.scheme("chaikin"), star, levels=4)
>>> sorted(artists)
['control', 'curve']
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from subdiv.analysis.limit import LimitError, basic_limit_function, check_smoothness
from subdiv.core._checks import check_bool, check_choice, check_int, check_real, check_text
from subdiv.core.convert import SchemeLike, as_scheme
from subdiv.core.errors import InvalidArgumentError, InvalidPointsError
from subdiv.refinement.plan import BOUNDARY_MODES
from subdiv.refinement.refine import refine, validate_points

PLOT_MAX_LEVELS = 12
"""Most refinement levels a plot draws (a plot shows at most a few thousand points)."""

BAND_TOLERANCE = 1e-6
"""Bounds on alpha closer than this (relative) are drawn as one line, not a band."""
CONTROL_INSET_RATIO = 20.0
"""A curve this many times wider than its control polygon gets the polygon in an inset."""

__all__ = [
    "curvature",
    "legend_outside",
    "order_label",
    "plot_basic_limit_function",
    "plot_curvature",
    "plot_curve",
    "plot_family",
    "plot_order_map",
    "plot_region",
    "plot_regularity",
]


def _axes(ax: Any, dims: int = 2) -> Any:
    """The axes to draw in: ``ax`` checked, or a new one (3-D for ``dims == 3``).

    3-D points are never drawn into a 2-D axes: that would drop z without a word.
    """
    if ax is not None:
        if not all(hasattr(ax, name) for name in ("plot", "set_xlabel", "set_title")):
            raise InvalidArgumentError(f"ax must be matplotlib Axes, got {type(ax).__name__}")
        if dims == 3 and getattr(ax, "name", "") != "3d":
            raise InvalidPointsError("3-D points need a 3-D axes (fig.add_subplot("
                                     "projection='3d')); a 2-D axes would drop z")
        return ax
    import matplotlib.pyplot as plt

    if dims == 3:
        return plt.figure().add_subplot(projection="3d")
    _, ax = plt.subplots()
    return ax


def _dims(points: np.ndarray, what: str) -> int:
    """2 or 3 coordinates per point: what a plot can show without projecting."""
    if points.ndim != 2 or points.shape[1] not in (2, 3):
        raise InvalidPointsError(f"{what} draws one polygon of 2-D or 3-D points, shape "
                                 f"(n, 2) or (n, 3); got {points.shape}")
    return int(points.shape[1])


def _draw(ax: Any, path: np.ndarray, **style: Any) -> Any:
    """One line through the points, in 2-D or 3-D (every coordinate drawn)."""
    (line,) = ax.plot(*(path[:, i] for i in range(path.shape[1])), **style)
    return line


def _equal_aspect(ax: Any) -> None:
    if getattr(ax, "name", "") == "3d":
        from matplotlib.ticker import MaxNLocator

        ax.set_aspect("equal")
        for axis, name in ((ax.xaxis, "$x$"), (ax.yaxis, "$y$"), (ax.zaxis, "$z$")):
            axis.set_major_locator(MaxNLocator(5))
            axis.set_label_text(name)
        ax.tick_params(labelsize=8)
    else:
        ax.set_aspect("equal", adjustable="datalim")


def legend_outside(ax: Any, handles: Sequence[Any] | None = None, side: str = "right",
                   **kwargs: Any) -> Any:
    """A legend beside the axes (``side="right"``) or below them (``"below"``).

    Placed outside the axes box it can never cover the data; a constrained-layout figure
    makes room for it. Extra keyword arguments go to ``ax.legend``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> _, ax = plt.subplots()
    >>> _ = ax.plot([0, 1], [0, 1], label="a line")
    >>> legend_outside(ax).get_texts()[0].get_text()
    'a line'
    """
    if not hasattr(ax, "legend") or not hasattr(ax, "get_legend_handles_labels"):
        raise InvalidArgumentError(f"ax must be matplotlib Axes, got {type(ax).__name__}")
    if handles is not None and (isinstance(handles, str) or not hasattr(handles, "__iter__")
                                or not all(hasattr(h, "get_label") for h in handles)):
        raise InvalidArgumentError(f"handles must be matplotlib artists, got {handles!r:.60}")
    side = check_choice(side, "side", ("right", "below"))
    where = ({"loc": "upper left", "bbox_to_anchor": (1.02, 1.0)} if side == "right" else
             {"loc": "upper center", "bbox_to_anchor": (0.5, -0.14), "ncols": 2})
    style = {"fontsize": 8, "title_fontsize": 8.5, "borderaxespad": 0.0, "frameon": False,
             **where, **kwargs}
    return ax.legend(**style) if handles is None else ax.legend(handles=list(handles),
                                                                **style)


def _levels(levels: Any) -> int:
    return check_int(levels, "levels", lo=0, hi=PLOT_MAX_LEVELS)


def _cmap(name: Any) -> Any:
    import matplotlib

    check_text(name, "cmap")
    try:
        return matplotlib.colormaps[name]
    except KeyError:
        raise InvalidArgumentError(f"unknown colour map {name!r}; see matplotlib.colormaps"
                                   ) from None


def _style(kw: Any, name: str) -> dict[str, Any]:
    if kw is None:
        return {}
    if not isinstance(kw, dict) or not all(isinstance(k, str) for k in kw):
        raise InvalidArgumentError(f"{name} must be a dict of matplotlib keywords, got {kw!r}")
    return dict(kw)


def _real_array(values: Any, name: str, ndim: int = 1) -> np.ndarray:
    """Finite reals: a 1-D array (ndim 1) or (n, 2) pairs (ndim 2; empty allowed)."""
    try:
        if isinstance(values, str):
            raise TypeError
        arr = np.asarray(list(values) if not isinstance(values, np.ndarray) else values,
                         dtype=float)
    except (TypeError, ValueError):
        raise InvalidArgumentError(f"{name} must be finite real numbers, got {values!r}"
                                   ) from None
    if ndim == 2 and arr.size == 0:
        return np.empty((0, 2))
    if arr.ndim != ndim or (ndim == 2 and arr.shape[1] != 2) or arr.size == 0 \
            or not np.all(np.isfinite(arr)):
        want = "a non-empty 1-D sequence" if ndim == 1 else "(x, y) pairs"
        raise InvalidArgumentError(f"{name} must be {want} of finite real numbers, got "
                                   f"{values!r}")
    return arr


def typeset(text: str) -> str:
    r"""Plain-text orders such as ``C^3`` (analysis messages) as mathtext ``$C^{3}$``.

    Examples
    --------
    >>> typeset("not C^1 (alpha = 0.7)")
    'not $C^{1}$ ($\\alpha$ = 0.7)'
    """
    text = re.sub(r"C\^(\d+|k|n)", r"$C^{\1}$", check_text(text, "text"))
    return re.sub(r"\balpha\b", r"$\\alpha$", text)


def plain(text: str) -> str:
    r"""The inverse of :func:`typeset`, for messages printed on a terminal.

    Examples
    --------
    >>> plain("not proven $C^{2}$ ($\\alpha$ = 2)")
    'not proven C^2 (alpha = 2)'
    """
    text = re.sub(r"\$C\^\{(\d+|k|n)\}\$", r"C^\1", check_text(text, "text"))
    return text.replace("$\\alpha$", "alpha")


def _unproven(ax: Any, note: str | None) -> None:
    """Title a forced plot of a derivative the scheme is not proven to have."""
    if note:
        note = typeset(note)
        title = ax.get_title()
        ax.set_title(f"{title}  [unproven: {note}]" if title else f"unproven: {note}",
                     fontsize=9, color="tab:red")


def _closed_path(points: np.ndarray, closed: bool) -> np.ndarray:
    return np.vstack([points, points[:1]]) if closed else points


def plot_curve(scheme: SchemeLike, points: Any, levels: int = 6, closed: bool = True,
               boundary: str = "reflect", ax: Any = None, control: bool = True,
               control_kw: dict[str, Any] | None = None, control_inset: bool | None = None,
               **kwargs: Any) -> dict[str, Any]:
    """Draw the control polygon (dashed) and the refined curve (solid).

    2-D points are drawn in a plane, 3-D points in a 3-D axes (``ax`` must then be one;
    a new one is made when ``ax`` is None). Nothing is projected.

    A diverging curve can be so much larger than its polygon that the polygon shrinks to a
    dot; ``control_inset=True`` (default: when the curve is more than
    :data:`CONTROL_INSET_RATIO` times wider, 2-D only) also draws the polygon at its own
    scale in an inset placed where it covers no part of the curve.

    Returns ``{"curve": Line2D, "control": Line2D, "inset": Axes}`` (``control`` only when
    drawn, ``inset`` only when made).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> len(plot_curve("chaikin", square, levels=2)["curve"].get_xdata())
    17
    >>> plot_curve("chaikin", [[0, 0, 0], [1, 0, 1], [1, 1, 2]], levels=2)["curve"].axes.name
    '3d'
    """
    P = validate_points(points)
    dims = _dims(P, "plot_curve")
    ax = _axes(ax, dims)
    curve = refine(scheme, P, _levels(levels), closed=closed, boundary=boundary)
    artists: dict[str, Any] = {}
    style = {"color": "0.55", "linestyle": "--", "linewidth": 0.9, "marker": "o",
             "markersize": 3.5, "label": "control polygon"}
    style.update(_style(control_kw, "control_kw"))
    ctrl = _closed_path(P, closed)
    if check_bool(control, "control"):
        artists["control"] = _draw(ax, ctrl, **style)
    path = _closed_path(curve, closed)
    curve_style = {"linewidth": 1.6}
    curve_style.update(kwargs)
    artists["curve"] = _draw(ax, path, **curve_style)
    _equal_aspect(ax)
    if control_inset is None:
        control_inset = dims == 2 and _span(path) > CONTROL_INSET_RATIO * _span(ctrl)
    elif check_bool(control_inset, "control_inset") and dims != 2:
        raise InvalidPointsError("control_inset is drawn for 2-D points only")
    if control_inset:
        artists["inset"] = _control_inset(ax, ctrl, path, style)
    return artists


def _span(points: np.ndarray) -> float:
    return float(np.max(np.ptp(points, axis=0)))


def _densify(path: np.ndarray, per_segment: int = 8) -> np.ndarray:
    """Points along every segment, so a check of points also sees the segments between."""
    if len(path) < 2:
        return path
    s = np.linspace(0.0, 1.0, per_segment, endpoint=False)[:, None, None]
    return np.concatenate([(path[:-1] + s * np.diff(path, axis=0)).reshape(-1, 2),
                           path[-1:]])


def _free_box(path: np.ndarray, size: float) -> tuple[float, float, float, float] | None:
    """A square ``(x, y, w, h)`` in data units inside the curve's bounding box, of side
    ``size`` times its larger extent, that no part of the curve passes through (corners
    first, then the centre, then the rest of a 5 x 5 grid); None if there is none."""
    lo, hi = path.min(axis=0), path.max(axis=0)
    side = size * float(np.max(hi - lo))
    dense = _densify(path)
    pad, label_pad = 0.04 * side, 0.2 * side  # tick labels left and below, title above
    grid = np.linspace(0.0, 1.0, 5)
    order = [(0, 0), (4, 0), (0, 4), (4, 4), (2, 2)] + [
        (i, j) for i in range(5) for j in range(5)
        if (i, j) not in ((0, 0), (4, 0), (0, 4), (4, 4), (2, 2))]
    for i, j in order:
        x = lo[0] + grid[i] * (hi[0] - lo[0] - side)
        y = lo[1] + grid[j] * (hi[1] - lo[1] - side)
        inside = ((dense[:, 0] > x - label_pad) & (dense[:, 0] < x + side + pad)
                  & (dense[:, 1] > y - label_pad) & (dense[:, 1] < y + side + label_pad))
        if not inside.any():
            return (x, y, side, side)
    return None


def _control_inset(ax: Any, ctrl: np.ndarray, path: np.ndarray, style: dict[str, Any]
                   ) -> Any:
    """The control polygon at its own scale, in an inset that covers none of the curve."""
    box = next(filter(None, (_free_box(path, size) for size in (0.3, 0.25, 0.2))), None)
    if box is None:  # the curve is everywhere: widen the view and put it right of the curve
        # (inside the axes: an inset beside them is outside the layout and gets cut off)
        lo, hi = path.min(axis=0), path.max(axis=0)
        side = 0.3 * float(np.max(hi - lo))
        box = (float(hi[0]) + 0.3 * side, float(hi[1]) - side, side, side)
        ax.update_datalim([(box[0] + 1.1 * side, box[1])])
        ax.autoscale_view()
    inset = ax.inset_axes(box, transform=ax.transData)
    inset_style = {**style, "label": "_control polygon (own scale)"}
    _draw(inset, ctrl, **inset_style)
    inset.set_aspect("equal", adjustable="datalim")
    inset.tick_params(labelsize=6, length=2, pad=1)
    inset.set_title("control polygon", fontsize=7, pad=2)
    inset.set_facecolor("white")
    return inset


def plot_family(scheme: SchemeLike, parameter: str, values: Iterable[Any], points: Any,
                levels: int = 6, closed: bool = True, boundary: str = "reflect",
                ax: Any = None, cmap: str = "viridis", control: bool = True,
                **kwargs: Any) -> list[Any]:
    """Curves of a one-parameter family over the same control polygon, one per value.

    Values bind exactly when given as text (``"1/2"``). Returns the curve lines (the control
    polygon line, if drawn, is the last element).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from subdiv.core.catalog import scheme
    >>> lines = plot_family(scheme("four-point"), "w", ["0", "1/16"], [[0, 0], [1, 0], [0, 1]])
    >>> [ln.get_label() for ln in lines]
    ['w = 0', 'w = 1/16', 'control polygon']
    """
    family = as_scheme(scheme)
    parameter = check_text(parameter, "parameter")
    if isinstance(values, str | bytes) or not hasattr(values, "__iter__"):
        raise InvalidArgumentError(f"values must be a sequence of parameter values, got "
                                   f"{values!r}")
    values = list(values)
    if not 1 <= len(values) <= 64:
        raise InvalidArgumentError(f"plot_family draws 1 to 64 curves, got {len(values)}")
    P = validate_points(points)
    ax = _axes(ax, _dims(P, "plot_family"))
    levels = _levels(levels)
    closed = check_bool(closed, "closed")
    boundary = check_choice(boundary, "boundary", BOUNDARY_MODES)
    colours = _cmap(cmap)(np.linspace(0.0, 0.9, max(len(values), 1)))
    lines = []
    for value, colour in zip(values, colours, strict=True):
        bound = family.bind({parameter: value})
        drawn = plot_curve(bound, points, levels, closed, boundary, ax=ax, control=False,
                           control_inset=False, color=colour,
                           label=f"{parameter} = {value}", **kwargs)
        lines.append(drawn["curve"])
    if check_bool(control, "control"):
        lines.append(_draw(ax, _closed_path(P, closed), color="0.55", linestyle="--",
                           linewidth=0.9, marker="o", markersize=3.5,
                           label="control polygon"))
    return lines


def plot_basic_limit_function(scheme: SchemeLike, levels: int = 8, derivatives: int = 0,
                              ax: Any = None, force: bool = False,
                              **kwargs: Any) -> list[Any]:
    """Plot phi and its first ``derivatives`` derivatives, exact at the points
    ``i / m^levels`` (:func:`subdiv.analysis.limit.basic_limit_function`).

    The lines are labelled in mathtext (``$\\varphi$``, ``$\\varphi'$``, ...).
    A derivative of order k is drawn only where the scheme's certified Hoelder bound exceeds
    k; otherwise :class:`~subdiv.analysis.limit.LimitError` is raised, unless
    ``force=True``, which draws the formal values and titles the axes "unproven: not
    proven C^k". Returns one Line2D per function.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> len(plot_basic_limit_function("chaikin", levels=5, derivatives=1))
    2
    """
    mask = as_scheme(scheme).mask
    levels = check_int(levels, "levels", lo=0, hi=16, error=LimitError)
    derivatives = check_int(derivatives, "derivatives", lo=0, hi=8, error=LimitError)
    force = check_bool(force, "force", LimitError)
    note = None
    for k in range(1, derivatives + 1):  # the lowest order not proven names the gap
        note = check_smoothness(mask, k, force=force)
        if note:
            break
    ax = _axes(ax)
    x, phi = basic_limit_function(mask, levels)
    lines = list(ax.plot(x, phi, label=_phi(0), **kwargs))
    previous = phi
    for k in range(1, derivatives + 1):
        try:
            xk, values = basic_limit_function(mask, levels, k, force=True)
        except LimitError:  # forced past what exists: divided differences, titled unproven
            h = float(mask.arity) ** -levels
            xk, values = x, np.gradient(previous, h)
        previous = np.interp(x, xk, values)
        lines.extend(ax.plot(xk, values, label=_phi(k), **kwargs))
    ax.axhline(0.0, color="0.7", linewidth=0.6)
    ax.set_xlabel("$x$")
    ax.set_ylabel(r"basic limit function $\varphi$" + (" and derivatives" if derivatives
                                                        else ""))
    _unproven(ax, note)
    return lines


def _phi(k: int) -> str:
    """The mathtext name of the k-th derivative of phi (primes up to k = 3)."""
    return "$\\varphi" + "'" * k + "$" if k <= 3 else f"$\\varphi^{{({k})}}$"


def curvature(points: np.ndarray, closed: bool = True) -> np.ndarray:
    """Curvature of a dense polyline (uniform parameter, central differences).

    Planar points give the signed curvature; 3-D points the (unsigned) curvature
    ``|r' x r''| / |r'|^3``. Other dimensions are refused rather than projected.

    Examples
    --------
    >>> t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    >>> k = curvature(np.column_stack([2 * np.cos(t), 2 * np.sin(t)]))
    >>> bool(np.allclose(k, 0.5, rtol=1e-3))
    True
    """
    P = validate_points(points)
    if P.ndim != 2 or P.shape[1] not in (2, 3) or P.shape[0] < 3:
        raise InvalidPointsError(f"curvature needs a polyline of shape (n >= 3, 2) or "
                                 f"(n >= 3, 3), got {P.shape}")
    if check_bool(closed, "closed"):
        d1 = (np.roll(P, -1, axis=0) - np.roll(P, 1, axis=0)) / 2
        d2 = np.roll(P, -1, axis=0) - 2 * P + np.roll(P, 1, axis=0)
    else:
        d1 = np.gradient(P, axis=0)
        d2 = np.gradient(d1, axis=0)
    if P.shape[1] == 2:
        cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    else:
        cross = np.linalg.norm(np.cross(d1, d2), axis=1)
    speed = np.linalg.norm(d1, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(speed > 0, cross / speed**3, 0.0)


def plot_curvature(scheme: SchemeLike, points: Any, levels: int = 7,
                   closed: bool = True, boundary: str = "reflect", ax: Any = None,
                   comb: bool = False, comb_scale: float | None = None, force: bool = False,
                   **kwargs: Any) -> dict[str, Any]:
    """Curvature along the refined curve: against the parameter, or as a curvature comb.

    With ``comb=True`` the curve is drawn with a tooth along the normal at every few
    points, of length proportional to the curvature (``comb_scale``, default: a tenth of the
    curve's size over the largest |curvature|). 3-D points get a 3-D comb along the
    principal normal (the curvature is then unsigned). Returns ``{"curvature": Line2D}`` or
    ``{"curve": Line2D, "comb": LineCollection, "envelope": Line2D}``.

    Curvature needs a C^2 limit: a scheme whose certified Hoelder bound does not exceed 2
    raises :class:`~subdiv.analysis.limit.LimitError`, unless ``force=True``, which draws
    the discrete curvature of the refined polyline and titles the axes "unproven: not
    proven C^2".

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> sorted(plot_curvature("b-spline", square, levels=4, comb=True))
    ['comb', 'curve', 'envelope']
    """
    scheme = as_scheme(scheme)
    P = validate_points(points)
    dims = _dims(P, "plot_curvature")
    levels = _levels(levels)
    comb = check_bool(comb, "comb")
    force = check_bool(force, "force", LimitError)
    if comb_scale is not None:
        comb_scale = check_real(comb_scale, "comb_scale", positive=True)
    ax = _axes(ax, dims if comb else 2)
    note = check_smoothness(scheme, 2, force=force)
    curve, params = refine(scheme, P, levels, closed=closed,
                           boundary=boundary, return_parameters=True)
    kappa = curvature(curve, closed)
    if not comb:
        (line,) = ax.plot(params, kappa, **kwargs)
        ax.set_xlabel("parameter")
        ax.set_ylabel(r"curvature $\kappa$" + (" (unsigned, 3-D)" if dims == 3 else ""))
        _unproven(ax, note)
        return {"curvature": line}
    normal = _comb_normal(curve, closed)
    size = _span(curve)
    scale = comb_scale if comb_scale is not None else 0.1 * size / max(
        float(np.max(np.abs(kappa))), 1e-300)
    tips = curve - scale * kappa[:, None] * normal
    step = max(1, len(curve) // 200)
    teeth = np.stack([curve[::step], tips[::step]], axis=1)
    if dims == 3:
        from mpl_toolkits.mplot3d.art3d import Line3DCollection

        comb_lines = Line3DCollection(teeth, colors="tab:orange", linewidths=0.6)
    else:
        from matplotlib.collections import LineCollection

        comb_lines = LineCollection(teeth, colors="tab:orange", linewidths=0.6)
    ax.add_collection(comb_lines)
    path = _closed_path(curve, closed)
    curve_line = _draw(ax, path, **kwargs)
    envelope = _draw(ax, _closed_path(tips, closed), color="tab:orange", linewidth=0.8)
    _equal_aspect(ax)
    _unproven(ax, note)
    return {"curve": curve_line, "comb": comb_lines, "envelope": envelope}


def _comb_normal(curve: np.ndarray, closed: bool) -> np.ndarray:
    """Unit normals for the comb: the left normal of a planar curve (signed curvature),
    the principal normal of a 3-D one (towards the centre of curvature)."""
    if closed:
        tangent = (np.roll(curve, -1, axis=0) - np.roll(curve, 1, axis=0)) / 2
        second = np.roll(curve, -1, axis=0) - 2 * curve + np.roll(curve, 1, axis=0)
    else:
        tangent = np.gradient(curve, axis=0)
        second = np.gradient(tangent, axis=0)
    if curve.shape[1] == 2:
        normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])
    else:  # the part of r'' across the tangent
        unit = tangent / np.maximum(np.linalg.norm(tangent, axis=1, keepdims=True), 1e-300)
        normal = second - np.sum(second * unit, axis=1, keepdims=True) * unit
    return normal / np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)


def plot_regularity(params: Sequence[float], lower: Sequence[float],
                    upper: Sequence[float] | None = None, ax: Any = None,
                    orders: Sequence[int] = (0, 1, 2, 3),
                    claimed: dict[int, Sequence[tuple[float, float]]] | None = None,
                    certified: dict[int, Sequence[tuple[float, float]]] | None = None,
                    claim_source: str = "claimed", **kwargs: Any) -> dict[str, Any]:
    """Hölder exponent alpha over a parameter with the C^k levels and claimed ranges.

    ``lower``/``upper`` are bounds on alpha. Where they differ by more than
    :data:`BAND_TOLERANCE` (relative) the band between them is shaded and its upper edge
    drawn dotted, so that a narrow band still shows; elsewhere the one line is alpha.
    ``claimed`` maps an order k to the intervals a source (``claim_source``, e.g.
    ``"Theorem 4"``) states for C^k: a bar at height k, or a dot for an isolated value (an
    interval ``(a, a)``); ``certified`` the same for what our analysis proves. Every kind of
    item is labelled once, so ``ax.legend()`` lists them all.

    Returns ``{"alpha": Line2D, "band": PolyCollection or None (None also where the bounds
    agree everywhere), "upper": Line2D or None,
    "levels": [Line2D], "claimed": [Line2D], "certified": [Line2D]}``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> art = plot_regularity([0, 1, 2], [1.0, 2.0, 1.5], claimed={1: [(0.0, 1.0)]})
    >>> len(art["claimed"]), art["band"] is None
    (1, True)
    """
    ax = _axes(ax)
    x = _real_array(params, "params")
    lo = _alpha_array(lower, "lower", x.size)
    up = None if upper is None else _alpha_array(upper, "upper", x.size)
    if isinstance(orders, str) or not hasattr(orders, "__iter__"):
        raise InvalidArgumentError(f"orders must be a sequence of integers, got {orders!r}")
    orders = [check_int(k, "an order k", lo=0, hi=64) for k in orders]
    claimed, certified = _intervals(claimed, "claimed"), _intervals(certified, "certified")
    claim_source = check_text(claim_source, "claim_source")
    artists: dict[str, Any] = {"band": None, "upper": None, "levels": [], "claimed": [],
                               "certified": []}
    style = {"color": "tab:blue", "linewidth": 1.5,
             "label": r"Hölder exponent $\alpha$ (lower bound)"}
    style.update(kwargs)
    (artists["alpha"],) = ax.plot(x, lo, **style)
    if up is not None:
        with np.errstate(invalid="ignore"):
            apart = up - lo > BAND_TOLERANCE * np.maximum(1.0, np.abs(up))
        if not apart.any() and "label" not in kwargs:
            artists["alpha"].set_label(r"Hölder exponent $\alpha$ (lower and upper bound "
                                       "agree)")
    if up is not None and apart.any():  # no band (and no legend entry) where none shows
        artists["band"] = ax.fill_between(
            x, lo, up, where=apart, interpolate=False, color=style["color"], alpha=0.35,
            linewidth=0, label=r"up to the upper bound (where more than $10^{-6}$ above)")
        (artists["upper"],) = ax.plot(x, np.where(apart, up, np.nan), color=style["color"],
                                      linewidth=0.8, linestyle=":", label="_upper bound")
    for k in orders:
        artists["levels"].append(ax.axhline(k, color="0.85", linewidth=0.7, zorder=0))
    for key, colour, offset in (("claimed", "tab:red", 0.12), ("certified", "tab:green", 0.24)):
        table = claimed if key == "claimed" else certified
        who = claim_source if key == "claimed" else "certified"
        labels = {"bar": f"{who}: $C^k$ on an interval (bar at height $k$)",
                  "dot": f"{who}: $C^k$ at a single value (dot at height $k$)"}
        for k, intervals in (table or {}).items():
            for a, b in intervals:
                shape = "dot" if a == b else "bar"
                label = labels.pop(shape, "_" + shape)  # each kind once in the legend
                if shape == "dot":  # an isolated parameter value: a marker, not a bar
                    (bar,) = ax.plot([a], [k + offset], color=colour, marker="o",
                                     markersize=6, linestyle="none", label=label)
                else:
                    (bar,) = ax.plot([a, b], [k + offset, k + offset], color=colour,
                                     linewidth=4, solid_capstyle="butt", alpha=0.85,
                                     label=label)
                artists[key].append(bar)
    ax.set_xlabel("parameter")
    ax.set_ylabel(r"Hölder exponent $\alpha$")
    return artists


def _alpha_array(values: Any, name: str, size: int) -> np.ndarray:
    """Bounds on alpha: real numbers, NaN allowed (no limit), as many as the parameters."""
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise InvalidArgumentError(f"{name} must be real numbers, got {values!r}") from None
    if arr.shape != (size,):
        raise InvalidArgumentError(f"{name} must hold {size} values (one per parameter), "
                                   f"got shape {arr.shape}")
    return arr


def _intervals(table: Any, name: str) -> dict[int, list[tuple[float, float]]]:
    """``{k: [(a, b), ...]}`` with integer k and real, finite ends."""
    if table is None:
        return {}
    if not isinstance(table, dict):
        raise InvalidArgumentError(f"{name} must map an order k to intervals, got {table!r}")
    out: dict[int, list[tuple[float, float]]] = {}
    for k, intervals in table.items():
        k = check_int(k, f"an order in {name}", lo=0, hi=64)
        pairs = _real_array(intervals, f"{name}[{k}]", ndim=2)
        out[k] = [(float(a), float(b)) for a, b in pairs]
    return out


def plot_region(u: Sequence[float], v: Sequence[float], values: Any, ax: Any = None,
                polygons: Iterable[Sequence[tuple[float, float]]] = (),
                cmap: str = "viridis", **kwargs: Any) -> dict[str, Any]:
    """A (u, v) map: ``values[j, i]`` at ``(u[i], v[j])`` (e.g. certified order or alpha),
    with exact region polygons outlined. Returns ``{"mesh": QuadMesh, "outlines": [...]}``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> plot_region([0, 1], [0, 1], [[0, 1], [2, 3]])["mesh"].get_array().size
    4
    """
    ax = _axes(ax)
    us, vs = _real_array(u, "u"), _real_array(v, "v")
    try:
        grid = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise InvalidArgumentError(f"values must be a 2-D array of numbers, got {values!r}"
                                   ) from None
    if grid.shape != (vs.size, us.size):
        raise InvalidArgumentError(f"values must have shape (len(v), len(u)) = "
                                   f"{(vs.size, us.size)}, got {grid.shape}")
    colours = _cmap(cmap)
    if isinstance(polygons, str) or not hasattr(polygons, "__iter__"):
        raise InvalidArgumentError(f"polygons must be a sequence of vertex lists, got "
                                   f"{polygons!r}")
    shapes = [_real_array(poly, "a polygon", ndim=2) for poly in polygons]
    mesh = ax.pcolormesh(us, vs, grid, cmap=colours, shading="nearest", **kwargs)
    outlines = []
    for pts in shapes:
        if len(pts) >= 2:
            closed = np.vstack([pts, pts[:1]])
            outlines.extend(ax.plot(closed[:, 0], closed[:, 1], color="white", linewidth=1.2))
    ax.set_xlabel("u")
    ax.set_ylabel("v")
    return {"mesh": mesh, "outlines": outlines}


def order_label(order: int) -> str:
    """The legend text of a certified smoothness order: ``$C^{2}$``; ``none`` below 0.

    Examples
    --------
    >>> order_label(2), order_label(-1)
    ('$C^{2}$', 'none certified')
    """
    order = check_int(order, "order", lo=-1, hi=64)
    return "none certified" if order < 0 else f"$C^{{{order}}}$"


def _order_colours(orders: Sequence[int]) -> dict[int, Any]:
    """One colour per order: light grey for none, viridis steps for C^0 ... C^max."""
    import matplotlib

    top = max([k for k in orders if k >= 0], default=0)
    ramp = matplotlib.colormaps["viridis"].resampled(top + 1)
    return {k: ((0.86, 0.86, 0.86, 1.0) if k < 0 else ramp(k)) for k in orders}


def plot_order_map(u: Sequence[float], v: Sequence[float], orders: Any, ax: Any = None,
                   polygons: Iterable[Sequence[tuple[float, float]]] = (),
                   legend: bool = True, title: str | None = "certified order",
                   **kwargs: Any) -> dict[str, Any]:
    """A (u, v) map of integer smoothness orders with a discrete legend.

    ``orders[j, i]`` is the certified order at ``(u[i], v[j])`` (-1: none certified). Each
    distinct order gets one colour and one legend patch (``$C^k$``, or "none certified"),
    placed beside the axes (:func:`legend_outside`; to add a second legend, first keep this
    one with ``ax.add_artist(drawn["legend"])``); no continuous colour bar suggests orders
    between the integers. Returns ``{"mesh": QuadMesh, "outlines": [...],
    "handles": [Patch], "legend": Legend or None}``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> drawn = plot_order_map([0, 1, 2], [0, 1], [[-1, 0, 1], [1, 3, 3]])
    >>> [t.get_text() for t in drawn["legend"].get_texts()]
    ['none certified', '$C^{0}$', '$C^{1}$', '$C^{3}$']
    """
    from matplotlib.colors import BoundaryNorm, ListedColormap
    from matplotlib.patches import Patch

    try:
        grid = np.asarray(orders, dtype=float)
    except (TypeError, ValueError):
        raise InvalidArgumentError(f"orders must be a 2-D array of integers, got {orders!r}"
                                   ) from None
    if grid.ndim != 2 or grid.size == 0 or not np.all(np.isfinite(grid)) \
            or not np.all(grid == np.round(grid)) or grid.min() < -1:
        raise InvalidArgumentError("orders must be a 2-D array of integers >= -1 (-1: none "
                                   "certified)")
    present = sorted({int(k) for k in np.unique(grid)})
    colours = _order_colours(present)
    cmap = ListedColormap([colours[k] for k in present])
    edges = [present[0] - 0.5] + [(a + b) / 2 for a, b in itertools.pairwise(present)]
    norm = BoundaryNorm([*edges, present[-1] + 0.5], cmap.N)
    drawn = plot_region(u, v, grid, ax=ax, polygons=polygons, cmap="viridis", norm=norm,
                        **kwargs)
    drawn["mesh"].set_cmap(cmap)
    handles = [Patch(facecolor=colours[k], edgecolor="0.4", linewidth=0.5,
                     label=order_label(k)) for k in present]
    drawn["handles"] = handles
    drawn["legend"] = None
    if check_bool(legend, "legend"):
        drawn["legend"] = legend_outside(drawn["mesh"].axes, handles, title=title)
    return drawn
