"""Compiled refinement kernels (Rust) for stationary subdivision curves.

Mask convention (arity ``m >= 2``)::

    p^{k+1}_i = sum_j a_{i - m j} p^k_j

where ``a_e = coeffs[e - start]`` for ``e = start .. start + len(coeffs) - 1`` and
zero elsewhere. An output needs only the inputs with non-zero coefficients.

All computation is in float64 and runs with the GIL released. Invalid arguments
raise :class:`KernelError` (a ``ValueError``) or one of its subclasses; arrays of the wrong
dtype or dimensionality raise ``TypeError``. Inputs may have any strides (non-C-contiguous
inputs are copied internally). No input makes the kernel abort the process: table sizes are
checked before they are allocated, and a panic (a bug) is caught at the boundary and raised
as :class:`InternalError`, never as pyo3's ``PanicException`` (a ``BaseException``).

Caps: ``2 <= arity <= MAX_ARITY`` (65 536) and ``len(coeffs) <= MAX_TAPS`` (1 048 576).
A finite input whose result overflows the dtype raises :class:`FloatRangeError`, as does a
coefficient beyond the dtype's range. ``threads`` above the cores are clamped: every call
shares one pool of all cores (``default_threads()``), and ``threads=t`` splits a call's work
into ``t`` parts.
"""

import numpy as np
import numpy.typing as npt

__version__: str
MAX_ARITY: int
MAX_TAPS: int

class KernelError(ValueError):
    """Invalid kernel arguments."""

class BudgetError(KernelError):
    """Work tables or buffers over the caller's budget (``refine_into(budget=...)``), or an
    allocation the machine refused."""

class FloatRangeError(KernelError):
    """A coefficient beyond the dtype's range, or a non-finite result of finite input."""

class BufferBusyError(KernelError):
    """An array another call is writing at this moment (one ``out=`` shared by concurrent
    calls)."""

class InternalError(KernelError):
    """A panic inside the kernel, caught at its boundary (a bug; please report it)."""

def refine_closed(
    points: npt.NDArray[np.float64],
    coeffs: npt.NDArray[np.float64],
    start: int,
    arity: int,
    levels: int,
) -> npt.NDArray[np.float64]:
    """Refine a closed (periodic) polygon ``levels`` times.

    Args:
        points: float64 array of shape ``(n, d)``, ``n >= 1``, ``d >= 1``.
        coeffs: float64 1-D array of finite mask coefficients, non-empty.
        start: exponent of ``coeffs[0]``.
        arity: ``m >= 2``.
        levels: number of refinement steps, ``>= 0``.

    Returns:
        A new float64 array of shape ``(n * m**levels, d)``. One level maps ``n``
        points to ``m n`` points, ``out[i] = sum_j a_{i - m j} P[j mod n]`` for
        ``i = 0 .. m n - 1``; indices wrap modulo ``n`` (several times if the
        support is longer than the polygon). ``levels == 0`` returns a copy.

    Raises:
        ValueError: invalid mask, arity, levels or shape, or the output size overflows.
    """

def refine_open(
    points: npt.NDArray[np.float64],
    coeffs: npt.NDArray[np.float64],
    start: int,
    arity: int,
    plan: npt.NDArray[np.int64],
    ghost_mode: int,
) -> npt.NDArray[np.float64]:
    """Refine an open polygon following an explicit per-level plan.

    Args:
        points: float64 array of shape ``(n, d)``, ``n >= 1``, ``d >= 1``.
        coeffs: float64 1-D array of finite mask coefficients, non-empty.
        start: exponent of ``coeffs[0]``.
        arity: ``m >= 2``.
        plan: int64 array of shape ``(levels, 5)``; row ``k`` is
            ``(ghost_left, ghost_right, in_first, out_first, out_count)``.
            At level ``k`` the current polygon ``Q`` (``n_k`` rows) has global
            indices ``in_first .. in_first + n_k - 1``. It is extended by
            ``ghost_left`` ghost points before and ``ghost_right`` after, giving
            ``E``; then ``out[i] = sum_j a_{i - m j} E[j]`` for the global output
            indices ``i = out_first .. out_first + out_count - 1``. Every ``j``
            whose exponent ``i - m j`` lies in the support must be inside ``E``.
            For ``k >= 1``, ``in_first`` must equal ``out_first`` of row ``k - 1``
            and ``n_k`` is that row's ``out_count``. ``out_count >= 1`` and ghost
            counts ``>= 0``.
        ghost_mode: ``0`` none (ghost counts must be 0); ``1`` point reflection,
            ghost ``first - g = 2 Q[first] - Q[first + g]`` and
            ``last + g = 2 Q[last] - Q[last - g]`` (needs ``g <= n_k - 1``);
            ``2`` linear extrapolation, ``first - g = Q[first] - g (Q[first+1] - Q[first])``
            and ``last + g = Q[last] + g (Q[last] - Q[last-1])`` (needs ``n_k >= 2``).

    Returns:
        A new float64 array ``(out_count of the last row, d)``; with a plan of
        zero rows, a copy of ``points``.

    Raises:
        ValueError: invalid mask, arity, shape, ghost mode, or an inconsistent
            plan (the whole plan is checked before any work is done).
    """

def refine_into(
    points: npt.NDArray[np.float64] | npt.NDArray[np.float32],
    out: npt.NDArray[np.float64] | npt.NDArray[np.float32],
    coeffs: npt.NDArray[np.float64],
    start: int,
    arity: int,
    levels: int,
    plan: npt.NDArray[np.int64],
    ghost_mode: int,
    closed: bool,
    threads: int,
    budget: int | None = None,
) -> None:
    """Fused multi-level refinement of a batch, written into ``out``.

    All levels are computed per cache-sized block of final-level rows; intermediate
    levels live only in per-thread buffers. Same results as ``refine_closed`` /
    ``refine_open`` (up to rounding), computed in the arrays' dtype.

    Args:
        points: C-contiguous array ``(b, n, d)``, float64 or float32.
        out: C-contiguous writeable array ``(b, N, d)`` of the same dtype, not aliasing
            ``points``; ``N = n * m**levels`` (closed) or the plan's last ``out_count``.
        coeffs, start, arity: the mask, as for ``refine_closed``.
        levels: closed only: number of levels (``plan`` is ignored).
        plan, ghost_mode: open only: as for ``refine_open`` (``levels`` is ignored).
        closed: periodic (True) or open (False).
        threads: ``0`` all cores, else the number of threads (clamped to the cores).
        budget: bytes the kernel may allocate for its own tables and buffers (see
            ``workspace_bytes``); ``None``: no limit. Checked before any allocation.

    Raises:
        TypeError: arrays not 3-D, or dtypes not both float64 or both float32.
        KernelError: invalid mask, plan or shapes; non-contiguous, read-only or aliasing
            ``out``. BudgetError over ``budget``; FloatRangeError on overflow (``out`` then
            holds unspecified values); BufferBusyError when another call is writing ``out``.
    """

def refine_levels_into(
    points: npt.NDArray[np.float64] | npt.NDArray[np.float32],
    out: npt.NDArray[np.float64] | npt.NDArray[np.float32],
    table: npt.NDArray[np.float64],
    start: int,
    arity: int,
    plan: npt.NDArray[np.int64],
    ghost_mode: int,
    closed: bool,
    threads: int,
    budget: int | None = None,
) -> None:
    """Fused level-dependent (non-stationary) refinement of a batch, written into ``out``.

    As ``refine_into``, with one mask per level: row ``k`` of ``table`` holds the
    coefficients of level ``k`` (``p^k -> p^{k+1}``); every level's mask starts at
    exponent ``start`` and has ``table.shape[1]`` coefficients. The number of levels is
    ``table.shape[0]`` (at least 1); an open refinement's ``plan`` has one row per level.

    Args:
        points, out: as for ``refine_into``.
        table: float64 array ``(levels, taps)`` of finite coefficients.
        start, arity: the masks' first exponent and their arity ``m >= 2``.
        plan, ghost_mode: open only, as for ``refine_open`` (ignored when closed).
        closed: periodic (True) or open (False).
        threads: ``0`` all cores, else the number of threads.
        budget: bytes the kernel may allocate for its tables and buffers; ``None``: no limit.

    Raises:
        TypeError: arrays not 3-D, or dtypes not both float64 or both float32.
        KernelError: a table that is not ``levels x taps`` with ``levels >= 1``, a plan
            of another number of rows, invalid shapes or ``out``; BudgetError,
            FloatRangeError and BufferBusyError as for ``refine_into``.
    """

Direction = tuple[npt.NDArray[np.float64], int, int, int, npt.NDArray[np.int64], int, bool]

def refine_surface_into(
    points: npt.NDArray[np.float64] | npt.NDArray[np.float32],
    out: npt.NDArray[np.float64] | npt.NDArray[np.float32],
    d: int,
    u: Direction,
    v: Direction,
    threads: int,
    budget: int | None = None,
) -> None:
    """Fused tensor-product refinement of a batch of nets, written into ``out``.

    Both directions and all levels (in stages of at most two levels per direction) are
    computed per cache-sized tile of the output; threads take strips of tiles. Same
    results as ``refine_into`` along u then along v (up to rounding).

    Args:
        points: C-contiguous array ``(b, m, n * d)``: nets of m x n points of d values.
        out: C-contiguous writeable array ``(b, M, N * d)`` of the same dtype.
        d: values per point.
        u, v: each direction as ``(coeffs, start, arity, levels, plan, ghost_mode,
            closed)``, the arguments of ``refine_into``.
        threads, budget: as for ``refine_into``.

    Raises:
        As ``refine_into``.
    """

def workspace_bytes(
    n: int,
    d: int,
    b: int,
    coeffs: npt.NDArray[np.float64],
    start: int,
    arity: int,
    levels: int,
    plan: npt.NDArray[np.int64],
    ghost_mode: int,
    closed: bool,
    threads: int,
    itemsize: int,
) -> int | None:
    """Bytes ``refine_into`` allocates besides ``points`` and ``out`` for ``b`` curves of
    ``n x d`` (``itemsize`` 8 or 4): coefficient tables, per-thread level buffers and, for
    data wide enough that the buffers would pass 32 MiB a thread, column-chunk copies.
    An upper bound; ``None`` if it overflows. Arguments as for ``refine_into``."""

def apply_stencils(
    indptr: npt.NDArray[np.int64],
    indices: npt.NDArray[np.int64],
    weights: npt.NDArray[np.float64],
    points: npt.NDArray[np.float64] | npt.NDArray[np.float32],
    out: npt.NDArray[np.float64] | npt.NDArray[np.float32],
    threads: int,
) -> None:
    """Apply a CSR table (``out[c, i] = sum_k weights[k] * points[c, indices[k]]`` for
    ``k`` in ``indptr[i] .. indptr[i+1]``) to a ``(b, n, d)`` batch into ``(b, N, d)``.

    The table is validated (monotone ``indptr`` from 0 to ``len(indices)``, indices in
    ``0 .. n-1``, finite weights) before any work.
    """

def default_threads() -> int:
    """Threads of the one shared pool (all cores, or ``RAYON_NUM_THREADS``): the most any
    call uses."""

def format_table(
    values: npt.NDArray[np.float64],
    sep: str,
    row_start: str,
    row_end: str,
    precision: int | None = None,
) -> bytes:
    """Text of a ``(rows, cols)`` float64 table (``src/format.rs``): per row ``row_start``,
    the values joined by ``sep``, then ``row_end``. Each value as Python's ``repr``
    (``precision=None``, shortest round-trip, Ryu digits) or as ``"%.{precision}g"``
    (``1 <= precision <= 17``). Raises ``ValueError`` for NaN/inf or a bad precision.
    """

def periodic_solve(
    points: npt.NDArray[np.float64],
    causal: npt.NDArray[np.float64],
    anti: npt.NDArray[np.float64],
    gain: float,
    shift: int,
    warm: tuple[int, int],
    offsets: list[int],
    weights: list[float],
    threads: int,
) -> tuple[npt.NDArray[np.float64], float, float]:
    """Solve the closed interpolation system ``sum_o w_o P[(j + o) mod n] = Q[j]``
    (``src/fit.rs``) from its factored inverse ``gain E^-shift C(E^-1)^-1 A(E)^-1``.

    ``causal`` and ``anti`` are ``(k, 2)`` arrays of sections ``(b1, b2)``, run as
    ``y_j = x_j + b1 y_{j-1} + b2 y_{j-2}`` (anti-causal: ``j+1``, ``j+2``) over the rows of
    ``points`` (``(n, d)``), in blocks on ``threads`` threads, each block starting from a zero
    state ``warm = (causal, anti)`` samples early (cyclically). Returns ``(P, sum |W P - Q|^2,
    sum |Q|^2)``, the residual of ``(offsets, weights)`` recomputed from ``P``.
    """

def lsq_normal(
    parameters: npt.NDArray[np.float64],
    data: npt.NDArray[np.float64],
    values: npt.NDArray[np.float64],
    slopes: npt.NDArray[np.float64],
    layout: tuple[float, float, float, int, int],
) -> tuple[int, npt.NDArray[np.float64], npt.NDArray[np.float64], tuple[int, int] | None]:
    """Banded ``A^T A`` and ``A^T q`` of a least-squares fit (``src/fit.rs``), with the
    design matrix ``A`` of ``subdiv.fit.basis.design_matrix`` evaluated on the fly.

    ``values``/``slopes`` sample the limit basis (``slopes`` empty: linear interpolation),
    ``layout = (start, step, support_lo, width, per_unit)``. Returns ``(cmin, band, rhs,
    used)``: ``band[c, k] = (A^T A)[cmin + c, cmin + c + k]`` and ``rhs[c] = (A^T q)[cmin + c]``
    over the extended (unfolded) columns, and the first and last column with a non-zero
    weight (None if none).
    """

def lsq_residual(
    parameters: npt.NDArray[np.float64],
    data: npt.NDArray[np.float64],
    values: npt.NDArray[np.float64],
    slopes: npt.NDArray[np.float64],
    layout: tuple[float, float, float, int, int],
    control: npt.NDArray[np.float64],
    cmin: int,
) -> tuple[float, float]:
    """``(sum_i |A_i C - q_i|^2, max_i |A_i C - q_i|)`` for control points ``C`` on the
    extended columns ``cmin ..`` of :func:`lsq_normal` (``src/fit.rs``)."""

def _panic_for_tests(inside_pool: bool) -> None:
    """Panic on purpose (on the calling thread or in a pool thread), to test that the
    boundary turns it into :class:`InternalError`."""
