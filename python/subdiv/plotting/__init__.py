"""Plotting (matplotlib, imported lazily) and the paper figures.

Examples
--------
>>> from subdiv.plotting import plot_curve
>>> callable(plot_curve)
True
"""

from subdiv.core.lazy import lazy_exports
from subdiv.plotting.curves import (
    curvature,
    legend_outside,
    order_label,
    plot_basic_limit_function,
    plot_curvature,
    plot_curve,
    plot_family,
    plot_order_map,
    plot_region,
    plot_regularity,
)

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

# submodules load on first use: `subdiv.plotting.<module>` works without importing it
__getattr__, __dir__ = lazy_exports(__name__, globals(), {})
