"""Reference refinement in plain numpy: obvious slicing, one level at a time.

Examples
--------
>>> import numpy as np
>>> from subdiv.core.catalog import scheme
>>> from subdiv.refinement.plan import make_plan
>>> mask = scheme("chaikin").mask
>>> plan = make_plan(mask, 3, 1, closed=True)
>>> refine_closed(np.eye(3), mask.to_numpy(), mask.start, 2, 1).shape
(6, 3)
"""

from __future__ import annotations

import numpy as np

from subdiv.refinement.plan import RefinementPlan

__all__ = ["extend_with_ghosts", "refine_closed", "refine_open", "run_plan"]


def refine_closed(
    points: np.ndarray, coeffs: np.ndarray, start: int, arity: int, levels: int
) -> np.ndarray:
    """Periodic refinement: ``out[i] = sum_j a_{i - m j} P[j mod n]``, ``levels`` times."""
    current = np.array(points, dtype=np.float64, copy=True)
    for _ in range(levels):
        n = current.shape[0]
        out = np.zeros((arity * n, current.shape[1]))
        for offset, c in enumerate(coeffs):
            if c == 0.0:
                continue
            e = start + offset
            r, s = e % arity, e // arity
            # fine index m q + r uses coarse index q - s
            out[r::arity] += c * np.roll(current, s, axis=0)
        current = out
    return current


def extend_with_ghosts(points: np.ndarray, left: int, right: int, mode: int) -> np.ndarray:
    """Add ghost points: mode 1 point reflection, mode 2 linear extrapolation."""
    if left == 0 and right == 0:
        return points
    first, last = points[0], points[-1]
    g_left = np.arange(left, 0, -1)[:, None]  # farthest ghost first
    g_right = np.arange(1, right + 1)[:, None]
    if mode == 1:
        ghosts_l = 2 * first - points[g_left[:, 0]]
        ghosts_r = 2 * last - points[-1 - g_right[:, 0]]
    elif mode == 2:
        ghosts_l = first - g_left * (points[1] - first)
        ghosts_r = last + g_right * (last - points[-2])
    else:
        raise ValueError(f"ghost points requested with mode {mode}")
    return np.concatenate([ghosts_l, points, ghosts_r], axis=0)


def refine_open(
    points: np.ndarray,
    coeffs: np.ndarray,
    start: int,
    arity: int,
    plan_rows: np.ndarray,
    ghost_mode: int,
) -> np.ndarray:
    """Open refinement following plan rows (ghost_left, ghost_right, in_first, out_first,
    out_count), the same contract as the Rust kernel."""
    current = np.array(points, dtype=np.float64, copy=True)
    for gl, gr, in_first, out_first, out_count in plan_rows.tolist():
        ext = extend_with_ghosts(current, gl, gr, ghost_mode)
        ext_first = in_first - gl
        out = np.zeros((out_count, current.shape[1]))
        for offset, c in enumerate(coeffs):
            if c == 0.0:
                continue
            e = start + offset
            r, s = e % arity, e // arity
            # outputs i = m q + r in [out_first, out_first + out_count)
            q0 = -((r - out_first) // arity)  # ceil((out_first - r) / m)
            q1 = (out_first + out_count - 1 - r) // arity
            if q1 < q0:
                continue
            j0 = q0 - s - ext_first
            j1 = q1 - s - ext_first
            if j0 < 0 or j1 >= ext.shape[0]:
                raise ValueError("refinement plan reads outside the extended polygon")
            i0 = arity * q0 + r - out_first
            out[i0 :: arity][: q1 - q0 + 1] += c * ext[j0 : j1 + 1]
        current = out
    return current


def run_plan(points: np.ndarray, coeffs: np.ndarray, start: int, plan: RefinementPlan,
             ghost_mode: int) -> np.ndarray:
    """Execute ``plan`` on a 2-D float64 array."""
    levels = len(plan.sizes) - 1
    if plan.closed:
        return refine_closed(points, coeffs, start, plan.arity, levels)
    return refine_open(points, coeffs, start, plan.arity, plan.as_array(), ghost_mode)
