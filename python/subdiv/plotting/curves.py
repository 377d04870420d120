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

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from subdiv.core.convert import as_mask
from subdiv.core.mask import Mask
from subdiv.core.scheme import Scheme
from subdiv.refinement.refine import refine, validate_points

__all__ = [
    "basic_limit_function",
    "curvature",
    "plot_basic_limit_function",
    "plot_curvature",
    "plot_curve",
    "plot_family",
    "plot_region",
    "plot_regularity",
]


def _axes(ax: Any) -> Any:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots()
    return ax


def _closed_path(points: np.ndarray, closed: bool) -> np.ndarray:
    return np.vstack([points, points[:1]]) if closed else points


def plot_curve(scheme: Scheme | Mask | str, points: Any, levels: int = 6, closed: bool = True,
               boundary: str = "reflect", ax: Any = None, control: bool = True,
               control_kw: dict[str, Any] | None = None, **kwargs: Any) -> dict[str, Any]:
    """Draw the control polygon (dashed) and the refined curve (solid).

    Returns ``{"curve": Line2D, "control": Line2D}`` (``control`` only when drawn).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> len(plot_curve("chaikin", square, levels=2)["curve"].get_xdata())
    17
    """
    ax = _axes(ax)
    P = validate_points(points)
    curve = refine(scheme, P, levels, closed=closed, boundary=boundary)
    artists: dict[str, Any] = {}
    if control:
        style = {"color": "0.55", "linestyle": "--", "linewidth": 0.9, "marker": "o",
                 "markersize": 3.5}
        style.update(control_kw or {})
        ctrl = _closed_path(P, closed)
        (artists["control"],) = ax.plot(ctrl[:, 0], ctrl[:, 1], **style)
    path = _closed_path(curve, closed)
    style = {"linewidth": 1.6}
    style.update(kwargs)
    (artists["curve"],) = ax.plot(path[:, 0], path[:, 1], **style)
    ax.set_aspect("equal", adjustable="datalim")
    return artists


def plot_family(scheme: Scheme, parameter: str, values: Iterable[Any], points: Any,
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
    import matplotlib

    ax = _axes(ax)
    values = list(values)
    colours = matplotlib.colormaps[cmap](np.linspace(0.0, 0.9, max(len(values), 1)))
    lines = []
    for value, colour in zip(values, colours, strict=True):
        bound = scheme.bind({parameter: value})
        drawn = plot_curve(bound, points, levels, closed, boundary, ax=ax, control=False,
                           color=colour, label=f"{parameter} = {value}", **kwargs)
        lines.append(drawn["curve"])
    if control:
        P = _closed_path(validate_points(points), closed)
        lines.extend(ax.plot(P[:, 0], P[:, 1], color="0.55", linestyle="--", linewidth=0.9,
                             marker="o", markersize=3.5, label="control polygon"))
    return lines


def basic_limit_function(scheme: Scheme | Mask | str, levels: int = 8,
                         derivatives: int = 0) -> tuple[np.ndarray, list[np.ndarray]]:
    """Samples of the basic limit function phi (refinement of a unit impulse) and of its
    first ``derivatives`` derivatives, estimated by divided differences at level ``levels``.

    Returns ``(x, [phi, phi', ...])``; derivative k is sampled at the midpoints of its
    k-th differences (its x array is ``x`` trimmed and averaged accordingly) and returned
    on the grid ``x`` by linear interpolation, so all arrays share ``x``.

    Examples
    --------
    >>> x, (phi,) = basic_limit_function("b-spline", levels=6)
    >>> round(float(phi.max()), 4)  # the cubic B-spline peaks at 2/3
    0.6667
    """
    mask = as_mask(scheme)
    m = mask.arity
    width = (mask.stop - mask.start) // (m - 1) + 3
    n = 2 * width + 1
    impulse = np.zeros((n, 1))
    impulse[width, 0] = 1.0
    values, params = refine(mask, impulse, levels, closed=False, boundary="interior",
                            return_parameters=True)
    x = params - width
    # phi(x) = sum_i a_i phi(m x - i) lives on [start, stop] / (m - 1), shifted by -mu
    mu = float(mask.grid_shift())
    lo, hi = mask.start / (m - 1) - mu, mask.stop / (m - 1) - mu
    keep = (x >= lo - 1e-12) & (x <= hi + 1e-12)
    x, values = x[keep], values[keep]
    series = [values[:, 0]]
    h = float(m) ** -levels
    current, cx = values[:, 0], x
    for _ in range(derivatives):
        current = np.diff(current) / h
        cx = 0.5 * (cx[1:] + cx[:-1])
        series.append(np.interp(x, cx, current))
    return x, series


def plot_basic_limit_function(scheme: Scheme | Mask | str, levels: int = 8,
                              derivatives: int = 0, ax: Any = None,
                              **kwargs: Any) -> list[Any]:
    """Plot phi and its first ``derivatives`` derivatives (see :func:`basic_limit_function`).

    Returns one Line2D per function.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> len(plot_basic_limit_function("chaikin", levels=5, derivatives=1))
    2
    """
    ax = _axes(ax)
    x, series = basic_limit_function(scheme, levels, derivatives)
    lines = []
    for k, values in enumerate(series):
        label = "phi" if k == 0 else "phi" + "'" * k
        lines.extend(ax.plot(x, values, label=label, **kwargs))
    ax.axhline(0.0, color="0.7", linewidth=0.6)
    ax.set_xlabel("x")
    return lines


def curvature(points: np.ndarray, closed: bool = True) -> np.ndarray:
    """Signed curvature of a dense planar polyline (uniform parameter, central differences).

    Examples
    --------
    >>> t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    >>> k = curvature(np.column_stack([2 * np.cos(t), 2 * np.sin(t)]))
    >>> bool(np.allclose(k, 0.5, rtol=1e-3))
    True
    """
    P = np.asarray(points, dtype=np.float64)[:, :2]
    if closed:
        d1 = (np.roll(P, -1, axis=0) - np.roll(P, 1, axis=0)) / 2
        d2 = np.roll(P, -1, axis=0) - 2 * P + np.roll(P, 1, axis=0)
    else:
        d1 = np.gradient(P, axis=0)
        d2 = np.gradient(d1, axis=0)
    cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
    speed = np.linalg.norm(d1, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(speed > 0, cross / speed**3, 0.0)


def plot_curvature(scheme: Scheme | Mask | str, points: Any, levels: int = 7,
                   closed: bool = True, boundary: str = "reflect", ax: Any = None,
                   comb: bool = False, comb_scale: float | None = None,
                   **kwargs: Any) -> dict[str, Any]:
    """Curvature along the refined curve: against the parameter, or as a curvature comb.

    With ``comb=True`` the curve is drawn with a tooth along the normal at every few
    points, of length proportional to the curvature (``comb_scale``, default: a tenth of the
    curve's size over the largest |curvature|). Returns ``{"curvature": Line2D}`` or
    ``{"curve": Line2D, "comb": LineCollection, "envelope": Line2D}``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> sorted(plot_curvature("b-spline", square, levels=4, comb=True))
    ['comb', 'curve', 'envelope']
    """
    ax = _axes(ax)
    curve, params = refine(scheme, validate_points(points), levels, closed=closed,
                           boundary=boundary, return_parameters=True)
    kappa = curvature(curve, closed)
    if not comb:
        (line,) = ax.plot(params, kappa, **kwargs)
        ax.set_xlabel("parameter")
        ax.set_ylabel("curvature")
        return {"curvature": line}
    from matplotlib.collections import LineCollection

    tangent = np.gradient(curve[:, :2], axis=0)
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-300)
    size = float(np.max(np.ptp(curve[:, :2], axis=0)))
    scale = comb_scale if comb_scale is not None else 0.1 * size / max(
        float(np.max(np.abs(kappa))), 1e-300)
    tips = curve[:, :2] - scale * kappa[:, None] * normal
    step = max(1, len(curve) // 200)
    teeth = np.stack([curve[::step, :2], tips[::step]], axis=1)
    comb_lines = LineCollection(teeth, colors="tab:orange", linewidths=0.6)
    ax.add_collection(comb_lines)
    path = _closed_path(curve, closed)
    (curve_line,) = ax.plot(path[:, 0], path[:, 1], **kwargs)
    env = _closed_path(tips, closed)
    (envelope,) = ax.plot(env[:, 0], env[:, 1], color="tab:orange", linewidth=0.8)
    ax.set_aspect("equal", adjustable="datalim")
    return {"curve": curve_line, "comb": comb_lines, "envelope": envelope}


def plot_regularity(params: Sequence[float], lower: Sequence[float],
                    upper: Sequence[float] | None = None, ax: Any = None,
                    orders: Sequence[int] = (0, 1, 2, 3),
                    claimed: dict[int, Sequence[tuple[float, float]]] | None = None,
                    certified: dict[int, Sequence[tuple[float, float]]] | None = None,
                    **kwargs: Any) -> dict[str, Any]:
    """Hoelder exponent alpha over a parameter with the C^k levels and claimed ranges.

    ``lower``/``upper`` are bounds on alpha (a band when both are given). ``claimed`` maps an
    order k to the intervals a paper states for C^k (drawn as bars at height k); ``certified``
    the same for intervals our analysis proves. Returns ``{"alpha": Line2D, "band":
    PolyCollection or None, "levels": [Line2D], "claimed": [Line2D], "certified": [Line2D]}``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> art = plot_regularity([0, 1, 2], [1.0, 2.0, 1.5], claimed={1: [(0.0, 1.0)]})
    >>> len(art["claimed"]), art["band"] is None
    (1, True)
    """
    ax = _axes(ax)
    x = np.asarray(params, dtype=float)
    lo = np.asarray(lower, dtype=float)
    artists: dict[str, Any] = {"band": None, "levels": [], "claimed": [], "certified": []}
    style = {"color": "tab:blue", "linewidth": 1.5, "label": "alpha (lower bound)"}
    style.update(kwargs)
    (artists["alpha"],) = ax.plot(x, lo, **style)
    if upper is not None:
        artists["band"] = ax.fill_between(x, lo, np.asarray(upper, dtype=float),
                                          color=style["color"], alpha=0.25,
                                          label="alpha bounds")
    for k in orders:
        artists["levels"].append(ax.axhline(k, color="0.75", linewidth=0.7, zorder=0))
    for key, colour, offset in (("claimed", "tab:red", 0.12), ("certified", "tab:green", 0.24)):
        table = claimed if key == "claimed" else certified
        for k, intervals in (table or {}).items():
            for a, b in intervals:
                label = f"{key} C^k" if not artists[key] else None
                if a == b:  # an isolated parameter value: a marker, not a bar
                    (bar,) = ax.plot([a], [k + offset], color=colour, marker="o",
                                     markersize=6, linestyle="none", label=label)
                else:
                    (bar,) = ax.plot([a, b], [k + offset, k + offset], color=colour,
                                     linewidth=4, solid_capstyle="butt", alpha=0.85,
                                     label=label)
                artists[key].append(bar)
    ax.set_xlabel("parameter")
    ax.set_ylabel("Hoelder exponent")
    return artists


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
    grid = np.asarray(values, dtype=float)
    mesh = ax.pcolormesh(np.asarray(u, dtype=float), np.asarray(v, dtype=float), grid,
                         cmap=cmap, shading="nearest", **kwargs)
    outlines = []
    for poly in polygons:
        pts = np.asarray(list(poly), dtype=float)
        if len(pts) >= 2:
            closed = np.vstack([pts, pts[:1]])
            outlines.extend(ax.plot(closed[:, 0], closed[:, 1], color="white", linewidth=1.2))
    ax.set_xlabel("u")
    ax.set_ylabel("v")
    return {"mesh": mesh, "outlines": outlines}
