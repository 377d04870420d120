"""Exception types raised by subdiv.

Every error the library raises on bad input is a subclass of :class:`SubdivError`, which is
itself a :class:`ValueError`, so callers can catch broadly or precisely.

Examples
--------
>>> from subdiv.core.errors import SubdivError, ParseError
>>> issubclass(ParseError, SubdivError) and issubclass(SubdivError, ValueError)
True
"""

from __future__ import annotations

__all__ = [
    "BoundaryError",
    "BudgetError",
    "FloatOverflowError",
    "InvalidArgumentError",
    "InvalidPointsError",
    "KernelError",
    "MaskError",
    "MemoryBudgetError",
    "OutputBufferError",
    "ParameterError",
    "ParseError",
    "PointsFileError",
    "SchemeError",
    "ShapeDataError",
    "SubdivError",
    "SubdivWarning",
    "SymbolicBudgetError",
    "UnknownSchemeError",
    "WorkLimitError",
]

MAX_MESSAGE_LENGTH = 1000
"""Longest error message kept, in characters; the middle of a longer one is cut out."""


def shorten_message(message: str, limit: int = MAX_MESSAGE_LENGTH) -> str:
    """``message`` cut to at most about ``limit`` characters, saying how much was left out.

    Examples
    --------
    >>> len(shorten_message("x" * 10**6)) < 1100
    True
    """
    if len(message) <= limit:
        return message
    keep = limit // 2
    omitted = len(message) - 2 * keep
    return f"{message[:keep]} ... ({omitted} characters omitted) ... {message[-keep:]}"


class SubdivError(ValueError):
    """Base class of every input error raised by subdiv.

    A message longer than :data:`MAX_MESSAGE_LENGTH` characters is shortened, so echoing
    hostile input back can never produce a huge message.
    """

    def __init__(self, *args: object) -> None:
        if args and isinstance(args[0], str) and len(args[0]) > MAX_MESSAGE_LENGTH:
            args = (shorten_message(args[0]), *args[1:])
        super().__init__(*args)


class ParseError(SubdivError):
    """User text that does not follow subdiv's expression, mask or rule grammar.

    Attributes
    ----------
    text : str
        The text that was parsed.
    column : int
        1-based column where parsing failed.
    expected : str
        What the parser expected at that column.
    """

    def __init__(self, message: str, text: str = "", column: int = 0, expected: str = "") -> None:
        self.text = text
        self.column = column
        self.expected = expected
        where = f" at column {column}" if column else ""
        exp = f" (expected {expected})" if expected else ""
        super().__init__(f"{message}{where}{exp}")


class MaskError(SubdivError):
    """A mask that is empty, has an invalid arity, or cannot be used as asked."""


class ParameterError(SubdivError):
    """An unknown, missing, unbound or badly valued scheme parameter."""


class SchemeError(SubdivError):
    """A scheme definition that is inconsistent (e.g. rules of mixed arity)."""


class UnknownSchemeError(SchemeError, KeyError):
    """A catalogue name that does not exist; the message suggests close names."""

    def __str__(self) -> str:  # KeyError would otherwise quote the message
        return str(self.args[0]) if self.args else ""


class InvalidPointsError(SubdivError):
    """Control points that are not a finite (n, d) or (b, n, d) array of usable size."""


class BoundaryError(InvalidPointsError):
    """An open polygon too short for the chosen scheme and boundary mode, or a bad mode."""


class PointsFileError(SubdivError):
    """A control-polygon file that cannot be read, or an output format that is unknown."""


class BudgetError(SubdivError):
    """Work that would exceed, or did exceed, one of its budgets (:mod:`subdiv.core.budget`):
    memory, the time of exact work, or the size of exact work."""


class MemoryBudgetError(BudgetError):
    """A refinement whose output would exceed the configured memory budget."""


class SymbolicBudgetError(BudgetError):
    """Exact (symbolic) work that ran past its time budget, or that would obviously
    exceed it (too many distinct radicals, too large a number field).

    Attributes
    ----------
    seconds : float
        The time budget, in seconds.
    what : str
        The work that was running or refused ("computing the symbol's factorisation").
    """

    def __init__(self, message: str, seconds: float = 0.0, what: str = "") -> None:
        self.seconds = seconds
        self.what = what
        super().__init__(message)


class InvalidArgumentError(SubdivError):
    """An option with an unusable value (``levels``, ``threads``, ``dtype``, ``closed``,
    ``memory_limit``)."""


class OutputBufferError(InvalidArgumentError):
    """An ``out=`` buffer of the wrong type, shape, dtype or memory layout."""


class WorkLimitError(BudgetError):
    """Exact work that would exceed a cap before it starts: the terms of a symbolic
    expansion, a rule index, a mask span."""


class ShapeDataError(SubdivError):
    """Functional data (x_i, f_i) unusable for a shape check: lengths, NaN, repeated x."""


class FloatOverflowError(SubdivError):
    """Float coefficients or refined values outside the range of the dtype: a coefficient
    that overflows float64 (or float32), or finite points whose refinement overflows."""


class KernelError(SubdivError):
    """The compiled kernel refused its arguments, or failed on an internal error that its
    boundary caught (a bug to report; the process keeps running)."""


class SubdivWarning(UserWarning):
    """A request subdiv adjusted rather than refused (e.g. ``threads`` above the cores), or a
    computation that runs but is likely not what was meant (e.g. refining with a mask that
    fails the sum rules, so the refinement has no limit).

    The message is one line of at most 200 characters
    (:func:`subdiv.core.display.message_line`), however long the text it was given.
    """

    def __init__(self, *args: object) -> None:
        if len(args) == 1 and isinstance(args[0], str):
            from subdiv.core.display import message_line  # display imports this module

            args = (message_line(args[0]),)
        super().__init__(*args)
