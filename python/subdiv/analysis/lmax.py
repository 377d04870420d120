"""The bounds on L of the L-step norm criterion, with no heavy imports.

The one definition: :mod:`subdiv.analysis.norms` enforces them, and the command line shows
them in ``--lmax`` help without importing sympy (``subdiv --help`` stays fast).

The L-step mask has about ``len(a) * m^L`` coefficients, so the cap on L depends on the arity
m: ``m^L <= 2^14`` (L <= 14 for binary schemes, 8 for ternary, 7 for arity 4, 6 for arity 5).
The default is :data:`DEFAULT_LMAX` or the cap, whichever is smaller.

Examples
--------
>>> DEFAULT_LMAX <= LMAX_CAP
True
>>> [lmax_cap(m) for m in (2, 3, 4, 5)], [default_lmax(m) for m in (2, 3, 4, 5)]
([14, 8, 7, 6], [8, 8, 7, 6])
"""

from __future__ import annotations

from numbers import Integral
from typing import Any

from subdiv.analysis.errors import LmaxError

__all__ = ["DEFAULT_LMAX", "LMAX_CAP", "default_lmax", "lmax_cap"]

DEFAULT_LMAX = 8
"""Default largest L tried (binary and ternary schemes; less where the cap is lower)."""
LMAX_CAP = 14
"""Largest L accepted for binary schemes: ``arity**L <= 2**LMAX_CAP`` for every arity."""


MAX_ARITY = 65_536
"""Largest arity accepted (the largest a mask may have)."""


def _arity(arity: Any) -> int:
    if isinstance(arity, bool) or not isinstance(arity, Integral):
        raise LmaxError(f"arity must be an integer, got {arity!r}")
    if not 2 <= arity <= MAX_ARITY:
        raise LmaxError(f"arity must be between 2 and {MAX_ARITY:,}, got {arity!r}")
    return int(arity)


def lmax_cap(arity: int) -> int:
    """The largest L with ``arity**L <= 2**LMAX_CAP`` (at least 1: one step always works).

    Examples
    --------
    >>> lmax_cap(2), lmax_cap(4), lmax_cap(16384), lmax_cap(16385)
    (14, 7, 1, 1)
    """
    arity = _arity(arity)
    cap = 1
    while arity ** (cap + 1) <= 2**LMAX_CAP:
        cap += 1
    return cap


def default_lmax(arity: int) -> int:
    """The largest L tried when none is given: :data:`DEFAULT_LMAX`, or the cap for this
    arity when that is lower.

    Examples
    --------
    >>> default_lmax(2), default_lmax(5)
    (8, 6)
    """
    return min(DEFAULT_LMAX, lmax_cap(arity))
