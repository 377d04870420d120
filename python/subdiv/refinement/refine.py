"""Refinement of control polygons: the public ``refine`` function.

Examples
--------
>>> import numpy as np
>>> import subdiv
>>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
>>> subdiv.refine("chaikin", square, levels=2).shape
(16, 2)

The compiled kernel does all levels in one pass over cache-sized blocks of the output
(see ``src/fused.rs``); ``out=`` writes into a caller's buffer, ``threads=`` chooses how many
threads share the work, ``dtype=np.float32`` computes in single precision:

>>> buf = np.empty((16, 2))
>>> subdiv.refine("chaikin", square, levels=2, out=buf, threads=1) is buf
True
"""

from __future__ import annotations

import os
import warnings
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

# The memory budget lives in the core (one module owns every budget); its names stay
# importable from here, where they were first defined.
from subdiv.core.budget import (  # noqa: F401
    CGROUP_LIMIT_FILES,
    DEFAULT_MEMORY_LIMIT,
    SMALL_ALLOCATION,
    _meminfo_bytes,
    _physical_memory_bytes,
    _status_bytes,
    check_allocation,
    check_memory_limit,
    machine_memory_bytes,
)
from subdiv.core.errors import (
    FloatOverflowError,
    InvalidArgumentError,
    InvalidPointsError,
    KernelError,
    MaskError,
    MemoryBudgetError,
    OutputBufferError,
    SchemeError,
    SubdivError,
    SubdivWarning,
)
from subdiv.core.mask_protocol import NumericMask
from subdiv.core.rational_mask import RationalMask
from subdiv.refinement import levels as levels_module
from subdiv.refinement import numpy_backend
from subdiv.refinement.plan import GHOST_MODE_CODES, RefinementPlan, make_plan

if TYPE_CHECKING:
    from subdiv.core.mask import Mask
    from subdiv.core.scheme import Scheme


def _as_mask(scheme: Scheme | NumericMask | str) -> NumericMask:
    """The bound mask to refine with. The command line's sympy-free RationalMask is taken
    as it is; everything else goes through :func:`subdiv.core.convert.as_mask` (imported
    here, so that a small ``subdiv refine`` never imports sympy)."""
    if isinstance(scheme, RationalMask):
        return scheme
    from subdiv.core.convert import as_mask

    return as_mask(scheme)

__all__ = [
    "DEFAULT_MEMORY_LIMIT",
    "MAX_ARITY",
    "MAX_START",
    "MAX_TAPS",
    "InvalidArgumentError",
    "OutputBufferError",
    "convergence_warning",
    "estimate_bytes",
    "refine",
    "rust_available",
    "validate_points",
]

Backend = Literal["auto", "numpy", "rust"]

try:  # the compiled kernel is optional at import time; numpy is always there
    from subdiv import _kernel  # type: ignore[attr-defined]
except ImportError:  # pragma: no cover - exercised only without the built extension
    _kernel = None


DTYPES = (np.dtype(np.float64), np.dtype(np.float32))

MAX_ARITY = 2**16
"""Largest arity :func:`refine` accepts (the compiled kernel's cap, ``_kernel.MAX_ARITY``)."""
MAX_TAPS = 2**20
"""Most coefficients (the span ``stop - start + 1``) of a mask :func:`refine` accepts."""
MAX_START = 2**40
"""Largest ``|start|`` of a mask :func:`refine` accepts: indices stay inside 64 bits."""


def check_kernel_caps(mask: Mask) -> None:
    """Refuse a mask beyond the refinement caps (:data:`MAX_ARITY`, :data:`MAX_TAPS`,
    :data:`MAX_START`) with a :class:`~subdiv.core.errors.MaskError`.

    A :class:`~subdiv.core.mask.Mask` already keeps its arity and start within
    ``MAX_MASK_ARITY`` and ``MAX_MASK_START``; this is the refinement's own guard, in the
    kernel's terms (the kernel checks the same caps again).

    Examples
    --------
    >>> from subdiv.core.mask import Mask
    >>> check_kernel_caps(Mask([1, 1], arity=3)) is None
    True
    """
    arity, start, span = mask.arity, mask.start, len(mask)
    if arity <= MAX_ARITY and span <= MAX_TAPS and -MAX_START <= start <= MAX_START - span:
        return  # the common case, in one comparison chain (this runs on every refine call)
    if arity > MAX_ARITY:
        raise MaskError(
            f"arity {mask.arity} is over the refinement limit of {MAX_ARITY} (the kernel "
            "keeps a table per residue class); use an arity of at most 65536")
    if len(mask) > MAX_TAPS:
        raise MaskError(
            f"the mask spans {len(mask):,} coefficients, over the refinement limit of "
            f"{MAX_TAPS:,}")
    if abs(mask.start) > MAX_START or abs(mask.stop) > MAX_START:
        raise MaskError(
            f"the mask's exponents {mask.start}..{mask.stop} are beyond +-2^40, the "
            "refinement limit (indices must fit in 64 bits); shift the mask towards 0")


def _kernel_error(err: Exception) -> SubdivError:
    """The SubdivError for a refusal of the compiled kernel (the kernel's own exception
    classes, all ``ValueError``, say which kind it is)."""
    message = str(err)
    if isinstance(err, _kernel.FloatRangeError):
        return FloatOverflowError(message)
    if isinstance(err, _kernel.BudgetError):
        return MemoryBudgetError(message)
    if isinstance(err, _kernel.BufferBusyError):
        return OutputBufferError(message)
    return KernelError(message)


def rust_available() -> bool:
    """True when the compiled kernel ``subdiv._kernel`` is importable.

    Examples
    --------
    >>> isinstance(rust_available(), bool)
    True
    """
    return _kernel is not None


def validate_points(points: Any, dtype: Any = np.float64) -> np.ndarray:
    """Convert to an array of shape (n, d) or (b, n, d) with finite entries.

    Parameters
    ----------
    points : array_like
        Control points, or a batch of equally long control polygons.
    dtype : float64 or float32
        The floating-point type of the result.

    Raises
    ------
    InvalidPointsError
        Describing what is wrong (shape, dtype, NaN or inf, ragged batch) and what is
        allowed.

    Examples
    --------
    >>> validate_points([[0, 1], [2, 3]]).dtype
    dtype('float64')
    >>> validate_points([[[0.0, 1.0]], [[2.0, 3.0], [4.0, 5.0]]])
    Traceback (most recent call last):
    ...
    subdiv.core.errors.InvalidPointsError: ragged batch: the curves have different shapes ...
    """
    _reject_ragged(points)
    raw = points if isinstance(points, np.ndarray) else None
    if raw is None:
        try:
            raw = np.asarray(points)
        except (ValueError, TypeError):
            raw = None
    if raw is not None and (np.iscomplexobj(raw) or raw.dtype.kind in "bmMUS"):  # bool,
        # datetime/timedelta and text would otherwise be converted to floats silently
        raise InvalidPointsError(
            f"points must be real numbers (a numeric array), got an array of dtype {raw.dtype}")
    try:
        arr = np.asarray(points, dtype=dtype)
    except (ValueError, TypeError) as err:
        raise InvalidPointsError(
            f"points must be a numeric array of shape (n, d) or (b, n, d): {err}"
        ) from None
    if arr.ndim not in (2, 3):
        hint = " (for scalar data use points[:, None])" if arr.ndim == 1 else ""
        raise InvalidPointsError(
            f"points must have shape (n, d) or (b, n, d); got shape {arr.shape}{hint}"
        )
    if arr.shape[-1] < 1 or arr.shape[-2] < 1 or (arr.ndim == 3 and arr.shape[0] < 1):
        raise InvalidPointsError(f"points array is empty (shape {arr.shape})")
    # A finite sum proves every entry finite (NaN and inf propagate); only an overflowing
    # sum needs the entry-by-entry check.
    with np.errstate(over="ignore", invalid="ignore"):
        total = arr.sum()
    if not np.isfinite(total) and not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise InvalidPointsError(
            f"points contain NaN or infinite values (first at index {tuple(bad.tolist())})"
        )
    return arr


def _curve_shape(curve: Any) -> tuple[int, ...] | None:
    try:
        arr = np.asarray(curve, dtype=np.float64)
    except (ValueError, TypeError):
        return None
    return arr.shape if arr.ndim == 2 else None


def _reject_ragged(points: Any) -> None:
    """A list of (n_i, d_i) curves whose shapes differ is a ragged batch: say so."""
    if not isinstance(points, list | tuple) or len(points) < 2:
        return
    if _curve_shape(points[0]) is None:  # rows of one curve, not a list of curves
        return
    shapes = [_curve_shape(c) for c in points]
    if any(sh is None for sh in shapes) or len(set(shapes)) == 1:
        return
    first = next(k for k, sh in enumerate(shapes) if sh != shapes[0])
    raise InvalidPointsError(
        f"ragged batch: the curves have different shapes (curve 0 is {shapes[0]}, curve "
        f"{first} is {shapes[first]}); a batch needs curves of equal n and d (refine them "
        "one at a time, or resample them to a common length)"
    )


def estimate_bytes(plan: RefinementPlan, columns: int, itemsize: int = 8,
                   fused: bool = False) -> int:
    """Peak bytes a refinement allocates.

    The reference backend holds the last two levels at once; the fused kernel (``fused``)
    the output, plus its workspace (tables and per-thread buffers, which the kernel itself
    checks against what is left of the budget).

    Examples
    --------
    >>> from subdiv.core.catalog import scheme
    >>> plan = make_plan(scheme("chaikin").mask, 4, 2)
    >>> estimate_bytes(plan, 2), estimate_bytes(plan, 2, fused=True)
    (384, 256)
    """
    if not isinstance(plan, RefinementPlan):
        raise InvalidArgumentError(f"plan must be a RefinementPlan, got {type(plan).__name__}")
    for name, value in (("columns", columns), ("itemsize", itemsize)):
        if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
            raise InvalidArgumentError(f"{name} must be a positive integer, got {value!r}")
    last = plan.sizes[-1]
    if fused:
        return itemsize * columns * last
    previous = plan.sizes[-2] if len(plan.sizes) > 1 else 0
    return itemsize * columns * (last + previous)


def extra_bytes(plan: RefinementPlan, return_parameters: bool) -> int:
    """Bytes a refinement allocates besides the levels: the parameters of the output points
    (``return_parameters``, 8 N bytes, computed in place).

    Examples
    --------
    >>> from subdiv.core.catalog import scheme
    >>> plan = make_plan(scheme("chaikin").mask, 4, 2)
    >>> extra_bytes(plan, True)
    128
    """
    return 8 * plan.sizes[-1] if return_parameters else 0


def _label(scheme: Any) -> str | None:
    """The name a convergence warning gives: a Scheme's label (the command line's
    RationalMask carries its catalogue label), short mask text as given, else None."""
    label = getattr(scheme, "label", None)
    if isinstance(label, str):
        return label
    if isinstance(scheme, str) and len(scheme) <= 60:
        return " ".join(scheme.split())
    return None


def _convergence_warning(mask: NumericMask, label: str | None = None) -> str | None:
    from subdiv.core.convergence import check_mask, convergence_note

    return convergence_note(check_mask(mask), label)  # the verdict is cached per mask


def convergence_warning(scheme: Scheme | Mask | str) -> str | None:
    """Why refining with this bound scheme does not converge, or that its convergence is
    not certified, or None when it is certified convergent (the checks and their budget:
    :mod:`subdiv.core.convergence`). Cached per mask; :func:`refine` issues it as a
    :class:`SubdivWarning`.

    Examples
    --------
    >>> convergence_warning("[1, 4, 6, 4, 1]")
    '[1, 4, 6, 4, 1] does not converge: it is not normalised: its 2 sub-mask sums are all \
8, not 1 (divide the mask by 8)'
    >>> convergence_warning("chaikin") is None
    True
    """
    return _convergence_warning(_as_mask(scheme), _label(scheme))


def _check_budget(plan: RefinementPlan, columns: int, limit: int | None, itemsize: int = 8,
                  fused: bool = False, extra: int = 0) -> int:
    """Refuse a refinement over the budget or over what the machine can hold; return the
    bytes left for the kernel's tables."""
    need = estimate_bytes(plan, columns, itemsize, fused) + extra
    return check_allocation(
        need, limit, f"{len(plan.sizes) - 1} level(s) would produce {plan.sizes[-1]:,} points x "
        f"{columns} coordinates", detail=" with what the call allocates besides")


def refine(
    scheme: Scheme | Mask | str,
    points: Any,
    levels: int = 1,
    closed: bool = True,
    boundary: str = "reflect",
    *,
    backend: Backend = "auto",
    return_parameters: bool = False,
    memory_limit: int | None = None,
    out: np.ndarray | None = None,
    threads: int | None = None,
    dtype: Any = None,
) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """Refine a control polygon (or a batch of them) ``levels`` times.

    Parameters
    ----------
    scheme : Scheme, Mask or str
        A scheme with all parameters bound, or a catalogue name.
    points : array_like, shape (n, d) or (b, n, d)
        Control points, any dimension d >= 1; a batch refines b polygons at once.
    levels : int
        Number of refinement steps k >= 0.
    closed : bool
        Periodic polygon (``True``) or open polygon.
    boundary : {"reflect", "linear", "interior"}
        Open polygons only; see :mod:`subdiv.plan`.
    backend : {"auto", "numpy", "rust"}
        ``"auto"`` uses the compiled kernel when it is built, else numpy.
    return_parameters : bool
        Also return the parameter value of each output point (see :mod:`subdiv.plan`).
    memory_limit : int, optional
        Byte budget for what the call allocates, checked before any allocation (default
        :data:`DEFAULT_MEMORY_LIMIT`): the output (unless ``out`` is given), the compiled
        kernel's tables and per-thread buffers (``_kernel.workspace_bytes``) and the
        parameters (``return_parameters``, :func:`extra_bytes`); the numpy backend holds the
        last two levels.
    out : ndarray, optional
        A C-contiguous, writeable array of the result's shape and dtype to write into; it
        is returned. Must not share memory with ``points``.
    threads : int, optional
        Threads that share the output (default: all cores). More than the cores are clamped
        to the cores with a :class:`~subdiv.core.errors.SubdivWarning`; every call shares one
        pool. Ignored by the numpy backend.
    dtype : float64 or float32, optional
        Floating-point type of the computation and the result (default float64; with
        ``out`` given, ``out.dtype`` must equal it).

    Returns
    -------
    ndarray, shape (N, d) or (b, N, d)
        The refined points; with ``return_parameters`` also an array of N parameters.

    Raises
    ------
    InvalidPointsError
        Bad points (shape, NaN, ragged batch); :class:`~subdiv.core.errors.BoundaryError` for a
        polygon too short for the scheme and mode.
    OutputBufferError
        ``out`` of the wrong type, shape, dtype, layout, read-only or overlapping ``points``.
    InvalidArgumentError
        ``threads < 1`` or an unsupported ``dtype``.
    MemoryBudgetError
        What the call allocates would exceed ``memory_limit``.
    MaskError
        A mask beyond the refinement caps (:data:`MAX_ARITY`, :data:`MAX_TAPS`,
        :data:`MAX_START`).
    FloatOverflowError
        A coefficient beyond the dtype's range, or finite points whose refinement overflows
        the dtype (never returned as inf or NaN; ``out`` then holds unspecified values).

    Warns
    -----
    SubdivWarning
        The scheme is certified not to converge (the sum rules fail, or its difference
        scheme is not contractive), or its convergence is not certified within the cheap
        check's budget (:func:`convergence_warning`, :mod:`subdiv.core.convergence`): the
        points are refined as asked, but they may have no limit.

    All checks happen before any work is done, except the overflow check, which happens
    after it (only where a bound on the mask's growth cannot exclude overflow).

    Examples
    --------
    >>> import numpy as np
    >>> import subdiv
    >>> four = subdiv.scheme("four-point", w="1/16")
    >>> line = np.array([[0.0], [1.0], [2.0], [3.0]])
    >>> subdiv.refine(four, line, closed=False).ravel().tolist()
    [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0]
    >>> subdiv.refine(four, line, closed=False, dtype=np.float32).dtype
    dtype('float32')
    """
    if backend not in ("auto", "numpy", "rust"):
        raise SchemeError(f"unknown backend {backend!r}; choose auto, numpy or rust")
    kind = _check_dtype(dtype, out)
    nthreads = _check_threads(threads)
    if not isinstance(closed, bool | np.bool_):
        raise InvalidArgumentError(f"closed must be True or False, got {closed!r}")
    check_memory_limit(memory_limit)
    level_scheme = levels_module.as_level_scheme(scheme)
    if level_scheme is not None:  # non-stationary: a mask per level (refinement/levels.py)
        import sys

        use_rust = backend == "rust" or (backend == "auto" and _kernel is not None)
        if use_rust and _kernel is None:
            raise SchemeError("the Rust kernel is not built; install subdiv with maturin")
        return levels_module.refine_levels(
            level_scheme, validate_points(points, kind), levels, closed, boundary,
            use_rust=use_rust, kernel=_kernel, kind=kind, out=out, threads=nthreads,
            memory_limit=memory_limit, return_parameters=return_parameters,
            checks=sys.modules[__name__])
    mask = _as_mask(scheme)
    check_kernel_caps(mask)
    arr = validate_points(points, kind)
    batched = arr.ndim == 3
    n = arr.shape[-2]
    plan = make_plan(mask, n, levels, closed=closed, boundary=boundary)
    b = arr.shape[0] if batched else 1
    d = arr.shape[-1]
    shape = (b, plan.output_size, d) if batched else (plan.output_size, d)
    if out is not None:
        _check_out(out, shape, kind, arr)
    mask.to_numpy()  # refuses coefficients beyond the float range (cached by the mask)
    note = _convergence_warning(mask, _label(scheme))  # after every check: a refusal only errors
    if note:
        warnings.warn(note, SubdivWarning, stacklevel=2)
    use_rust = backend == "rust" or (backend == "auto" and _kernel is not None)
    if use_rust and _kernel is None:
        raise SchemeError("the Rust kernel is not built; install subdiv with maturin")
    extra = extra_bytes(plan, return_parameters)
    if use_rust:
        fresh = out is None
        if fresh or extra:
            left = _check_budget(plan, b * d if fresh else 0, memory_limit, kind.itemsize,
                                 fused=True, extra=extra)
        else:  # into the caller's buffer: only the kernel's workspace, checked by the kernel
            left = check_allocation(0, memory_limit, "the kernel's workspace")
        if fresh:
            out = _allocate(shape, kind)
        # A subclass (np.matrix, a memmap) is written through a plain view of its memory.
        target = out if type(out) is np.ndarray else out.view(np.ndarray)
        _fused(mask, arr.reshape(b, n, d), target.reshape(b, plan.output_size, d), plan,
               nthreads, left)
    else:
        # The levels, plus the result's copy into the output dtype or layout.
        _check_budget(plan, b * d, memory_limit,
                      extra=extra + kind.itemsize * b * d * plan.output_size)
        flat = np.ascontiguousarray(
            arr.transpose(1, 0, 2).reshape(n, -1) if batched else arr, dtype=np.float64
        )
        if kind.itemsize == 4 and np.abs(mask.to_numpy()).max() > np.finfo(np.float32).max:
            raise FloatOverflowError(
                "a mask coefficient is beyond the float32 range; compute in float64")
        try:
            with np.errstate(over="ignore", invalid="ignore"):  # overflow is refused below
                result = run(mask, flat, plan, "numpy")
        except MemoryError:  # the estimate fitted, the machine still refused a level
            raise MemoryBudgetError(
                f"the numpy backend could not allocate a level of {plan.sizes[-1]:,} points; "
                "the machine refused the memory: use fewer levels") from None
        if batched:
            result = result.reshape(result.shape[0], b, d).transpose(1, 0, 2)
        _check_finite_result(result, kind)
        if out is None:
            out = np.ascontiguousarray(result, dtype=kind)
        else:
            out[...] = result
    if return_parameters:
        return out, plan.parameters()
    return out


def _allocate(shape: tuple[int, ...], kind: np.dtype) -> np.ndarray:
    try:
        return np.empty(shape, dtype=kind)
    except MemoryError:
        raise MemoryBudgetError(
            f"cannot allocate the result of shape {shape} ({kind}); the machine refused the "
            "memory: use fewer levels or a smaller memory_limit") from None


def _check_finite_result(result: np.ndarray, kind: np.dtype) -> None:
    """Refuse a non-finite result of finite input (overflow), in the output dtype."""
    with np.errstate(over="ignore", invalid="ignore"):
        total = np.sum(result, dtype=kind)
        finite = np.isfinite(total) or np.all(np.isfinite(result.astype(kind, copy=False)))
    if not finite:
        raise FloatOverflowError(
            f"the refined values overflow {kind}: the input is finite but the result is not; "
            "scale the points or the mask down" + (", or compute in float64"
                                                   if kind.itemsize == 4 else ""))


def _check_dtype(dtype: Any, out: Any) -> np.dtype:
    if dtype is None:
        return np.dtype(np.float64)
    try:
        kind = np.dtype(dtype)
    except TypeError:
        kind = None
    if kind is None or kind not in DTYPES:
        raise InvalidArgumentError(f"dtype must be float64 or float32, got {dtype!r}")
    return kind


_CORES: list[int] = []


def available_threads() -> int:
    """Threads of the kernel's one shared pool (the cores; ``RAYON_NUM_THREADS`` sets it):
    the most any call uses.

    Examples
    --------
    >>> available_threads() >= 1
    True
    """
    if not _CORES:
        _CORES.append(_kernel.default_threads() if _kernel is not None else
                      len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity")
                      else os.cpu_count() or 1)
    return _CORES[0]


def _check_threads(threads: Any) -> int:
    """0 for the default pool (all cores), else the validated thread count, clamped to
    :func:`available_threads` with a :class:`~subdiv.core.errors.SubdivWarning`."""
    if threads is None:
        return 0
    if isinstance(threads, bool) or not isinstance(threads, int | np.integer):
        raise InvalidArgumentError(f"threads must be a positive integer, got {threads!r}")
    if threads < 1:
        raise InvalidArgumentError(f"threads must be >= 1, got {threads}")
    if threads > 1 and threads > (cores := available_threads()):
        warnings.warn(f"threads={threads} is more than the {cores} available; using {cores}",
                      SubdivWarning, stacklevel=3)
        return cores
    return int(threads)


def _check_out(out: Any, shape: tuple[int, ...], kind: np.dtype, points: np.ndarray) -> None:
    if not isinstance(out, np.ndarray):
        raise OutputBufferError(f"out must be a numpy array, got {type(out).__name__}")
    if out.shape != shape:
        raise OutputBufferError(f"out has shape {out.shape}, the result has shape {shape}")
    if out.dtype != kind:
        raise OutputBufferError(
            f"out has dtype {out.dtype}, the result has dtype {kind} (pass dtype= to match)"
        )
    if not out.flags.c_contiguous:
        raise OutputBufferError("out must be C-contiguous (use np.empty(shape) or .copy())")
    if not out.flags.writeable:
        raise OutputBufferError("out is read-only")
    if np.may_share_memory(out, points):
        raise OutputBufferError("out shares memory with points; pass a separate buffer")


def _plan_rows(plan: RefinementPlan) -> np.ndarray:
    try:
        return plan.as_array()
    except OverflowError:
        raise MaskError(
            "the refinement's indices do not fit in 64 bits (the mask's exponents are far from "
            "0 for this many levels); shift the mask towards 0 or use fewer levels") from None


def _fused(mask: Mask, points3: np.ndarray, out3: np.ndarray, plan: RefinementPlan,
           threads: int, budget: int | None = None) -> None:
    """Run the fused kernel on a (b, n, d) batch into the (b, N, d) view ``out3``; the
    kernel refuses tables and buffers over ``budget`` bytes (before allocating them)."""
    ghost_mode = GHOST_MODE_CODES.get(plan.boundary, 0)
    levels = len(plan.sizes) - 1
    points3 = np.ascontiguousarray(points3)
    if budget is not None:
        budget = min(budget, 2**63)  # the kernel takes a u64; beyond it, no limit
    try:
        _kernel.refine_into(points3, out3, mask.to_numpy(), mask.start, mask.arity, levels,
                            _plan_rows(plan), ghost_mode, plan.closed, threads, budget)
    except _kernel.KernelError as err:
        raise _kernel_error(err) from None


def run(mask: Mask, flat: np.ndarray, plan: RefinementPlan, backend: Backend) -> np.ndarray:
    """Execute a plan on a 2-D float64 array with the chosen backend."""
    if backend not in ("auto", "numpy", "rust"):
        raise SchemeError(f"unknown backend {backend!r}; choose auto, numpy or rust")
    coeffs = mask.to_numpy()
    ghost_mode = GHOST_MODE_CODES.get(plan.boundary, 0)
    use_rust = backend == "rust" or (backend == "auto" and _kernel is not None)
    if use_rust:
        if _kernel is None:
            raise SchemeError("the Rust kernel is not built; install subdiv with maturin")
        levels = len(plan.sizes) - 1
        try:
            if plan.closed:
                return _kernel.refine_closed(flat, coeffs, mask.start, mask.arity, levels)
            return _kernel.refine_open(flat, coeffs, mask.start, mask.arity, _plan_rows(plan),
                                       ghost_mode)
        except _kernel.KernelError as err:
            raise _kernel_error(err) from None
    if not np.all(np.isfinite(coeffs)):
        raise FloatOverflowError(
            "a mask coefficient is beyond the float64 range; scale the mask down")
    return numpy_backend.run_plan(flat, coeffs, mask.start, plan, ghost_mode)
