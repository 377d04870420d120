"""Argument checks shared by the public API: each returns the clean value or raises a
:class:`~subdiv.core.errors.SubdivError` subclass naming the argument and what is allowed.

Public functions call these before any work, so a wrong type never surfaces as a raw
``TypeError``/``AttributeError`` from deep inside numpy or sympy.

Examples
--------
>>> check_int(3, "levels", lo=0)
3
>>> check_int(2.5, "levels")
Traceback (most recent call last):
...
subdiv.core.errors.InvalidArgumentError: levels must be an integer, got 2.5
>>> check_real("1/2", "tol")
Traceback (most recent call last):
...
subdiv.core.errors.InvalidArgumentError: tol must be a real number, got '1/2'
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from numbers import Integral, Real
from typing import Any

import numpy as np

from subdiv.core.errors import InvalidArgumentError, SubdivError

__all__ = ["check_bool", "check_callable", "check_choice", "check_int", "check_names",
           "check_path", "check_real", "check_sequence", "check_text"]

ErrorType = type[SubdivError]


def check_int(value: Any, name: str, lo: int | None = None, hi: int | None = None,
              error: ErrorType = InvalidArgumentError) -> int:
    """An integer (not a bool) with ``lo <= value <= hi`` where given.

    Examples
    --------
    >>> check_int(np.int64(4), "n", lo=1, hi=10)
    4
    """
    if isinstance(value, bool | np.bool_) or not isinstance(value, Integral):
        raise error(f"{name} must be an integer, got {value!r}")
    value = int(value)
    if lo is not None and value < lo:
        raise error(f"{name} must be >= {lo}, got {value}")
    if hi is not None and value > hi:
        raise error(f"{name} must be <= {hi}, got {value}")
    return value


def check_real(value: Any, name: str, lo: float | None = None, hi: float | None = None,
               positive: bool = False, error: ErrorType = InvalidArgumentError) -> float:
    """A finite real number (not a bool), optionally ``> 0`` and within ``[lo, hi]``.

    Examples
    --------
    >>> check_real(3, "max_time", positive=True)
    3.0
    """
    if isinstance(value, bool | np.bool_) or not isinstance(value, Real):
        raise error(f"{name} must be a real number, got {value!r}")
    out = float(value)
    if not math.isfinite(out):
        raise error(f"{name} must be finite, got {value!r}")
    if positive and not out > 0:
        raise error(f"{name} must be positive, got {value!r}")
    if lo is not None and out < lo:
        raise error(f"{name} must be >= {lo}, got {value!r}")
    if hi is not None and out > hi:
        raise error(f"{name} must be <= {hi}, got {value!r}")
    return out


def check_bool(value: Any, name: str, error: ErrorType = InvalidArgumentError) -> bool:
    """``True`` or ``False`` (numpy bools too).

    Examples
    --------
    >>> check_bool(np.True_, "closed")
    True
    """
    if not isinstance(value, bool | np.bool_):
        raise error(f"{name} must be True or False, got {value!r}")
    return bool(value)


def check_text(value: Any, name: str, error: ErrorType = InvalidArgumentError) -> str:
    """A string.

    Examples
    --------
    >>> check_text("t", "parameter")
    't'
    """
    if not isinstance(value, str):
        raise error(f"{name} must be text, got {type(value).__name__}")
    return value


def check_path(value: Any, name: str, error: ErrorType = InvalidArgumentError) -> str:
    """A file name: text or an ``os.PathLike``, returned as text.

    Examples
    --------
    >>> from pathlib import Path
    >>> check_path(Path("a.csv"), "path")
    'a.csv'
    """
    import os

    if not isinstance(value, str | os.PathLike):
        raise error(f"{name} must be a file name (text or a path), got {type(value).__name__}")
    out = os.fspath(value)
    if not isinstance(out, str):
        raise error(f"{name} must be a text file name, got {out!r}")
    return out


def check_callable(value: Any, name: str, optional: bool = True,
                   error: ErrorType = InvalidArgumentError) -> Any:
    """A callable (or None when ``optional``).

    Examples
    --------
    >>> check_callable(print, "progress") is print
    True
    """
    if (value is None and optional) or callable(value):
        return value
    raise error(f"{name} must be a function, got {type(value).__name__}")


def check_sequence(value: Any, name: str, error: ErrorType = InvalidArgumentError) -> Any:
    """A sized, indexable sequence that is not text (lists, tuples, arrays).

    Examples
    --------
    >>> check_sequence([1, 2], "items")
    [1, 2]
    """
    if isinstance(value, str | bytes) or not (hasattr(value, "__len__")
                                              and hasattr(value, "__getitem__")):
        raise error(f"{name} must be a sequence, got {type(value).__name__}")
    return value


def check_choice(value: Any, name: str, choices: Sequence[str],
                 error: ErrorType = InvalidArgumentError) -> str:
    """One of ``choices``.

    Examples
    --------
    >>> check_choice("convex", "prop", ("monotone", "convex"))
    'convex'
    """
    if not isinstance(value, str) or value not in choices:
        raise error(f"{name} must be one of {', '.join(map(repr, choices))}; got {value!r}")
    return value


def check_names(value: Any, name: str, count: int | None = None,
                error: ErrorType = InvalidArgumentError) -> tuple[str, ...]:
    """A sequence of strings (not one string), of length ``count`` where given.

    Examples
    --------
    >>> check_names(["u", "v"], "names", count=2)
    ('u', 'v')
    """
    if isinstance(value, str) or not isinstance(value, Iterable):
        raise error(f"{name} must be a sequence of names, got {value!r}")
    out = tuple(value)
    if not all(isinstance(v, str) for v in out):
        raise error(f"{name} must contain only names (text), got {out!r}")
    if count is not None and len(out) != count:
        raise error(f"{name} must hold {count} name(s), got {len(out)}")
    return out
