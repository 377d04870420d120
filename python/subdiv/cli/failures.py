"""How a command ends when the world around it fails: a closed or full standard output,
Ctrl-C, a mistyped name, or a defect of ours. Every case is one line on stderr.

* stdout closed by the shell (``subdiv schemes >&-``): Python leaves ``sys.stdout`` None, and
  click would drop every line silently; :func:`guard_stdout` puts a stream there whose
  writes fail, so a command that prints says so (exit 2) and one that writes a file works.
* a write that fails (``>/dev/full``): :func:`silence_stdout` points stdout at the null
  device before the command exits, so the interpreter's last flush cannot fail again.
* Ctrl-C: ``interrupted`` and status 130 (128 + SIGINT), as shells report it.
* a defect: ``error: internal error ...`` and status 2, never a traceback
  (``SUBDIV_TRACEBACK=1`` shows it, for a bug report).

Examples
--------
>>> did_you_mean("chaiken", ["chaikin", "four-point"])
'; did you mean chaikin?'
>>> did_you_mean("xyz", ["chaikin"])
''
"""

from __future__ import annotations

import contextlib
import difflib
import errno
import os
import sys
from collections.abc import Iterable
from typing import Any

__all__ = ["INTERRUPTED", "INTERRUPTED_STATUS", "ClosedStdout", "did_you_mean",
           "guard_stdout", "internal_error_line", "output_error_line", "show_tracebacks",
           "silence_stdout"]

INTERRUPTED = "interrupted"
"""The line printed on stderr when Ctrl-C stops a command."""
INTERRUPTED_STATUS = 130
"""Exit status after Ctrl-C: 128 + SIGINT, as a shell reports a command it interrupted."""

CLOSED_STDOUT = ("standard output is closed; leave it open (or give -o FILE, where the command "
                 "takes one)")


class _ClosedBuffer:
    """The binary side of :class:`ClosedStdout`: every write fails."""

    closed = False

    def write(self, data: Any) -> int:
        raise OSError(errno.EBADF, CLOSED_STDOUT)

    def flush(self) -> None:
        return None

    def writable(self) -> bool:
        return True

    def isatty(self) -> bool:
        return False

    def fileno(self) -> int:
        raise OSError(errno.EBADF, CLOSED_STDOUT)


class ClosedStdout(_ClosedBuffer):
    """``sys.stdout`` when the shell closed it: writing raises ``OSError`` (EBADF) with a
    message that says so; flushing does nothing, so the interpreter exits quietly.

    Examples
    --------
    >>> ClosedStdout().write("x")
    Traceback (most recent call last):
    ...
    OSError: [Errno 9] standard output is closed; leave it open (or give -o FILE, ...)
    """

    encoding = "utf-8"
    errors = "strict"

    def __init__(self) -> None:
        self.buffer = _ClosedBuffer()


def guard_stdout() -> None:
    """Put a :class:`ClosedStdout` in ``sys.stdout`` when there is none (fd 1 closed)."""
    if sys.stdout is None:
        sys.stdout = ClosedStdout()  # type: ignore[assignment]


def silence_stdout() -> None:
    """Point file descriptor 1 at the null device (when stdout has one), so the output a
    failed write left in the buffer is dropped at exit instead of failing a second time."""
    with contextlib.suppress(OSError, ValueError, AttributeError):
        fd = sys.stdout.fileno()
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, fd)
        os.close(devnull)


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """``"; did you mean X?"`` for the nearest of ``choices`` (difflib), else ``""``."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f"; did you mean {close[0]}?" if close else ""


def show_tracebacks() -> bool:
    """Whether ``SUBDIV_TRACEBACK`` asks for the traceback of a defect."""
    return os.environ.get("SUBDIV_TRACEBACK", "") not in ("", "0")


def internal_error_line(err: BaseException) -> str:
    """The one line printed for an exception no check anticipated (a defect of ours)."""
    what = " ".join(str(err).split())[:160]
    return (f"error: internal error ({type(err).__name__}: {what}); please report it with "
            "the command line (SUBDIV_TRACEBACK=1 shows the traceback)")


def output_error_line(err: OSError) -> str:
    """The one line for a write that failed: standard output closed by the shell (``>&-``)
    or full (``>/dev/full``), or another output.

    Examples
    --------
    >>> output_error_line(OSError(errno.ENOSPC, "No space left on device"))
    'error: No space left on device'
    """
    if isinstance(sys.stdout, ClosedStdout):
        return f"error: {CLOSED_STDOUT}"
    return f"error: {err.strerror or err}"
