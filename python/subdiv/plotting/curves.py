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

from subdiv.analysis.limit import LimitError, basic_limit_function, check_smoothness
from subdiv.core._checks import check_bool, check_choice, check_int, check_real, check_text
from subdiv.core.convert import SchemeLike, as_scheme
from subdiv.core.errors import InvalidArgumentError, InvalidPointsError
from subdiv.refinement.plan import BOUNDARY_MODES
from subdiv.refinement.refine import refine, validate_points

PLOT_MAX_LEVELS = 12
"""Most refinement levels a plot draws (a plot shows at most a few thousand points)."""

__all__ = [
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
        if not all(hasattr(ax, name) for name in ("plot", "set_xlabel", "set_title")):
            raise InvalidArgumentError(f"ax must be matplotlib Axes, got {type(ax).__name__}")
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots()
    return ax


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


def _unproven(ax: Any, note: str | None) -> None:
    """Title a forced plot of a derivative the scheme is not proven to have."""
    if note:
        title = ax.get_title()
        ax.set_title(f"{title}  [unproven: {note}]" if title else f"unproven: {note}",
                     fontsize=9, color="tab:red")


def _closed_path(points: np.ndarray, closed: bool) -> np.ndarray:
    return np.vstack([points, points[:1]]) if closed else points


def plot_curve(scheme: SchemeLike, points: Any, levels: int = 6, closed: bool = True,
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
    curve = refine(scheme, P, _levels(levels), closed=closed, boundary=boundary)
    artists: dict[str, Any] = {}
    if check_bool(control, "control"):
        style = {"color": "0.55", "linestyle": "--", "linewidth": 0.9, "marker": "o",
                 "markersize": 3.5}
        style.update(_style(control_kw, "control_kw"))
        ctrl = _closed_path(P, closed)
        (artists["control"],) = ax.plot(ctrl[:, 0], ctrl[:, 1], **style)
    path = _closed_path(curve, closed)
    style = {"linewidth": 1.6}
    style.update(kwargs)
    (artists["curve"],) = ax.plot(path[:, 0], path[:, 1], **style)
    ax.set_aspect("equal", adjustable="datalim")
    return artists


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
    ax = _axes(ax)
    family = as_scheme(scheme)
    parameter = check_text(parameter, "parameter")
    if isinstance(values, str | bytes) or not hasattr(values, "__iter__"):
        raise InvalidArgumentError(f"values must be a sequence of parameter values, got "
                                   f"{values!r}")
    values = list(values)
    if not 1 <= len(values) <= 64:
        raise InvalidArgumentError(f"plot_family draws 1 to 64 curves, got {len(values)}")
    P = validate_points(points)
    levels = _levels(levels)
    closed = check_bool(closed, "closed")
    boundary = check_choice(boundary, "boundary", BOUNDARY_MODES)
    colours = _cmap(cmap)(np.linspace(0.0, 0.9, max(len(values), 1)))
    lines = []
    for value, colour in zip(values, colours, strict=True):
        bound = family.bind({parameter: value})
        drawn = plot_curve(bound, points, levels, closed, boundary, ax=ax, control=False,
                           color=colour, label=f"{parameter} = {value}", **kwargs)
        lines.append(drawn["curve"])
    if check_bool(control, "control"):
        P = _closed_path(P, closed)
        lines.extend(ax.plot(P[:, 0], P[:, 1], color="0.55", linestyle="--", linewidth=0.9,
                             marker="o", markersize=3.5, label="control polygon"))
    return lines


def plot_basic_limit_function(scheme: SchemeLike, levels: int = 8, derivatives: int = 0,
                              ax: Any = None, force: bool = False,
                              **kwargs: Any) -> list[Any]:
    """Plot phi and its first ``derivatives`` derivatives, exact at the points
    ``i / m^levels`` (:func:`subdiv.analysis.limit.basic_limit_function`).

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
    lines = list(ax.plot(x, phi, label="phi", **kwargs))
    previous = phi
    for k in range(1, derivatives + 1):
        try:
            xk, values = basic_limit_function(mask, levels, k, force=True)
        except LimitError:  # forced past what exists: divided differences, titled unproven
            h = float(mask.arity) ** -levels
            xk, values = x, np.gradient(previous, h)
        previous = np.interp(x, xk, values)
        lines.extend(ax.plot(xk, values, label="phi" + "'" * k, **kwargs))
    ax.axhline(0.0, color="0.7", linewidth=0.6)
    ax.set_xlabel("x")
    _unproven(ax, note)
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
    P = validate_points(points)
    if P.ndim != 2 or P.shape[1] < 2 or P.shape[0] < 3:
        raise InvalidPointsError(f"curvature needs a planar polyline of shape (n >= 3, 2), "
                                 f"got {P.shape}")
    P = P[:, :2]
    if check_bool(closed, "closed"):
        d1 = (np.roll(P, -1, axis=0) - np.roll(P, 1, axis=0)) / 2
        d2 = np.roll(P, -1, axis=0) - 2 * P + np.roll(P, 1, axis=0)
    else:
        d1 = np.gradient(P, axis=0)
        d2 = np.gradient(d1, axis=0)
    cross = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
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
    curve's size over the largest |curvature|). Returns ``{"curvature": Line2D}`` or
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
    levels = _levels(levels)
    comb = check_bool(comb, "comb")
    force = check_bool(force, "force", LimitError)
    if comb_scale is not None:
        comb_scale = check_real(comb_scale, "comb_scale", positive=True)
    ax = _axes(ax)
    note = check_smoothness(scheme, 2, force=force)
    curve, params = refine(scheme, P, levels, closed=closed,
                           boundary=boundary, return_parameters=True)
    kappa = curvature(curve, closed)
    if not comb:
        (line,) = ax.plot(params, kappa, **kwargs)
        ax.set_xlabel("parameter")
        ax.set_ylabel("curvature")
        _unproven(ax, note)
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
    _unproven(ax, note)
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
    x = _real_array(params, "params")
    lo = _alpha_array(lower, "lower", x.size)
    up = None if upper is None else _alpha_array(upper, "upper", x.size)
    if isinstance(orders, str) or not hasattr(orders, "__iter__"):
        raise InvalidArgumentError(f"orders must be a sequence of integers, got {orders!r}")
    orders = [check_int(k, "an order k", lo=0, hi=64) for k in orders]
    claimed, certified = _intervals(claimed, "claimed"), _intervals(certified, "certified")
    artists: dict[str, Any] = {"band": None, "levels": [], "claimed": [], "certified": []}
    style = {"color": "tab:blue", "linewidth": 1.5, "label": "alpha (lower bound)"}
    style.update(kwargs)
    (artists["alpha"],) = ax.plot(x, lo, **style)
    if upper is not None:
        artists["band"] = ax.fill_between(x, lo, up,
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
