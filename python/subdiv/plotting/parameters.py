"""Plots over a family's parameters that do not mislead: alpha over one parameter with its
exact special values sampled and marked, and the certified-order map over two parameters
in a window fitted to the region.

A grid alone misses the values where a family changes exactly: alpha of Wang-Li peaks at
t = 1/2 and t = 1 (alpha = 4), which a 41-point grid on [-1, 5/2] steps over (its highest
sample reads 3.93). :func:`alpha_samples` adds every value of
:func:`subdiv.analysis.windows.special_values` inside the window to the grid, and
:func:`plot_alpha` marks and annotates them.

Examples
--------
>>> values, special = alpha_samples("four-point", "w", ("0", "1/5"), 5)
>>> [str(v) for v in values]
['0', '1/20', '1/16', '1/10', '3/20', '1/5']
>>> [str(p.value) for p in special]
['1/16']
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import sympy

from subdiv.analysis.windows import SpecialPoint, special_values, sweep_window
from subdiv.core._checks import check_int, check_text
from subdiv.core.convert import SchemeLike, as_scheme
from subdiv.core.errors import InvalidArgumentError, SubdivError
from subdiv.plotting.curves import _axes, legend_outside, plot_order_map, plot_regularity

__all__ = ["alpha_samples", "fit_region_window", "plot_alpha", "plot_certified_orders",
           "region_title"]

REGION_MARGIN = 0.08
"""Margin around the certified region, as a fraction of its extent on each axis."""
COARSE_POINTS = 25
"""Grid points per axis of the passes that find the certified region."""
GROW_STEPS = 4
"""Times the search window may grow on a side the region still touches."""


def _window(scheme: Any, parameter: str, window: Any) -> tuple[sympy.Expr, sympy.Expr]:
    from subdiv.core.mask import exact_value

    if window is None:
        return sweep_window(scheme, parameter)
    if isinstance(window, str) or not isinstance(window, Sequence) or len(window) != 2:
        raise InvalidArgumentError(f"window must be a pair (low, high), got {window!r}")
    try:  # floats are read as the decimals they print as; text by our grammar
        lo, hi = (w if isinstance(w, sympy.Basic) else
                  sympy.Rational(repr(w)) if isinstance(w, float) else exact_value(w)
                  for w in window)
    except (TypeError, ValueError, SubdivError):
        raise InvalidArgumentError(f"window must be two numbers, got {window!r}") from None
    if not (lo.is_real and hi.is_real and bool(lo < hi)):
        raise InvalidArgumentError(f"window must be increasing real numbers, got {window!r}")
    return lo, hi


def alpha_samples(scheme: SchemeLike, parameter: str, window: Any = None, points: int = 41
                  ) -> tuple[list[sympy.Expr], tuple[SpecialPoint, ...]]:
    """The exact parameter values a plot of alpha samples: ``points`` evenly spaced from
    the window's low to its high end, and every special value inside the window.

    Returns ``(values, special)``: the sorted exact values, and the special values among
    them (:class:`~subdiv.analysis.windows.SpecialPoint`, with their reasons).

    Examples
    --------
    >>> values, special = alpha_samples("wang-li-2018", "t", ("-1", "5/2"), 8)
    >>> [str(p.value) for p in special if p.member]
    ['1/2', '1']
    >>> len(values)  # 8 grid points (0, 1/2 and 1 among them) and 5 irrational range ends
    13
    """
    from subdiv.analysis.regularity import exact_grid

    parameter = check_text(parameter, "parameter")
    points = check_int(points, "points", lo=2, hi=100_000)
    lo, hi = _window(scheme, parameter, window)
    inside = tuple(p for p in special_values(scheme, parameter)
                   if bool(lo <= p.value) and bool(p.value <= hi))
    values = {v: float(v) for v in exact_grid(lo, hi, points)}
    for p in inside:
        values.setdefault(p.value, float(p.value))
    return sorted(values, key=values.__getitem__), inside


def _alpha_text(lower: float, upper: float, exact: bool) -> str:
    if not np.isfinite(lower):
        return "no limit"
    return f"$\\alpha$ = {lower:.4g}" if exact else f"$\\alpha \\geq$ {lower:.4g}"


def plot_alpha(scheme: SchemeLike, parameter: str, window: Any = None, points: int = 41,
               ax: Any = None) -> dict[str, Any]:
    """alpha over one parameter, sampled on a grid plus every exact special value.

    The special members (a higher difference order holds only there) are marked with a
    diamond and annotated with their value and alpha; the ends of the exact L = 1 ranges
    with a small circle. The legend says what each mark is and that the line joins the
    samples. Returns the artists of :func:`~subdiv.plotting.curves.plot_regularity` and
    ``"samples"`` (floats), ``"special"`` (the SpecialPoints), ``"sweep"``,
    ``"members"``, ``"ends"`` (Line2D or None) and ``"notes"`` (the annotations).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> drawn = plot_alpha("four-point", "w", ("0", "1/5"), 5)
    >>> float(max(drawn["alpha"].get_ydata()))
    2.0
    """
    from subdiv.analysis.regularity import regularity_sweep

    ax = _axes(ax)
    values, special = alpha_samples(scheme, parameter, window, points)
    sweep = regularity_sweep(scheme, parameter, values)
    xs = np.array([float(v) for v in values])
    lower = np.array(sweep.lower, dtype=float)
    upper = np.array(sweep.upper, dtype=float)
    drawn = plot_regularity(xs, lower, upper, ax=ax)
    drawn["alpha"].set_label(drawn["alpha"].get_label() + ";\nthe line joins the samples")
    where = {v: i for i, v in enumerate(values)}
    members = [p for p in special if p.member]
    ends = [p for p in special if not p.member]
    drawn.update(samples=xs.tolist(), special=special, sweep=sweep, members=None,
                 ends=None, notes=[])
    if ends:
        idx = [where[p.value] for p in ends]
        (drawn["ends"],) = ax.plot(xs[idx], lower[idx], linestyle="none", marker="o",
                                   markersize=4, markerfacecolor="white",
                                   markeredgecolor="tab:blue",
                                   label="end of an exact $L = 1$ $C^k$ range (sampled)")
    if members:
        idx = [where[p.value] for p in members]
        (drawn["members"],) = ax.plot(xs[idx], lower[idx], linestyle="none", marker="D",
                                      markersize=5, color="black",
                                      label="special member: higher difference order "
                                            "(sampled)")
        for i, p in zip(idx, members, strict=True):
            text = (f"{parameter} = {sympy.sstr(p.value)}\n"
                    f"{_alpha_text(lower[i], upper[i], bool(sweep.exact[i]))}")
            drawn["notes"].append(ax.annotate(
                text, xy=(xs[i], lower[i]), xytext=(0, 8), textcoords="offset points",
                ha="center", va="bottom", fontsize=7,
                bbox={"boxstyle": "round,pad=0.2", "facecolor": "white", "edgecolor": "0.7",
                      "alpha": 0.9}))
    finite = lower[np.isfinite(lower)]
    if finite.size:  # room above the highest point for its annotation
        top, bottom = float(finite.max()), float(min(finite.min(), 0.0))
        ax.set_ylim(bottom - 0.05 * (top - bottom + 1e-9),
                    top + (0.28 if members else 0.08) * (top - bottom + 1e-9))
    ax.set_xlabel(parameter)
    return drawn


def region_title(label: str, lmax: int) -> str:
    """The words over a certified-order map.

    Examples
    --------
    >>> region_title("tan-wang-shi-2017", 2)
    'tan-wang-shi-2017: $C^k$ by the L-step norm criterion, $L \\\\leq 2$'
    """
    return f"{label}: $C^k$ by the L-step norm criterion, $L \\leq {lmax}$"


def _order_grid(mask: Any, names: tuple[str, str], lmax: int, grid: tuple[int, int],
                window: Any) -> tuple[np.ndarray, tuple[tuple[float, float], ...]]:
    from subdiv.analysis.ranges import two_parameter_regions

    regions = two_parameter_regions(mask, names, lmax=lmax, grid=grid, window=window)
    return np.array(regions.order_map, dtype=int), regions.window


def fit_region_window(scheme: SchemeLike, names: tuple[str, str], lmax: int = 2,
                      start: Any = None, margin: float = REGION_MARGIN
                      ) -> tuple[tuple[float, float], tuple[float, float]]:
    """A window ``((u0, u1), (v0, v1))`` holding every point where the norm criterion
    (L <= ``lmax``) certifies C^0, with ``margin`` of its extent around it on each side.

    A coarse pass finds the region, starting from ``start`` (default: the exact L = 1 C^0
    polygon with 10% around it); a side the region still touches is pushed out by half
    the window, at most :data:`GROW_STEPS` times. Nothing certified: the start window.

    Examples
    --------
    >>> (u0, u1), (v0, v1) = fit_region_window("tan-wang-shi-2017", ("u", "v"))
    >>> u0 < -1 and u1 > 3 and v0 < -1 and v1 > 3
    True
    """
    found = as_scheme(scheme)
    window = start
    for step in range(GROW_STEPS + 1):
        orders, window = _order_grid(found.mask, names, lmax, (COARSE_POINTS,) * 2, window)
        (u0, u1), (v0, v1) = window
        ok = orders >= 0  # rows follow v, columns u
        if not ok.any():
            return (u0, u1), (v0, v1)
        cols, rows = np.flatnonzero(ok.any(axis=0)), np.flatnonzero(ok.any(axis=1))
        last = COARSE_POINTS - 1
        du, dv = (u1 - u0) / 2, (v1 - v0) / 2
        grown = ((u0 - du * (cols[0] == 0), u1 + du * (cols[-1] == last)),
                 (v0 - dv * (rows[0] == 0), v1 + dv * (rows[-1] == last)))
        if grown == window or step == GROW_STEPS:
            break
        window = grown
    us, vs = np.linspace(u0, u1, COARSE_POINTS), np.linspace(v0, v1, COARSE_POINTS)
    cu, cv = us[1] - us[0], vs[1] - vs[0]  # the region's edge lies within a cell outside
    lo_u, hi_u = us[cols[0]] - cu * (cols[0] > 0), us[cols[-1]] + cu * (cols[-1] < last)
    lo_v, hi_v = vs[rows[0]] - cv * (rows[0] > 0), vs[rows[-1]] + cv * (rows[-1] < last)
    pu, pv = margin * (hi_u - lo_u), margin * (hi_v - lo_v)
    return ((float(lo_u - pu), float(hi_u + pu)), (float(lo_v - pv), float(hi_v + pv)))


def plot_certified_orders(scheme: SchemeLike, names: tuple[str, str], window: Any = None,
                          points: int = 41, lmax: int = 2, ax: Any = None
                          ) -> dict[str, Any]:
    """The highest C^k the L-step norm criterion certifies at each (u, v), L <= ``lmax``.

    ``window`` ``((u0, u1), (v0, v1))`` defaults to :func:`fit_region_window`. The
    legend says what a colour certifies (a sufficient condition: "none certified" does
    not mean not smooth) and the axes get :func:`region_title`. Returns the artists of
    :func:`~subdiv.plotting.curves.plot_order_map` and ``"window"``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> drawn = plot_certified_orders("tan-wang-shi-2017", ("u", "v"), points=9)
    >>> drawn["legend"].get_title().get_text().startswith("certified")
    True
    """
    found = as_scheme(scheme)
    points = check_int(points, "points", lo=2, hi=2001)
    lmax = check_int(lmax, "lmax", lo=1, hi=14)
    ax = _axes(ax)
    if window is None:
        window = fit_region_window(found, names, lmax)
    orders, window = _order_grid(found.mask, names, lmax, (points, points), window)
    (u0, u1), (v0, v1) = window
    drawn = plot_order_map(np.linspace(u0, u1, points), np.linspace(v0, v1, points), orders,
                           ax=ax, legend=False)
    for patch in drawn["handles"]:
        if patch.get_label() != "none certified":
            patch.set_label(f"{patch.get_label()} certified")
        else:
            patch.set_label("none certified (may still be smooth)")
    m = found.mask.arity
    drawn["legend"] = legend_outside(
        ax, drawn["handles"],
        title=f"certified: $\\|((1/{m}) S_{{k+1}})^L\\| < 1$\nfor some $L \\leq {lmax}$ "
              "(sufficient)")
    ax.set_xlim(u0, u1)
    ax.set_ylim(v0, v1)
    ax.set_xlabel(names[0])
    ax.set_ylabel(names[1])
    ax.set_title(region_title(found.label, lmax), fontsize=9)
    drawn["window"] = ((u0, u1), (v0, v1))
    return drawn
