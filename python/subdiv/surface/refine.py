"""Tensor-product refinement of control nets: any curve scheme in each direction.

A control net ``P`` of shape (m, n, d) has rows ``i`` (direction **u**, m points) and
columns ``j`` (direction **v**, n points). The tensor-product scheme of a u-scheme with
subdivision matrix ``S_u`` and a v-scheme with ``S_v`` maps it to ``S_u P S_v^T``
(coordinate by coordinate). The product is separable and the two directions commute, so
the compiled kernel refines both directions and all levels per cache-sized tile of the
output (threads over tiles), the way the curve kernel fuses levels: no intermediate level
leaves the cache and the output is written once. Without the compiled kernel it is done
as two batches of curve refinements with :func:`subdiv.refine`:

1. all levels along u: the net is one curve of m points whose "coordinates" are the n * d
   numbers of a row, so the (m, n*d) array refines as it lies in memory, no transpose;
2. all levels along v: the u-refined array (M, n, d) is a batch of M curves of n points,
   refined straight into the output (M, N, d).

The kernel's tile buffers, or else the one u-refined array (M * n * d values), count
against ``memory_limit`` together with the output.
Each direction is closed (periodic) or open with one of the curve boundary modes
(:mod:`subdiv.plan`): open-open is a plane patch, closed-open a cylinder, closed-closed a
torus.

Examples
--------
>>> import numpy as np
>>> from subdiv.surface import refine
>>> net = np.zeros((4, 5, 3))
>>> refine("chaikin", net, levels=2).shape
(16, 20, 3)
>>> refine(("chaikin", "dubuc-deslauriers"), net, levels=1, closed=(True, False)).shape
(8, 9, 3)
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

from subdiv.core.budget import check_allocation, check_memory_limit
from subdiv.core.convert import SchemeLike, as_mask
from subdiv.core.errors import InvalidArgumentError, OutputBufferError, SubdivWarning
from subdiv.core.mask import Mask
from subdiv.core.scheme import Scheme
from subdiv.refinement.plan import GHOST_MODE_CODES, RefinementPlan, make_plan
from subdiv.refinement.refine import (
    _check_threads,
    _convergence_warning,
    _kernel,
    _kernel_error,
    _label,
    _plan_rows,
    check_kernel_caps,
)
from subdiv.refinement.refine import refine as refine_curves
from subdiv.surface.errors import NetError

__all__ = ["SchemeLike", "as_mask_pair", "net_plans", "pair", "refine", "validate_net"]

_DTYPES = (np.dtype(np.float64), np.dtype(np.float32))


def pair(value: Any, name: str, single: tuple[type, ...]) -> tuple[Any, Any]:
    """``(value, value)`` for a single value, the two entries of a pair as they are.

    Examples
    --------
    >>> pair(True, "closed", (bool,)), pair((True, False), "closed", (bool,))
    ((True, True), (True, False))
    """
    if not isinstance(single, tuple) or not all(isinstance(t, type) for t in single):
        raise InvalidArgumentError(f"single must be a tuple of types, got {single!r}")
    if isinstance(value, single):
        return value, value
    if isinstance(value, Sequence) and not isinstance(value, str) and len(value) == 2:
        return value[0], value[1]
    raise InvalidArgumentError(
        f"{name} must be one value for both directions or a pair (u, v), got {value!r}")


def as_mask_pair(scheme: SchemeLike | Sequence[SchemeLike]) -> tuple[Mask, Mask]:
    """The bound masks (u, v) of one scheme or a pair of schemes (names, Schemes, Masks).

    Examples
    --------
    >>> mu, mv = as_mask_pair(("chaikin", "dubuc-deslauriers"))
    >>> mu.arity, mv.support
    (2, (-3, 3))
    """
    u, v = pair(scheme, "scheme", (str, Scheme, Mask))
    return as_mask(u), as_mask(v)


def _check_closed(closed: Any) -> tuple[bool, bool]:
    cu, cv = pair(closed, "closed", (bool, np.bool_))
    for c in (cu, cv):
        if not isinstance(c, bool | np.bool_):
            raise InvalidArgumentError(f"closed must be True/False or a pair of them, "
                                       f"got {closed!r}")
    return bool(cu), bool(cv)


def _check_levels(levels: Any) -> tuple[int, int]:
    lu, lv = pair(levels, "levels", (int, np.integer))
    for k in (lu, lv):
        if isinstance(k, bool) or not isinstance(k, int | np.integer) or k < 0:
            raise InvalidArgumentError(
                f"levels must be a non-negative integer or a pair of them, got {levels!r}")
    return int(lu), int(lv)


def _check_dtype(dtype: Any) -> np.dtype:
    if dtype is None:
        return np.dtype(np.float64)
    try:
        kind = np.dtype(dtype)
    except TypeError:
        kind = None
    if kind is None or kind not in _DTYPES:
        raise InvalidArgumentError(f"dtype must be float64 or float32, got {dtype!r}")
    return kind


def validate_net(net: Any, dtype: Any = np.float64) -> np.ndarray:
    """Convert to a finite array of shape (m, n, d) or (b, m, n, d).

    Raises
    ------
    NetError
        Naming what is wrong (shape, ragged rows, non-numbers, NaN or inf) and what is allowed.

    Examples
    --------
    >>> validate_net([[[0, 0, 0], [1, 0, 0]], [[0, 1, 0], [1, 1, 1]]]).shape
    (2, 2, 3)
    >>> validate_net(np.zeros((3, 3)))
    Traceback (most recent call last):
    ...
    subdiv.surface.errors.NetError: a control net must have shape ...; got shape (3, 3)...
    """
    try:
        raw = np.asarray(net)
    except (ValueError, TypeError):
        raw = None
    if raw is None or (raw.dtype == object and raw.ndim < 3):
        raise NetError("a control net must be a rectangular numeric array of shape (m, n, d) "
                       "or (b, m, n, d): rows of unequal length (ragged net)")
    if np.iscomplexobj(raw) or raw.dtype == bool:
        raise NetError(f"net coordinates must be real numbers, got dtype {raw.dtype}")
    if raw.ndim not in (3, 4):
        hint = " (for scalar data use net[..., None])" if raw.ndim == 2 else ""
        raise NetError(f"a control net must have shape (m, n, d) or (b, m, n, d); got shape "
                       f"{raw.shape}{hint}")
    try:
        arr = np.asarray(raw, dtype=dtype)
    except (ValueError, TypeError) as err:
        raise NetError(f"net coordinates must be numbers: {err}") from None
    if 0 in arr.shape:
        raise NetError(f"the control net is empty (shape {arr.shape})")
    with np.errstate(over="ignore", invalid="ignore"):
        total = arr.sum()
    if not np.isfinite(total) and not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise NetError(f"the net contains NaN or infinite values (first at index "
                       f"{tuple(bad.tolist())})")
    return arr


def net_plans(masks: tuple[Mask, Mask], shape: tuple[int, int], levels: Any = 1,
              closed: Any = (True, True), boundary: Any = "reflect"
              ) -> tuple[RefinementPlan, RefinementPlan]:
    """The curve plans (u, v) of a net of ``shape = (m, n)``: sizes, parameters, boundaries.

    Raises :class:`~subdiv.errors.BoundaryError` for a direction too short for its scheme.

    Examples
    --------
    >>> pu, pv = net_plans(as_mask_pair("dubuc-deslauriers"), (5, 4), 2, (False, True))
    >>> pu.output_size, pv.output_size
    (17, 16)
    """
    mu, mv = pair(masks, "masks", (Mask,))
    su, sv = pair(shape, "shape", ())
    cu, cv = _check_closed(closed)
    lu, lv = _check_levels(levels)
    bu, bv = pair(boundary, "boundary", (str,))
    return (make_plan(mu, su, lu, closed=cu, boundary=bu),
            make_plan(mv, sv, lv, closed=cv, boundary=bv))


def _check_out(out: Any, shape: tuple[int, ...], kind: np.dtype, net: np.ndarray) -> None:
    if not isinstance(out, np.ndarray):
        raise OutputBufferError(f"out must be a numpy array, got {type(out).__name__}")
    if out.shape != shape:
        raise OutputBufferError(f"out has shape {out.shape}, the refined net has shape {shape}")
    if out.dtype != kind:
        raise OutputBufferError(f"out has dtype {out.dtype}, the result has dtype {kind} "
                                "(pass dtype= to match)")
    if not out.flags.c_contiguous:
        raise OutputBufferError("out must be C-contiguous (use np.empty(shape) or .copy())")
    if not out.flags.writeable:
        raise OutputBufferError("out is read-only")
    if np.may_share_memory(out, net):
        raise OutputBufferError("out shares memory with the net; pass a separate buffer")


def refine(
    scheme: SchemeLike | Sequence[SchemeLike],
    net: Any,
    levels: int | tuple[int, int] = 1,
    closed: bool | tuple[bool, bool] = (True, True),
    boundary: str | tuple[str, str] = "reflect",
    *,
    out: np.ndarray | None = None,
    threads: int | None = None,
    dtype: Any = None,
    memory_limit: int | None = None,
) -> np.ndarray:
    """Refine a control net (or a batch of nets) with the tensor product of curve schemes.

    Parameters
    ----------
    scheme : Scheme, Mask, str or a pair of them
        One bound scheme for both directions, or ``(u_scheme, v_scheme)``; each of any
        arity (a binary u and a ternary v scheme is fine).
    net : array_like, shape (m, n, d) or (b, m, n, d)
        Control points ``net[i, j]``: i runs along u, j along v; any dimension d >= 1.
    levels : int or (int, int)
        Refinement steps in both directions, or per direction.
    closed : bool or (bool, bool)
        Periodic (``True``) or open, per direction: ``(True, True)`` is a torus,
        ``(True, False)`` a cylinder, ``(False, False)`` a plane patch.
    boundary : str or (str, str)
        Boundary mode of the open directions: ``"reflect"``, ``"linear"`` or
        ``"interior"`` (see :mod:`subdiv.plan`).
    out : ndarray, optional
        C-contiguous writeable array of the result's shape and dtype; it is returned.
    threads : int, optional
        Threads of the fused kernel (default: all cores).
    dtype : float64 or float32, optional
        Floating-point type of the computation and the result (default float64).
    memory_limit : int, optional
        Byte budget for what the call allocates, checked before any work: the output
        (M * N * d values) unless ``out`` is given, plus the compiled kernel's tile buffers
        (without the kernel: the u-refined temporary, M * n * d values) (default
        :data:`subdiv.DEFAULT_MEMORY_LIMIT`).

    Returns
    -------
    ndarray, shape (M, N, d) or (b, M, N, d)
        ``S_u P S_v^T`` in every coordinate, with the curve subdivision matrices ``S_u``,
        ``S_v`` of :func:`subdiv.subdivision_matrix`.

    Raises
    ------
    NetError
        A net of the wrong shape, with non-numbers, NaN or inf.
    BoundaryError
        An open direction too short for its scheme and mode, or an unknown mode.
    OutputBufferError, InvalidArgumentError, MemoryBudgetError
        As for :func:`subdiv.refine`. Every check happens before any work.

    Examples
    --------
    >>> import numpy as np
    >>> import subdiv
    >>> from subdiv.surface import refine
    >>> plane = np.stack(np.meshgrid(np.arange(4.0), np.arange(5.0), [0.0],
    ...                              indexing="ij"), axis=-1)[:, :, 0, :]
    >>> four = subdiv.scheme("four-point", w="1/16")
    >>> fine = refine(four, plane, levels=1, closed=False)
    >>> fine.shape, fine[1, 1].tolist()   # the four-point scheme reproduces the plane
    ((7, 9, 3), [0.5, 0.5, 0.0])
    >>> out = np.empty((7, 9, 3), dtype=np.float32)
    >>> refine(four, plane, closed=False, out=out, dtype=np.float32) is out
    True
    """
    masks = as_mask_pair(scheme)
    kind = _check_dtype(dtype)
    budget = check_memory_limit(memory_limit)
    cu, cv = _check_closed(closed)
    lu, lv = _check_levels(levels)
    bu, bv = pair(boundary, "boundary", (str,))
    arr = validate_net(net, kind)
    batched = arr.ndim == 4
    arr4 = arr if batched else arr[None]
    b, m, n, d = arr4.shape
    plan_u, plan_v = net_plans(masks, (m, n), (lu, lv), (cu, cv), (bu, bv))
    big_m, big_n = plan_u.output_size, plan_v.output_size
    shape = (b, big_m, big_n, d) if batched else (big_m, big_n, d)
    if out is not None:
        _check_out(out, shape, kind, arr)
    fused = _kernel is not None
    temporary = b * big_m * n * d * kind.itemsize if lu > 0 and not fused else 0
    result = 0 if out is not None else b * big_m * big_n * d * kind.itemsize
    # the budget, and what the machine can hold whatever the budget says, before allocating
    left = check_allocation(
        temporary + result, budget,
        f"refining a {m} x {n} net by ({lu}, {lv}) level(s) gives {big_m:,} x {big_n:,} "
        f"points x {d * b} coordinates", hint="use fewer levels, pass out=, or raise "
        "memory_limit", detail=" (output plus the kernel's buffers)" if fused else
        " (output plus the u-refined temporary)")
    if out is None:
        out = np.empty(shape, dtype=kind)
    if fused:
        _refine_fused(masks, arr4, out, (plan_u, plan_v), threads, left)
        return out
    # Along u: each net of the batch is one curve of m points with n * d coordinates.
    if lu > 0:
        along_u = refine_curves(masks[0], arr4.reshape(b, m, n * d), lu, closed=cu,
                                boundary=bu, threads=threads, dtype=kind, memory_limit=budget)
    else:
        along_u = np.ascontiguousarray(arr4)
    # Along v: the b * M rows are a batch of curves of n points, written into out.
    rows_in = along_u.reshape(b * big_m, n, d)
    rows_out = out.reshape(b * big_m, big_n, d)
    if lv > 0:
        refine_curves(masks[1], rows_in, lv, closed=cv, boundary=bv, out=rows_out,
                      threads=threads, dtype=kind, memory_limit=budget)
    else:
        rows_out[...] = rows_in
    return out


def _refine_fused(masks: tuple[Mask, Mask], arr4: np.ndarray, out: np.ndarray,
                  plans: tuple[RefinementPlan, RefinementPlan], threads: int | None,
                  budget: int) -> None:
    """Both directions and all levels per tile in the compiled kernel, into ``out``; the
    kernel refuses tile buffers over ``budget`` bytes before allocating them."""
    nthreads = _check_threads(threads)
    directions = []
    for mask, plan in zip(masks, plans, strict=True):
        levels = len(plan.sizes) - 1
        check_kernel_caps(mask)
        coeffs = mask.to_numpy()  # refuses coefficients beyond the float range
        if levels > 0 and (note := _convergence_warning(mask, _label(mask))):
            warnings.warn(note, SubdivWarning, stacklevel=3)
        directions.append((coeffs, mask.start, mask.arity, levels, _plan_rows(plan),
                           GHOST_MODE_CODES.get(plan.boundary, 0), plan.closed))
    b, m, n, d = arr4.shape
    big_m, big_n = plans[0].output_size, plans[1].output_size
    target = out if type(out) is np.ndarray else out.view(np.ndarray)
    try:
        _kernel.refine_surface_into(np.ascontiguousarray(arr4).reshape(b, m, n * d),
                                    target.reshape(b, big_m, big_n * d), d, *directions,
                                    nthreads, min(budget, 2**63))
    except _kernel.KernelError as err:
        raise _kernel_error(err) from None
