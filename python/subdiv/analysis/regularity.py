r"""Critical Hoelder exponent of subdivision limits, from a joint spectral radius.

Derivation (any arity m)
------------------------
One step is ``p^{k+1}_i = sum_j a_{i-mj} p^k_j``, i.e. ``P^{k+1}(z) = a(z) P^k(z^m)`` for
generating functions, and ``sigma(z) = 1 + z + ... + z^{m-1}``. Let N be the multiplicity
of ``sigma`` in ``a`` (the number of sum rules; N >= 1 and ``a(1) = m`` for convergence).
The plain N-th differences ``q^k = Delta^N p^k``, with generating function
``(z^{-1} - 1)^N P^k(z)``, satisfy, because
``(z^{-1} - 1) / (z^{-m} - 1) = z^{m-1} / sigma(z)``,

    q^{k+1}(z) = b(z) q^k(z^m),   b(z) = z^{N(m-1)} a(z) / sigma(z)^N .

So ``b = a^{(N)} / m^N`` is the N-th divided-difference scheme of :mod:`.symbols` scaled by
``m^{-N}``, and ``q^k = S_b^k q^0``. Near a point ``x = sum_i e_i m^{-i}`` a window of K
consecutive entries of ``q^k`` is mapped to the next level by one of the m **transition
matrices**

    (T_e)_{r, j} = b_{e + m r - j},   r, j = 0 .. K-1,   K = max(1, ceil(s / (m-1))),

where ``b`` is shifted to start at exponent 0 and s is its last exponent. Every vector of
R^K occurs as a window of N-th differences of some data (the relevant subspace is all of
R^K), the column sums of a product of length L are the residue-class sums of
``b^{[L]}``, and therefore ``rho(T_0, ..., T_{m-1}) = lim ||S_b^L||_inf^{1/L}``. The
differences then decay like ``||Delta^N p^k|| ~ rho^k``, while a limit function with
Hoelder exponent ``alpha < N`` has ``||Delta^N f(./m^k)|| ~ m^{-alpha k}``; hence

    alpha = -log_m rho(T_0, ..., T_{m-1})  =  N - log_m rho(transition matrices of a^{(N)}).

Equivalently, with n < alpha, ``alpha = n - log_m rho((1/m) S_{n+1})`` restricted as
above, which is why ``rho((1/m) S_{n+1}) < 1`` (and a fortiori the norm criterion) means
C^n. Checks: the degree-d B-spline has ``b = m^{-d}`` and alpha = d; Chaikin 2, the
Dubuc four-point scheme 2 (``b = (-1 + 4z - z^2)/16``, ``rho = 1/4``), Daubechies'
four-tap mask ``2 - log_2(1 + sqrt(3))``.

alpha is the critical exponent: the limit is ``C^k`` for every ``k < alpha`` (it is in
``C^{alpha - eps}`` for all eps > 0); at ``alpha = k`` exactly it need not be ``C^k``
(B-splines of degree d are not ``C^d``). ``alpha <= 0`` means no continuous limit.

Limits. This measures the decay of the control-point differences, which equals the
regularity of the basic limit function when its integer shifts are stable (e.g. B-splines,
interpolatory schemes, every scheme in the catalogue we checked); for a scheme with
unstable shifts (a(z) with a pair of roots ``w, -w`` ... ``w^m``-symmetric, such as
``a(z) = (1 + z^2) ...`` in the binary case) it is a lower bound of the function's
exponent. Bounds come from :func:`.jsr.joint_spectral_radius` in floating point.

Examples
--------
>>> from subdiv.core.catalog import scheme
>>> r = hoelder_regularity(scheme("four-point", w="1/16"))
>>> round(r.alpha, 9), r.exact
(2.0, True)
"""

from __future__ import annotations

import dataclasses
import functools
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
import sympy

from subdiv.analysis.errors import AnalysisError
from subdiv.analysis.jsr import JSRBudget, JSRResult, check_budget, joint_spectral_radius
from subdiv.analysis.sweep import SweepStore, run_chunks
from subdiv.core._checks import (
    check_bool,
    check_int,
    check_names,
    check_path,
    check_real,
    check_text,
)
from subdiv.core.convert import as_mask, label_of
from subdiv.core.display import Display, Table
from subdiv.core.errors import ParameterError
from subdiv.core.mask import Mask, exact_value
from subdiv.core.parse import to_text
from subdiv.core.scheme import Scheme

__all__ = [
    "BRACKET_TOL",
    "Regularity",
    "RegularityGrid",
    "RegularityRanges",
    "RegularitySweep",
    "SmoothInterval",
    "SweepRun",
    "difference_factor",
    "exact_grid",
    "hoelder_regularity",
    "load_results",
    "regularity_grid",
    "regularity_ranges",
    "regularity_sweep",
    "transition_matrices",
]

BRACKET_TOL = 1e-6
"""Width to which the ends of the true C^k intervals are bracketed."""
DEFAULT_SWEEP_BUDGET = JSRBudget(max_length=12, max_time=3.0, max_vertices=120,
                                 candidates=2)
"""Budget per point of a parameter sweep (a single analysis uses :class:`JSRBudget()`)."""
NO_LIMIT = "no continuous limit"


SNAP_TOL = 1e-11
"""Relative remainder up to which a float mask is taken to satisfy the sum rules."""
ROUNDOFF_TOL = 64 * float(np.finfo(float).eps)
"""Relative remainder per coefficient that floating-point division itself leaves."""


@dataclass(frozen=True)
class _FloatFactor:
    """How the float division went: ``rounded`` is the largest remainder beyond round-off
    that was set to 0 (only for the sum rules themselves), ``near`` the remainder of the
    first division refused although it was within :data:`SNAP_TOL`."""

    count: int
    quotient: np.ndarray
    rounded: float = 0.0
    near: float | None = None


def _float_factor(coeffs: np.ndarray, m: int) -> _FloatFactor:
    """Divide a float mask by sigma while the remainder is round-off.

    A remainder beyond round-off but within :data:`SNAP_TOL` is accepted only for the first
    division (the sum rules, without which nothing can be analysed) and reported as a
    rounding; for a further factor it is refused, so a mask a hair away from a special
    value with more sum rules is analysed as the float mask it is (its alpha differs from
    the special value's by far more than the hair).
    """
    count = 0
    scale = max(1.0, float(np.max(np.abs(coeffs))))
    cur = coeffs.astype(float)
    rounded, near = 0.0, None
    while len(cur) >= m:
        rem = cur.copy()
        n = len(rem)
        quo = np.zeros(n - m + 1)
        for i in range(n - m, -1, -1):
            quo[i] = rem[i + m - 1]
            rem[i:i + m] -= quo[i]
        size = float(np.max(np.abs(rem[: m - 1]))) / (scale * n)
        if size > SNAP_TOL:
            break
        if size > ROUNDOFF_TOL:
            if count > 0:
                near = size
                break
            rounded = size
        cur, count = quo, count + 1
    return _FloatFactor(count, cur, rounded, near)


def _float_division(coeffs: np.ndarray, m: int) -> tuple[int, np.ndarray]:
    """Multiplicity of sigma and the quotient for a float mask (see :func:`_float_factor`)."""
    found = _float_factor(coeffs, m)
    return found.count, found.quotient


def difference_factor(mask: Scheme | Mask | str) -> tuple[int, np.ndarray, Mask | None]:
    """``(N, b, exact_b)``: multiplicity N of sigma in a(z) and ``b = a / sigma^N``.

    ``b`` is returned as floats starting at exponent 0 (the shift does not matter for the
    joint spectral radius); ``exact_b`` is the exact quotient when the mask is exact.

    Examples
    --------
    >>> n, b, exact = difference_factor(Mask.from_text("[-1, 0, 9, 16, 9, 0, -1]/16"))
    >>> n, exact.coefficients
    (4, (-1/16, 1/4, -1/16))
    """
    mask = as_mask(mask)
    m = mask.arity
    if mask.is_exact:
        count, cur = 0, mask
        while len(cur) >= m:
            try:
                nxt = cur.divide_by_sum_factor()
            except Exception:
                break
            cur, count = nxt, count + 1
        return count, np.array([float(c) for c in cur.coefficients]), cur
    count, quo = _float_division(mask.to_numpy(), m)
    return count, _trim(quo), None


def _trim(quo: np.ndarray) -> np.ndarray:
    nz = np.flatnonzero(np.abs(quo) > 0)
    return quo[nz[0]: nz[-1] + 1] if nz.size else quo


def transition_matrices(coeffs: Sequence[float], arity: int) -> np.ndarray:
    """The m transition matrices ``(T_e)_{r,j} = b_{e + m r - j}`` of a mask b.

    ``coeffs`` are ``b_0, b_1, ..., b_s``; the matrices are K x K with
    ``K = max(1, ceil(s / (m - 1)))``.

    Examples
    --------
    >>> transition_matrices([-1, 4, -1], 2)[0].tolist()
    [[-1.0, 0.0], [-1.0, 4.0]]
    """
    m = check_int(arity, "arity", lo=2, hi=64, error=AnalysisError)
    try:
        b = np.asarray(coeffs, dtype=float)
    except (TypeError, ValueError):
        b = np.empty(0)
    if b.ndim != 1 or b.size == 0 or b.size > 10_000 or not np.all(np.isfinite(b)):
        raise AnalysisError(f"coeffs must be 1 to 10000 finite real numbers, got {coeffs!r}")
    s = len(b) - 1
    size = max(1, math.ceil(s / (m - 1)))
    out = np.zeros((m, size, size))
    for e in range(m):
        for r in range(size):
            for j in range(size):
                idx = e + m * r - j
                if 0 <= idx <= s:
                    out[e, r, j] = b[idx]
    return out


@dataclass(frozen=True, repr=False)
class Regularity(Display):
    """The critical Hoelder exponent of one scheme, with bounds.

    Attributes
    ----------
    label : str
        The scheme.
    alpha : float or None
        Best estimate ``-log_m`` of the JSR lower bound (None without sum rules).
    lower, upper : float or None
        Certified bounds ``lower <= alpha <= upper``.
    exact : bool
        True when the JSR gap closed to ``tol`` (polytope certificate or trivial case).
    order : int
        N, the order of the difference scheme used.
    convergent : bool or None
        True when ``lower > 0``, False when ``upper <= 0`` or the sum rules fail, None when
        the bounds straddle 0.
    jsr : JSRResult or None
        The underlying joint-spectral-radius bounds.
    message : str
        ``"C^k"``-style verdict or ``"no continuous limit"`` with the reason.
    """

    label: str
    arity: int
    alpha: float | None
    lower: float | None
    upper: float | None
    exact: bool
    order: int
    convergent: bool | None
    jsr: JSRResult | None
    message: str
    difference_mask: tuple[str, ...] = field(default=())

    @property
    def smoothness(self) -> int | None:
        """Largest k with ``alpha > k`` certified (``lower > k``); None when not C^0."""
        if self.lower is None or self.lower <= 0:
            return None
        k = math.ceil(self.lower) - 1
        return k if math.isfinite(self.lower) else None

    @property
    def product(self) -> tuple[int, ...]:
        """The spectrum-maximising product (digits, applied first to last)."""
        return self.jsr.product if self.jsr else ()

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"scheme": self.label, "arity": self.arity, "alpha": _finite(self.alpha),
                "alpha_lower": _finite(self.lower), "alpha_upper": _finite(self.upper),
                "exact": self.exact, "difference_order": self.order,
                "difference_mask": list(self.difference_mask),
                "convergent": self.convergent, "smoothness": self.smoothness,
                "spectrum_maximising_product": list(self.product),
                "verdict": self.message,
                "jsr": self.jsr.to_dict() if self.jsr else None}

    def __str__(self) -> str:
        if self.alpha is None:
            return f"{self.label}: {self.message}"
        how = "exact (polytope certificate)" if self.exact else "bounds, not exact"
        if self.jsr is not None and self.jsr.method == "trivial":
            how = "exact"
        prod = "".join(str(d) for d in self.product)
        return (f"{self.label}: alpha = {self.alpha:.10g} in [{self.lower:.10g}, "
                f"{self.upper:.10g}] ({how}); {self.message}; difference order {self.order}"
                f"; spectrum-maximising product T_{prod}")

    def _display_summary(self) -> str:
        if self.alpha is None or self.lower is None or self.upper is None:
            return f"{self.label}: {self.message}"
        how = "exact" if self.exact else f"in [{self.lower:.6g}, {self.upper:.6g}]"
        return f"{self.label}: alpha={self.alpha:.6g} {how}, {self.message}"

    def _display_title(self) -> str:
        return f"{self.label}: Hoelder exponent (true smoothness)"

    def _display_table(self) -> Table | None:
        if self.alpha is None:
            return None
        return Table([("alpha", f"{self.alpha:.10g}"),
                      ("bounds", f"[{self.lower:.10g}, {self.upper:.10g}]"),
                      ("exact", self.exact), ("certified by", self.jsr and self.jsr.method),
                      ("verdict", self.message), ("difference order", self.order),
                      ("spectrum-maximising product", "T_" + "".join(map(str, self.product)))])


def _finite(x: float | None) -> float | str | None:
    if x is None or math.isfinite(x):
        return x
    return "inf" if x > 0 else "-inf"


def _log(x: float, m: int) -> float:
    return -math.log(x) / math.log(m) if x > 0 else math.inf


def hoelder_regularity(scheme: Scheme | Mask | str, budget: JSRBudget | None = None,
                       hint: tuple[int, ...] | None = None) -> Regularity:
    """The critical Hoelder exponent alpha of a bound scheme, with certified bounds.

    Parameters
    ----------
    scheme : Scheme, Mask or str
        A scheme with all parameters bound (any arity, exact or float coefficients).
    budget : JSRBudget, optional
        Limits of the joint-spectral-radius search.
    hint : tuple of int, optional
        A product to try first (see :func:`.jsr.joint_spectral_radius`); sweeps pass the
        one found at the neighbouring parameter value.

    Returns
    -------
    Regularity
        A scheme without a continuous limit is reported (``convergent=False``), not
        raised.

    Examples
    --------
    >>> from subdiv.core.catalog import scheme
    >>> hoelder_regularity(scheme("b-spline", degree=3)).alpha
    3.0
    >>> hoelder_regularity(Mask.from_text("[1, 1, 1]")).message
    'no continuous limit: the sub-mask sums 1, 2 are not all 1'
    """
    label = label_of(scheme)
    mask = as_mask(scheme)
    budget = check_budget(budget)
    m = mask.arity
    sums = mask.submask_sums()
    if not all(abs(float(s) - 1) < 1e-12 for s in sums):
        sums_text = ", ".join(to_text(s) for s in sums)
        return Regularity(label, m, None, None, None, True, 0, False, None,
                          f"{NO_LIMIT}: the sub-mask sums {sums_text} are not all 1")
    float_note, rounded = "", False
    if mask.is_exact:
        n, b, exact_b = difference_factor(mask)
    else:
        found = _float_factor(mask.to_numpy(), m)
        n, b, exact_b = found.count, _trim(found.quotient), None
        if found.rounded:
            rounded = True
            float_note = (f"; rounded to a mask with the sum rules (relative remainder "
                          f"{found.rounded:.1e} set to 0, tolerance {SNAP_TOL:g}): not exact")
        if found.near is not None:
            float_note += (f"; within {found.near:.1e} of a mask with {n + 1} sum-rule "
                           f"factors (tolerance {SNAP_TOL:g}), analysed as given in floating "
                           "point, not rounded to it")
    mats = transition_matrices(b, m)
    res = joint_spectral_radius(mats, budget, hint=hint)
    alpha, lower, upper = _log(res.lower, m), _log(res.upper, m), _log(res.lower, m)
    if upper <= 0:
        conv: bool | None = False
        msg = f"{NO_LIMIT} (alpha <= 0)"
    elif lower > 0:
        conv = True
        k = math.ceil(lower) - 1 if math.isfinite(lower) else None
        msg = f"C^{k}" if k is not None else "C^infinity (the differences vanish)"
    else:
        conv = None
        msg = "continuity undecided: the bounds straddle alpha = 0"
    dm = tuple(to_text(c) for c in exact_b.coefficients) if exact_b is not None else \
        tuple(repr(float(c)) for c in b)
    return Regularity(label, m, alpha, lower, upper, res.exact and not rounded, n, conv, res,
                      msg + float_note, dm)


# ---------------------------------------------------------------------------------------
# sweeps over parameters

def _exact_number(x: Any) -> sympy.Expr:
    if isinstance(x, float):
        if not math.isfinite(x):
            raise ParameterError(f"a parameter value must be finite, got {x!r}")
        return sympy.Rational(Fraction(repr(x)))
    if isinstance(x, Fraction):
        return sympy.Rational(x.numerator, x.denominator)
    return exact_value(x)


def exact_grid(lo: Any, hi: Any, count: int) -> list[sympy.Expr]:
    """``count`` exact rational points from lo to hi inclusive.

    Examples
    --------
    >>> [str(x) for x in exact_grid("-1", "2.5", 8)]
    ['-1', '-1/2', '0', '1/2', '1', '3/2', '2', '5/2']
    """
    count = check_int(count, "count", lo=1, hi=100_000, error=ParameterError)
    a, b = _exact_number(lo), _exact_number(hi)
    if not (a.is_real and b.is_real):
        raise ParameterError(f"grid ends must be real numbers, got {lo!r}, {hi!r}")
    if count < 2:
        return [a]
    return [a + (b - a) * sympy.Rational(i, count - 1) for i in range(count)]


def _alpha_point(mask: Mask, values: dict[str, sympy.Expr], budget: JSRBudget,
                 hint: tuple[int, ...] | None = None
                 ) -> tuple[float | None, float | None, float | None, bool, list[int]]:
    r = hoelder_regularity(mask.subs(values), budget, hint)
    return r.alpha, r.lower, r.upper, r.exact, list(r.product)


def _alpha_chunk(mask: Mask, names: tuple[str, ...], budget: JSRBudget,
                 points: list[tuple[sympy.Expr, ...]]) -> list[list[Any]]:
    """alpha at consecutive points, each warm-started from the product of the one before."""
    out: list[list[Any]] = []
    hint: tuple[int, ...] | None = None
    for values in points:
        res = _alpha_point(mask, dict(zip(names, values, strict=True)), budget, hint)
        hint = tuple(res[4]) or None
        out.append(list(res))
    return out


def _sweep_header(mask: Mask, label: str, names: Sequence[str], budget: JSRBudget
                  ) -> dict[str, Any]:
    return {"analysis": "hoelder-regularity", "scheme": label, "arity": mask.arity,
            "start": mask.start, "mask": [to_text(c) for c in mask.coefficients],
            "parameters": list(names), "budget": dataclasses.asdict(budget)}


def _key(values: Sequence[sympy.Expr]) -> str:
    return ",".join(to_text(v) for v in values)


def _alpha_points(mask: Mask, names: tuple[str, ...], points: list[tuple[sympy.Expr, ...]],
                  budget: JSRBudget, run: SweepRun, store: SweepStore | None
                  ) -> list[list[Any] | None]:
    """alpha at every point, through the sweep engine, recorded in ``store``."""
    keys = [_key(p) for p in points]
    known = store.done if store is not None else {}
    todo = [i for i, k in enumerate(keys) if k not in known]
    before = len(points) - len(todo)

    def record(item: tuple[sympy.Expr, ...], result: list[Any]) -> None:
        if store is not None:
            store.append(_key(item), result)

    def progress(done: int, _total: int) -> None:
        if run.progress is not None:
            run.progress(before + done, len(points))

    computed = run_chunks(functools.partial(_alpha_chunk, mask, names, budget),
                          [points[i] for i in todo], run.workers, run.scheduler, progress,
                          run.time_limit, record)
    results: list[list[Any] | None] = [known.get(k) for k in keys]
    for i, res in zip(todo, computed, strict=True):
        results[i] = res
    return results


@dataclass(frozen=True)
class SweepRun:
    """How a sweep runs: workers, Dask scheduler, results file, progress and time limit.

    Attributes
    ----------
    workers : int, optional
        Local processes (default: all cores; 1 runs serially in this process).
    scheduler : str or distributed.Client, optional
        Dask scheduler address (``tcp://host:8786``); default ``$SUBDIV_SCHEDULER``, else
        local processes. Results are identical to a local run.
    results : path-like, optional
        A JSON Lines file that every finished point is appended to
        (:class:`.sweep.SweepStore`).
    resume : bool
        Continue an existing results file (recompute nothing that is in it).
    progress : callable, optional
        ``progress(done, total)`` after each finished chunk of points.
    time_limit : float, optional
        Seconds before the sweep stops with what it finished (default
        :data:`.sweep.DEFAULT_TIME_LIMIT`, 6 hours).

    Examples
    --------
    >>> SweepRun(workers=1).workers
    1
    """

    workers: int | None = None
    scheduler: Any = None
    results: str | os.PathLike[str] | None = None
    resume: bool = False
    progress: Callable[[int, int], None] | None = None
    time_limit: float | None = None

    def store(self, header: dict[str, Any]) -> SweepStore | None:
        """The results file for a sweep with this header (None without one)."""
        if self.results is None:
            return None
        return SweepStore(self.results, header, self.resume)


@dataclass(frozen=True, repr=False)
class RegularitySweep(Display):
    """alpha over a grid of one parameter.

    Attributes
    ----------
    values : tuple of sympy.Expr
        The exact grid points.
    alpha, lower, upper : numpy.ndarray
        Estimate and bounds (NaN where the sum rules fail).
    exact : numpy.ndarray of bool
    missing : int
        Points not computed because the time limit was reached (NaN in the arrays).
    """

    label: str
    parameter: str
    values: tuple[sympy.Expr, ...]
    alpha: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    exact: np.ndarray
    missing: int = 0

    @property
    def complete(self) -> bool:
        """False when the time limit stopped the sweep before every point was done."""
        return self.missing == 0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"parameter": self.parameter, "complete": self.complete,
                "missing": self.missing,
                "points": [{"value": to_text(v), "value_float": float(v),
                            "alpha": _nan(a), "alpha_lower": _nan(lo),
                            "alpha_upper": _nan(up), "exact": bool(ex)}
                           for v, a, lo, up, ex in zip(self.values, self.alpha, self.lower,
                                                       self.upper, self.exact,
                                                       strict=True)]}

    def _display_summary(self) -> str:
        missing = f", {self.missing} missing" if self.missing else ""
        return f"{self.label}: alpha over {self.parameter}, {len(self.values)} points{missing}"

    def _display_title(self) -> str:
        return f"{self.label}: alpha over {self.parameter}"

    def _display_table(self) -> Table:
        rows = [(to_text(v), float(a), float(lo), float(up), bool(ex)) for v, a, lo, up, ex
                in zip(self.values, self.alpha, self.lower, self.upper, self.exact,
                       strict=True)]
        note = f"{self.missing} point(s) not computed (time limit)" if self.missing else ""
        return Table(rows, (self.parameter, "alpha", "lower", "upper", "exact"), note)


def _nan(x: float) -> float | str | None:
    if x is None or np.isnan(x):
        return None
    return _finite(float(x))


def _check_parameter(mask: Mask, names: Sequence[str]) -> None:
    for name in names:
        if name not in mask.parameters:
            raise ParameterError(f"the scheme has no free parameter {name!r}; its free "
                                 f"parameters are {list(mask.parameters) or 'none'}")
    rest = sorted(set(mask.parameters) - set(names))
    if rest:
        raise ParameterError(f"parameter(s) {rest} are not bound; bind them first")


def regularity_sweep(scheme: Scheme | Mask | str, parameter: str, values: Sequence[Any],
                     budget: JSRBudget | None = None, workers: int | None = None,
                     run: SweepRun | None = None) -> RegularitySweep:
    """alpha at each value of one parameter, the points computed in parallel.

    Parameters
    ----------
    scheme : Scheme, Mask or str
        A family with exactly this one free parameter.
    parameter : str
        Its name.
    values : sequence
        Parameter values; floats are read as the exact decimals they print as.
    budget : JSRBudget, optional
        Per-point budget (default :data:`DEFAULT_SWEEP_BUDGET`).
    workers : int, optional
        Processes (default: all cores; 1 runs serially). Same as ``run.workers``.
    run : SweepRun, optional
        Dask scheduler, results file and resume, progress callback, time limit.

    Examples
    --------
    >>> s = regularity_sweep("four-point", "w", ["0", "1/16"], workers=1)
    >>> [round(float(a), 6) for a in s.alpha]
    [1.0, 2.0]
    """
    mask = as_mask(scheme, bound=False)
    _check_parameter(mask, [check_text(parameter, "parameter", ParameterError)])
    label = _label(scheme)
    budget = check_budget(budget, DEFAULT_SWEEP_BUDGET)
    run = _with_workers(run, workers)
    exact = [_exact_number(v) for v in _values(values, "values")]
    store = run.store(_sweep_header(mask, label, (parameter,), budget))
    out = _alpha_points(mask, (parameter,), [(v,) for v in exact], budget, run, store)
    return RegularitySweep(label, parameter, tuple(exact), *_columns(out, (len(out),)))


def _label(scheme: Any) -> str:
    return label_of(scheme)


def _values(values: Any, name: str) -> list[Any]:
    """A sequence of 1 to 100000 parameter values (text, int, Fraction, float, sympy)."""
    if isinstance(values, str) or not isinstance(values, Sequence | np.ndarray):
        raise ParameterError(f"{name} must be a sequence of parameter values, got {values!r}")
    out = list(values)
    if not 1 <= len(out) <= 100_000:
        raise ParameterError(f"{name} must hold 1 to 100000 values, got {len(out)}")
    return out


def _with_workers(run: SweepRun | None, workers: int | None) -> SweepRun:
    if workers is not None:
        check_int(workers, "workers", lo=1, hi=1024, error=ParameterError)
    if run is not None and not isinstance(run, SweepRun):
        raise ParameterError(f"run must be a SweepRun, got {type(run).__name__}")
    run = run or SweepRun()
    return dataclasses.replace(run, workers=workers) if workers is not None else run


def _columns(out: list[list[Any] | None], shape: tuple[int, ...]
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, int]:
    """alpha, lower, upper, exact arrays of this shape, and the count of missing points."""
    nan = [np.nan] * 3
    arr = np.array([[np.nan if x is None else x for x in o[:3]] if o is not None else nan
                    for o in out], dtype=float).reshape(len(out), 3)
    exact = np.array([bool(o[3]) if o is not None else False for o in out], dtype=bool)
    missing = sum(o is None for o in out)
    return (arr[:, 0].reshape(shape), arr[:, 1].reshape(shape), arr[:, 2].reshape(shape),
            exact.reshape(shape), missing)


@dataclass(frozen=True, repr=False)
class RegularityGrid(Display):
    """alpha over a grid of two parameters: ``alpha[i, j]`` at ``(us[i], vs[j])``."""

    label: str
    parameters: tuple[str, str]
    us: tuple[sympy.Expr, ...]
    vs: tuple[sympy.Expr, ...]
    alpha: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    exact: np.ndarray
    missing: int = 0

    @property
    def complete(self) -> bool:
        """False when the time limit stopped the map before every point was done."""
        return self.missing == 0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (rows follow the first parameter)."""
        def rows(a: np.ndarray) -> list[list[Any]]:
            return [[_nan(x) for x in row] for row in a]
        return {"parameters": list(self.parameters),
                self.parameters[0]: [to_text(u) for u in self.us],
                self.parameters[1]: [to_text(v) for v in self.vs],
                "alpha": rows(self.alpha), "alpha_lower": rows(self.lower),
                "alpha_upper": rows(self.upper), "exact": self.exact.tolist(),
                "complete": self.complete, "missing": self.missing}

    def _display_summary(self) -> str:
        p, q = self.parameters
        return f"{self.label}: alpha on a {len(self.us)} x {len(self.vs)} grid of ({p}, {q})"

    def _display_title(self) -> str:
        return f"{self.label}: alpha (rows {self.parameters[0]}, columns {self.parameters[1]})"

    def _display_table(self) -> Table:
        def cell(a: float, exact: bool) -> str:
            return "none" if np.isnan(a) else f"{a:.6g}{'' if exact else '*'}"
        rows = [(to_text(u), *(cell(a, e) for a, e in zip(row, ex, strict=True)))
                for u, row, ex in zip(self.us, self.alpha, self.exact, strict=True)]
        head = (f"{self.parameters[0]} \\ {self.parameters[1]}", *map(to_text, self.vs))
        return Table(rows, head, "* marks bounds that are not exact")


def regularity_grid(scheme: Scheme | Mask | str, parameters: tuple[str, str],
                    us: Sequence[Any], vs: Sequence[Any], budget: JSRBudget | None = None,
                    workers: int | None = None, run: SweepRun | None = None
                    ) -> RegularityGrid:
    """alpha on the grid ``us x vs`` of two parameters (points in parallel).

    Rows are swept in a serpentine order, so each point's neighbour in the task list is
    its neighbour in the plane (the warm start). ``run`` as for :func:`regularity_sweep`.

    Examples
    --------
    >>> g = regularity_grid("tan-wang-shi-2017", ("u", "v"), ["0"], ["0", "1"], workers=1)
    >>> [round(float(a), 6) for a in g.alpha[0]]
    [2.0, 8.0]
    """
    mask = as_mask(scheme, bound=False)
    parameters = check_names(parameters, "parameters", 2, ParameterError)  # type: ignore
    _check_parameter(mask, parameters)
    label = _label(scheme)
    budget = check_budget(budget, DEFAULT_SWEEP_BUDGET)
    run = _with_workers(run, workers)
    eu = [_exact_number(u) for u in _values(us, "us")]
    ev = [_exact_number(v) for v in _values(vs, "vs")]
    if len(eu) * len(ev) > 100_000:
        raise ParameterError(f"a grid of {len(eu)} x {len(ev)} points is more than 100000")
    p, q = parameters
    order = [(i, j if i % 2 == 0 else len(ev) - 1 - j) for i in range(len(eu))
             for j in range(len(ev))]
    store = run.store(_sweep_header(mask, label, (p, q), budget))
    got = _alpha_points(mask, (p, q), [(eu[i], ev[j]) for i, j in order], budget, run, store)
    out: list[list[Any] | None] = [None] * len(order)
    for (i, j), res in zip(order, got, strict=True):
        out[i * len(ev) + j] = res
    alpha, lower, upper, exact, missing = _columns(out, (len(eu), len(ev)))
    return RegularityGrid(label, (p, q), tuple(eu), tuple(ev), alpha, lower, upper, exact,
                          missing)


def load_results(path: str | os.PathLike[str]) -> RegularitySweep | RegularityGrid:
    """The alpha points of a results file, as a sweep (one parameter) or a map (two).

    The points are the ones the file holds, in increasing parameter order (a map is the
    grid of every value seen on each axis; points that were never computed are NaN), so
    a file from an interrupted run gives what was finished.

    Examples
    --------
    >>> import tempfile, os
    >>> path = os.path.join(tempfile.mkdtemp(), "w.jsonl")
    >>> _ = regularity_sweep("four-point", "w", ["0", "1/16"], workers=1,
    ...                      run=SweepRun(results=path))
    >>> [round(float(a), 6) for a in load_results(path).alpha]
    [1.0, 2.0]
    """
    import json

    from subdiv.analysis.sweep import ResultsFileError

    path = check_path(path, "the results file", ResultsFileError)
    try:
        with open(path, encoding="utf-8") as fh:
            lines = fh.read().splitlines()
        head = json.loads(lines[0])
    except (OSError, ValueError, IndexError) as err:
        raise ResultsFileError(f"cannot read results file {path}: {err}") from None
    if head.get("analysis") != "hoelder-regularity":
        raise ResultsFileError(f"{path} is not a subdiv regularity results file")
    names = tuple(head["parameters"])
    points: dict[tuple[sympy.Expr, ...], list[Any]] = {}
    for line in lines[1:]:
        try:
            rec = json.loads(line)
        except ValueError:
            break  # torn last line
        key = str(rec["key"])
        if key.startswith("bisect"):
            continue
        points[tuple(exact_value(t) for t in key.split(","))] = rec["value"]
    label = head.get("scheme", "custom")
    if len(names) == 1:
        values = sorted(points, key=lambda v: float(v[0]))
        out = [points[v] for v in values]
        return RegularitySweep(label, names[0], tuple(v[0] for v in values),
                               *_columns(out, (len(out),)))
    us = sorted({v[0] for v in points}, key=float)
    vs = sorted({v[1] for v in points}, key=float)
    grid = [points.get((u, v)) for u in us for v in vs]
    alpha, lower, upper, exact, missing = _columns(grid, (len(us), len(vs)))
    return RegularityGrid(label, (names[0], names[1]), tuple(us), tuple(vs), alpha, lower,
                          upper, exact, missing)


# ---------------------------------------------------------------------------------------
# true C^k intervals

@dataclass(frozen=True)
class SmoothInterval:
    """An interval of the parameter where alpha > k.

    Each end is a bracket ``(inside, outside)`` of width <= :data:`BRACKET_TOL`, or the
    window edge (``at_window_edge``). ``certified`` is False when some decision on the way
    used a point whose JSR bounds straddled k (then the estimate decided).
    """

    k: int
    lo: tuple[float, float]
    hi: tuple[float, float]
    lo_at_window_edge: bool
    hi_at_window_edge: bool
    certified: bool

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {"k": self.k, "lo_bracket": list(self.lo), "hi_bracket": list(self.hi),
                "lo_at_window_edge": self.lo_at_window_edge,
                "hi_at_window_edge": self.hi_at_window_edge, "certified": self.certified}

    def __str__(self) -> str:
        lo = f"[{self.lo[0]:.7g}" if self.lo_at_window_edge else \
            f"({(self.lo[0] + self.lo[1]) / 2:.6f}"
        hi = f"{self.hi[0]:.7g}]" if self.hi_at_window_edge else \
            f"{(self.hi[0] + self.hi[1]) / 2:.6f})"
        mark = "" if self.certified else " (not certified)"
        return f"{lo}, {hi}{mark}"


def _decide(mask: Mask, name: str, value: sympy.Expr, k: int, budget: JSRBudget
            ) -> tuple[bool, bool]:
    """(alpha > k by the estimate, decision certified by the bounds)."""
    alpha, lower, upper, _, _ = _alpha_point(mask, {name: value}, budget)
    if alpha is None:
        return False, True
    inside = alpha > k + 1e-9
    certified = (lower > k) if inside else (upper <= k + 1e-9)
    return inside, certified


def _bisect(mask: Mask, name: str, k: int, good: sympy.Expr, bad: sympy.Expr,
            budget: JSRBudget, tol: float) -> tuple[float, float, bool]:
    certified = True
    while abs(float(good - bad)) > tol:
        mid = (good + bad) / 2
        inside, cert = _decide(mask, name, mid, k, budget)
        certified &= cert
        if inside:
            good = mid
        else:
            bad = mid
    return float(good), float(bad), certified


def _bisect_chunk(mask: Mask, name: str, budget: JSRBudget, tol: float,
                  tasks: list[tuple[int, sympy.Expr, sympy.Expr]]
                  ) -> list[tuple[float, float, bool]]:
    return [_bisect(mask, name, k, good, bad, budget, tol) for k, good, bad in tasks]


@dataclass(frozen=True, repr=False)
class RegularityRanges(Display):
    """True C^k intervals of a one-parameter family, with the sweep they came from."""

    label: str
    parameter: str
    window: tuple[float, float]
    sweep: RegularitySweep
    intervals: dict[int, tuple[SmoothInterval, ...]]
    norm_ranges: Any = None
    note: str = ""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        out: dict[str, Any] = {
            "kind": "hoelder-regularity", "scheme": self.label, "parameter": self.parameter,
            "window": list(self.window), "bracket": BRACKET_TOL,
            "true_intervals": {f"C^{k}": [i.to_dict() for i in ivs]
                               for k, ivs in self.intervals.items()},
            "sweep": self.sweep.to_dict(),
            "complete": not self.note, "note": self.note or None,
        }
        if self.norm_ranges is not None:
            out["norm_criterion"] = self.norm_ranges.to_dict()
        return out

    def table(self) -> str:
        """The true intervals next to the norm-criterion (L = 1) ranges and, for catalogue
        schemes, the ranges their source states."""
        if self.note:
            return f"{self.label}: {self.note}"
        stated = _stated_claims(self.label, self.parameter)
        lines = [f"{self.label}: where the limit is C^k, over {self.parameter} in "
                 f"[{self.window[0]:g}, {self.window[1]:g}]",
                 "  true:   alpha > k (joint spectral radius; ends bracketed to 1e-6; "
                 "[ or ] = window edge)",
                 "  norm:   ||(1/m) S_(k+1)|| < 1, the papers' L = 1 criterion, exact "
                 "(sufficient only)"]
        if stated:
            lines.append("  stated: what the source claims")
        for k, ivs in self.intervals.items():
            true = " or ".join(str(i) for i in ivs) or "empty"
            norm = "-"
            if self.norm_ranges is not None:
                try:
                    order = self.norm_ranges.order(k)
                    parts = [str(i) for i in order.exact]
                    parts += [f"{self.parameter} = {to_text(v)}" for v, _, _ in order.points]
                    norm = " or ".join(parts) or "empty"
                except Exception:  # the other module may not cover this k
                    norm = "-"
            lines.append(f"C^{k}: true   {true}")
            lines.append(f"     norm   {norm}")
            if k in stated:
                lines.append(f"     stated {stated[k]}")
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.table()

    def _display_summary(self) -> str:
        ks = ", ".join(f"C^{k}" for k in self.intervals)
        return (f"{self.label}: {ks} over {self.parameter} in [{self.window[0]:g}, "
                f"{self.window[1]:g}]" + (f" ({self.note})" if self.note else ""))

    def _display_title(self) -> str:
        return self.table().split("\n", 1)[0]

    def _display_table(self) -> Table | None:
        if self.note:
            return None
        rows, legend = [], []
        for line in self.table().splitlines()[1:]:
            order = ""
            if line.startswith("C^"):
                order, _, line = line.partition(":")
            elif not line.startswith("     "):
                legend.append(line.strip())
                continue
            what, _, where = line.strip().partition(" ")
            rows.append((order, what, where.strip()))
        return Table(rows, ("order", "", f"{self.parameter}"), "; ".join(legend))


def _stated_claims(label: str, parameter: str) -> dict[int, str]:
    """C^k ranges the catalogue records as stated by the scheme's source."""
    from subdiv.core.catalog import entry
    from subdiv.core.errors import UnknownSchemeError

    try:
        found = entry(label.split("(")[0])
    except UnknownSchemeError:
        return {}
    return {k: text for name, k, text in found.claims if name == parameter}


def _norm_ranges(mask: Mask, name: str, orders: Sequence[int], label: str) -> Any:
    try:
        from subdiv.analysis.ranges import one_parameter_ranges
    except ImportError:  # the norm-criterion module is optional here
        return None
    try:
        return one_parameter_ranges(mask, name, lmax=1, nmax=max(orders), label=label)
    except Exception:
        return None


def regularity_ranges(scheme: Scheme | Mask | str, parameter: str | None = None,
                      window: tuple[Any, Any] | None = None, points: int = 351,
                      orders: Sequence[int] = (0, 1, 2, 3), tol: float = BRACKET_TOL,
                      budget: JSRBudget | None = None, workers: int | None = None,
                      compare: bool = True, run: SweepRun | None = None
                      ) -> RegularityRanges:
    """True C^k intervals (alpha > k) of a one-parameter family.

    alpha is computed on an exact grid; every change of ``alpha > k`` between neighbours is
    bisected (exact rational midpoints) to a bracket of width ``tol``. Intervals narrower
    than the grid step can be missed. With ``compare``, the norm-criterion ranges of
    :mod:`.ranges` (L = 1, exact) are attached when that module is available. ``run``
    (workers, Dask scheduler, results file, progress, time limit) as for
    :func:`regularity_sweep`; the bisections are recorded in the same results file. When
    the time limit stops the sweep first, no intervals are reported (a partial sweep
    would misplace them) and ``note`` says how many points are missing.

    Examples
    --------
    >>> r = regularity_ranges("four-point", "w", ("0", "1/8"), points=5, orders=(1,),
    ...                       workers=1, compare=False)
    >>> str(r.intervals[1][0])
    '(0.000000, 0.125]'
    """
    mask = as_mask(scheme, bound=False)
    if parameter is not None:
        check_text(parameter, "parameter", ParameterError)
    if parameter is None:
        if len(mask.parameters) != 1:
            raise ParameterError(f"give the parameter; the scheme has "
                                 f"{list(mask.parameters) or 'none'}")
        parameter = mask.parameters[0]
    _check_parameter(mask, [parameter])
    if window is None:  # the scheme's own window (catalogue entry or exact C^0 range)
        from subdiv.analysis.windows import sweep_window

        window = sweep_window(scheme, parameter)
    if isinstance(window, str) or not isinstance(window, Sequence) or len(window) != 2:
        raise ParameterError(f"window must be a pair (low, high), got {window!r}")
    lo, hi = (_exact_number(w) for w in window)
    if not (lo.is_real and hi.is_real):
        raise ParameterError(f"the window ends must be real numbers, got {window!r}")
    if not lo < hi:
        raise ParameterError(f"the window [{to_text(lo)}, {to_text(hi)}] is empty or "
                             "reversed; give low < high")
    points = check_int(points, "points", lo=2, hi=100_000, error=ParameterError)
    tol = check_real(tol, "the bracket tolerance tol", positive=True, error=ParameterError)
    if isinstance(orders, str) or not isinstance(orders, Sequence) or not orders:
        raise ParameterError(f"orders must be a non-empty sequence of integers, got {orders!r}")
    orders = tuple(check_int(k, "an order k", lo=0, hi=64, error=ParameterError)
                   for k in orders)
    compare = check_bool(compare, "compare", ParameterError)
    label = _label(scheme)
    budget = check_budget(budget, DEFAULT_SWEEP_BUDGET)
    run = _with_workers(run, workers)
    grid = exact_grid(lo, hi, points)
    store = run.store(_sweep_header(mask, label, (parameter,), budget))
    out = _alpha_points(mask, (parameter,), [(v,) for v in grid], budget, run, store)
    sweep = RegularitySweep(label, parameter, tuple(grid), *_columns(out, (points,)))
    flo, fhi = float(lo), float(hi)
    if not sweep.complete:
        note = (f"incomplete: {sweep.missing} of {points} sweep points were not computed "
                "within the time limit; rerun with the same results file and resume")
        return RegularityRanges(label, parameter, (flo, fhi), sweep, {}, None, note)
    tasks = []
    flags: dict[int, list[tuple[bool, bool]]] = {}
    for k in orders:
        states = []
        for a, lw in zip(sweep.alpha, sweep.lower, strict=True):
            inside = bool(not np.isnan(a) and a > k + 1e-9)
            states.append((inside, bool(inside and lw > k)))
        flags[k] = states
        for i in range(points - 1):
            if states[i][0] != states[i + 1][0]:
                good, bad = (grid[i], grid[i + 1]) if states[i][0] else (grid[i + 1],
                                                                          grid[i])
                tasks.append((k, good, bad))
    keys = [f"bisect k={k} {to_text(g)} {to_text(b)} tol={tol!r}" for k, g, b in tasks]
    known = store.done if store is not None else {}
    todo = [i for i, key in enumerate(keys) if key not in known]

    def record(item: tuple[int, sympy.Expr, sympy.Expr], end: Any) -> None:
        if store is not None:
            store.append(f"bisect k={item[0]} {to_text(item[1])} {to_text(item[2])} "
                         f"tol={tol!r}", list(end))

    found_ends = run_chunks(functools.partial(_bisect_chunk, mask, parameter, budget, tol),
                            [tasks[i] for i in todo], run.workers, run.scheduler, None,
                            run.time_limit, record)
    ends: list[Any] = [known.get(key) for key in keys]
    for i, end in zip(todo, found_ends, strict=True):
        ends[i] = end
    if any(e is None for e in ends):
        note = ("incomplete: the time limit stopped the bisection of the C^k ends; rerun "
                "with the same results file and resume")
        return RegularityRanges(label, parameter, (flo, fhi), sweep, {}, None, note)
    by_k: dict[int, list[tuple[float, float, bool]]] = {k: [] for k in orders}
    for task, end in zip(tasks, ends, strict=True):
        by_k[task[0]].append(tuple(end))
    intervals: dict[int, tuple[SmoothInterval, ...]] = {}
    for k in orders:
        states = flags[k]
        found: list[SmoothInterval] = []
        it = iter(sorted(by_k[k], key=lambda e: e[0]))
        i = 0
        while i < points:
            if not states[i][0]:
                i += 1
                continue
            j = i
            while j + 1 < points and states[j + 1][0]:
                j += 1
            cert = all(s[1] for s in states[i:j + 1])
            if i == 0:
                left, ledge = (flo, flo), True
            else:
                g, b, c = next(it)
                left, ledge, cert = (g, b), False, cert and c
            if j == points - 1:
                right, redge = (fhi, fhi), True
            else:
                g, b, c = next(it)
                right, redge, cert = (g, b), False, cert and c
            found.append(SmoothInterval(k, left, right, ledge, redge, cert))
            i = j + 1
        intervals[k] = tuple(found)
    norm = _norm_ranges(mask, parameter, orders, label) if compare else None
    return RegularityRanges(label, parameter, (flo, fhi), sweep, intervals, norm)
